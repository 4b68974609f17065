"""gmi.dask on a LocalCluster of 2 worker processes: the same files and arrays as the serial path,
the model loaded once per worker, failures per item."""

import importlib.util
import os

import numpy as np
import pytest

import gmi
import gmi.dask

import dask.array as da
import dask.bag as db
import distributed


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=":0")
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def controls(model, count, seed):
    return np.random.default_rng(seed).uniform(model.lower, model.upper,
                                               size=(count, model.dimension))


def test_dask_files_are_the_serial_files(client, model, model_path, tmp_path):
    C = controls(model, 12, seed=11)
    serial = model.synthesize_many(C, folder=tmp_path / "serial")
    seen = []
    r = gmi.dask.synthesize(model_path, C, folder=tmp_path / "dask", chunk=3, client=client,
                            on_result=lambda part: seen.append(part["offset"]))
    assert r.tasks == 4 and sorted(seen) == [0, 3, 6, 9] and r.failed == []
    assert [os.path.basename(p) for p in r.paths] == [os.path.basename(p) for p in serial.paths]
    for a, b in zip(serial.paths, r.paths):
        assert open(a, "rb").read() == open(b, "rb").read()
    np.testing.assert_array_equal(r.frames, serial.frames)
    np.testing.assert_array_equal(r.rho, serial.rho)
    # Both workers worked, and each loaded the model file once.
    loads = client.run(lambda: dict(gmi.dask.LOADS))
    per_worker = [l.get(os.path.abspath(model_path), 0) for l in loads.values()]
    assert len(per_worker) == 2 and max(per_worker) == 1
    gmi.dask.synthesize(model_path, C[:4], folder=tmp_path / "again", chunk=1, client=client)
    loads = client.run(lambda: dict(gmi.dask.LOADS))
    assert max(l.get(os.path.abspath(model_path), 0) for l in loads.values()) == 1


def test_dask_store_arrays_bag(client, model, tmp_path):
    C = controls(model, 6, seed=12)
    serial = model.synthesize_many(C)
    F = int(serial.frames.max())
    r = gmi.dask.synthesize(model, C, store=tmp_path / "store", chunk=2, client=client)
    assert len(r.parts) == 3
    s = gmi.dask.load_store(tmp_path / "store")
    np.testing.assert_array_equal(s["index"], np.arange(6))
    np.testing.assert_array_equal(s["frames"], serial.frames)
    assert s["positions"].shape == (6, F, model.joints, 3)
    np.testing.assert_array_equal(s["positions"], serial.positions)
    np.testing.assert_array_equal(s["rotations"], serial.rotations)
    a = gmi.dask.synthesize(model, da.from_array(C, chunks=(4, 1)), arrays=True, client=client)
    assert a.tasks == 2
    np.testing.assert_array_equal(a.positions, serial.positions)
    bag = db.from_sequence([list(c) for c in C], npartitions=3)
    b = gmi.dask.synthesize(model, bag, arrays=True, client=client, rotations=False)
    assert b.rotations is None
    np.testing.assert_array_equal(b.positions, serial.positions)
    np.testing.assert_array_equal(b.rho, serial.rho)


def test_dask_failures_per_item(client, model_path, model, source_dir, tmp_path):
    C = controls(model, 5, seed=13)
    C[1] = [1e6, 0]  # far outside the bounds
    r = gmi.dask.synthesize(model_path, C, folder=tmp_path / "f", chunk=2, client=client)
    assert r.failed == [1]
    assert r.errors[1].startswith("controls row 1: outside the samples' bounds")
    assert r.frames[1] == 0 and not os.path.exists(r.paths[1])
    assert all(os.path.exists(r.paths[i]) for i in (0, 2, 3, 4))
    # A task that fails as a whole (a model file that is not one) marks its items, with gmi's
    # message, and the call returns.
    truncated = os.path.join(source_dir, "tests", "data", "interp", "truncated.gmi")
    t = gmi.dask.synthesize(truncated, C[:4], folder=tmp_path / "t", chunk=2, client=client)
    assert t.failed == [0, 1, 2, 3]
    assert "task of rows 2..3 failed" in t.errors[2] and "truncated model file" in t.errors[2]
    with pytest.raises(gmi.Error, match="exactly one of folder="):
        gmi.dask.synthesize(model_path, C, client=client)


def test_example_script_runs(client, model_path, source_dir, tmp_path, capsys):
    """examples/dask_synth.py pointed at this cluster's scheduler (--scheduler, as on a real
    cluster; its LocalCluster path is the same code with another Client)."""
    spec = importlib.util.spec_from_file_location(
        "dask_synth", os.path.join(source_dir, "examples", "dask_synth.py"))
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    address = client.scheduler.address
    rc = script.main([model_path, "--count", "8", "--scheduler", address, "-o",
                      str(tmp_path / "ex")])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "8 motions in" in out and ", 0 failed" in out
    assert sorted(os.listdir(tmp_path / "ex")) == ["motion_{:06d}.bvh".format(i) for i in range(8)]

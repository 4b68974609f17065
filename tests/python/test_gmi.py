"""gmi from Python against the CLI on the same model (tests/runtime's 8-sample reaching model)."""

import os
import pickle
import re
import threading

import numpy as np
import pytest

import gmi
from conftest import cli_error, run_cli


def read_positions_csv(path, joints):
    """gmi synth --positions: frame,joint,x,y,z -> (F, J, 3)."""
    rows = np.loadtxt(path, delimiter=",", skiprows=1, usecols=(0, 2, 3, 4))
    frames = int(rows[:, 0].max()) + 1
    assert rows.shape[0] == frames * joints
    return rows[:, 1:].reshape(frames, joints, 3)


def controls_inside(model, count, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(model.lower, model.upper, size=(count, model.dimension))


def test_attributes_are_the_models(model, model_json):
    assert model.axes == model_json["axes"] == ["turn", "height"]
    assert model.units == model_json["units"] == ["deg", "cm"]
    assert model.samples == model_json["samples"] == 8
    assert model.dimension == 2
    assert model.aligned_frames == model_json["frames"]
    assert model.frame_rate == pytest.approx(1 / model_json["frame_time"], rel=1e-15)
    np.testing.assert_array_equal(model.lower, model_json["lower"])
    np.testing.assert_array_equal(model.upper, model_json["upper"])
    np.testing.assert_array_equal(model.bounds, [model_json["lower"], model_json["upper"]])
    np.testing.assert_array_equal(model.scales, model_json["scales"])
    assert model.sample_names == [s["name"] for s in model_json["sample_list"]]
    np.testing.assert_array_equal(model.controls,
                                  [s["control"] for s in model_json["sample_list"]])
    assert model.controls.shape == (8, 2) and model.controls.dtype == np.float64
    sk = model.skeleton
    J = model.joints
    assert len(sk) == J == len(sk.names) and sk.names[0] == "Hips"
    assert sk.parents.shape == (J,) and sk.parents.dtype == np.int32
    assert sk.parents[0] == -1 and all(sk.parents[j] < j for j in range(1, J))
    assert sk.offsets.shape == (J, 3) and sk.offsets.dtype == np.float64
    assert sk.up == "y"
    assert sk.index("RightHand") == sk.names.index("RightHand")
    assert model.mode == model_json["mode"] and model.p == model_json["p"]


@pytest.mark.parametrize("aim", [False, True])
def test_same_motion_as_gmi_synth(model, model_path, exe, tmp_path, aim):
    """Positions to 1e-9 cm of gmi synth --positions, the BVH byte for byte, the same rho."""
    cli_bvh, cli_csv = tmp_path / "cli.bvh", tmp_path / "cli.csv"
    args = ["synth", model_path, "--at", "130,70", "--start", "50,-20", "--heading", "30",
            "-o", cli_bvh, "--positions", cli_csv] + (["--aim"] if aim else [])
    out, _ = run_cli(exe, *args)
    motion = model.synthesize([130, 70], start=(50, -20), heading=30, aim=aim)
    expected = read_positions_csv(cli_csv, model.joints)
    assert motion.positions.shape == expected.shape
    assert np.max(np.abs(motion.positions - expected)) <= 1e-9
    py_bvh = tmp_path / "py.bvh"
    motion.save(py_bvh)
    assert py_bvh.read_bytes() == cli_bvh.read_bytes()
    assert "{} frames".format(motion.frames) in out
    assert "reliability rho = {:.4f}".format(motion.rho) in out
    if aim:
        assert not np.array_equal(motion.control_used, motion.control)
    else:
        np.testing.assert_array_equal(motion.control_used, [130, 70])


def test_gait_motion_is_gmi_synths(walk_model_path, exe, tmp_path):
    """A walk model of 8 real Bandai walks: foot locking and the facing placement as gmi synth."""
    walk = gmi.Model.load(walk_model_path)
    assert walk.samples == 8 and walk.axes == ["forward", "left"]
    c = (walk.lower + walk.upper) / 2
    at = ",".join(repr(float(x)) for x in c)
    cli_bvh, cli_csv = tmp_path / "walk.bvh", tmp_path / "walk.csv"
    run_cli(exe, "synth", walk_model_path, "--at", at, "--start", "100,0", "--heading", "90",
            "-o", cli_bvh, "--positions", cli_csv)
    m = walk.synthesize(c, start=(100, 0), heading=90)
    assert np.max(np.abs(m.positions - read_positions_csv(cli_csv, walk.joints))) <= 1e-9
    m.save(tmp_path / "py.bvh")
    assert (tmp_path / "py.bvh").read_bytes() == cli_bvh.read_bytes()
    # The body root is Hips below the static joint_Root; joint 0 keeps the file's values.
    assert walk.skeleton.names[0] == "joint_Root" and walk.skeleton.names[m.body_root] == "Hips"
    np.testing.assert_array_equal(m.root_translation, np.repeat(m.root_translation[:1],
                                                                m.frames, axis=0))
    # Two strides from a left-foot contact: each foot is down, and lifts, on some frames.
    assert m.contact_joints == ["Foot_L", "Foot_R"]
    for k in (0, 1):
        assert 0 < m.contacts[:, k].sum() < m.frames
    assert m.contacts[0, 0]
    unlocked = walk.synthesize(c, start=(100, 0), heading=90, foot_lock=False)
    assert unlocked.frames == m.frames
    assert np.max(np.abs(unlocked.positions - m.positions)) > 0.01


def test_motion_shapes_and_dtypes(model):
    m = model.synthesize([100, 50])
    F, J, T = m.frames, model.joints, model.aligned_frames
    for name, shape in [("positions", (F, J, 3)), ("rotations", (F, J, 4)),
                        ("translations", (F, J, 3)), ("root_translation", (F, 3)),
                        ("rho_per_frame", (T,)), ("control", (2,))]:
        a = getattr(m, name)
        assert a.shape == shape and a.dtype == np.float64 and a.flags.c_contiguous, name
    np.testing.assert_allclose(np.linalg.norm(m.rotations, axis=2), 1, atol=1e-12)
    np.testing.assert_array_equal(m.root_translation, m.translations[:, 0])
    assert 0 <= m.rho <= 1 and np.all((m.rho_per_frame >= 0) & (m.rho_per_frame <= 1))
    assert m.contacts.shape == (F, 2) and m.contacts.dtype == np.bool_
    assert m.contact_joints == ["LeftFoot", "RightFoot"]
    # The reaching body stands: each foot is down on some frames.
    assert m.contacts[:, 0].any() and m.contacts[:, 1].any()
    assert m.frame_rate == model.frame_rate and m.skeleton.names == model.skeleton.names
    # Root joint 0 is the body root (Hips) here: its translation is its global position.
    assert m.body_root == model.body_root == 0
    np.testing.assert_allclose(m.root_translation, m.positions[:, 0], atol=1e-12)
    # At a sample the motion is the sample's and rho is 1.
    assert model.synthesize(model.controls[3]).rho == pytest.approx(1, abs=1e-12)


def test_read_bvh(model, tmp_path):
    m = model.synthesize([60, 150])
    path = tmp_path / "m.bvh"
    m.save(path, precision=17)
    back = gmi.read_bvh(path)
    assert back.frames == m.frames and back.skeleton.names == m.skeleton.names
    assert np.max(np.abs(back.positions - m.positions)) <= 1e-9
    assert np.isnan(back.rho) and back.rho_per_frame.shape == (0,)
    m.save(path, scale=0.01)
    assert np.max(np.abs(gmi.read_bvh(path).positions - m.positions * 0.01)) < 1e-5


EXPECTED_LINE = re.compile(
    r"expected error(?: of the plain blend at the target)?: pose (\S+) \(80% interval (\S+) to "
    r"(\S+), ([^)]+)\), (effector position|control) (\S+) \(80% interval (\S+) to (\S+), "
    r"([^)]+)\)")


MEASURED_LINE = re.compile(
    r"expected error: pose (\S+) \(80% interval (\S+) to (\S+), ([^)]+)\), (control) (\S+) "
    r"\(measured on the motion, axes' units\)")


def g3(values):
    return ["{:.3g}".format(v) for v in values]


@pytest.mark.parametrize("aim", [False, True])
def test_expected_error_is_gmi_synths(model, model_path, exe, tmp_path, aim):
    """Motion.expected_pose_error / expected_control_error are the figures gmi synth prints
    (expected, 80% interval; aimed: of the plain blend at the target), to its 3 digits."""
    out, _ = run_cli(exe, "synth", model_path, "--at", "130,70", "-o", tmp_path / "e.bvh",
                     *(["--aim"] if aim else []))
    found = EXPECTED_LINE.search(out)
    assert found, out
    # The end effector's turn and height are measured on the motion: its miss, printed beside the
    # expected 3D error (which adds the reach, the part the extractor does not see).
    miss = re.search(r", measured miss (\S+)\n", out)
    assert miss and float(miss.group(1)) <= float(found.group(6)), out
    m = model.synthesize([130, 70], aim=aim)
    assert m.expected_pose_error.shape == (3,) and m.expected_control_error.shape == (3,)
    assert g3(m.expected_pose_error) == list(found.group(1, 2, 3))
    assert found.group(4) == "cm"  # the generator's manifest says length_unit = "cm"
    assert found.group(5) == model.control_error_measure == "effector position"
    assert g3(m.expected_control_error) == list(found.group(6, 7, 8))
    assert found.group(9) == "cm"
    lo, e, hi = m.expected_pose_error[1], m.expected_pose_error[0], m.expected_pose_error[2]
    assert 0 < lo <= e <= hi
    # At a sample the kriging reproduces its aligned poses: what is left is the model's measured
    # reproduction error of that sample (time warp, resampling, foot lock), the interval with it.
    assert model.reproduction_errors.shape == (model.samples,)
    assert 0 < model.reproduction_errors[2] < 1
    np.testing.assert_allclose(model.synthesize(model.controls[2]).expected_pose_error,
                               model.reproduction_errors[2], rtol=1e-12)
    # The batch carries the same numbers, row by row.
    C = np.array([[130, 70], model.controls[2], [60, 120]], dtype=float)
    b = model.synthesize_many(C, threads=2, aim=aim)
    assert b.expected_pose_error.shape == (3, 3) and b.expected_control_error.shape == (3, 3)
    np.testing.assert_array_equal(b.expected_pose_error[0], m.expected_pose_error)
    np.testing.assert_array_equal(b.expected_control_error[0], m.expected_control_error)
    np.testing.assert_array_equal(b.expected_pose_error[2],
                                  model.synthesize(C[2], aim=aim).expected_pose_error)
    back = pickle.loads(pickle.dumps(m))
    np.testing.assert_array_equal(back.expected_control_error, m.expected_control_error)


def test_expected_error_of_a_walk_is_gmi_synths(walk_model_path, exe, tmp_path):
    """A gait model's control error is ||c - c_hat|| of the displacement, in the axes' units."""
    walk = gmi.Model.load(walk_model_path)
    c = (walk.lower + walk.upper) / 2
    at = ",".join(repr(float(x)) for x in c)
    out, _ = run_cli(exe, "synth", walk_model_path, "--at", at, "-o", tmp_path / "w.bvh")
    # The displacement's extractor sees the whole control: its error is measured on the motion,
    # the three figures one.
    found = MEASURED_LINE.search(out)
    assert found and found.group(5) == walk.control_error_measure == "control", out
    m = walk.synthesize(c)
    assert g3(m.expected_pose_error) == list(found.group(1, 2, 3))
    assert g3(m.expected_control_error) == [found.group(6)] * 3
    assert m.expected_pose_error[0] > 0 and m.expected_control_error[0] > 0


def test_synthesize_many_is_synthesize(model):
    C = controls_inside(model, 7, seed=3)
    b = model.synthesize_many(C, threads=2, translations=True)
    F = int(b.frames.max())
    J, T = model.joints, model.aligned_frames
    assert b.positions.shape == (7, F, J, 3) and b.rotations.shape == (7, F, J, 4)
    assert b.translations.shape == (7, F, J, 3)
    assert b.frames.dtype == np.int32 and b.rho.shape == (7,) and b.rho_per_frame.shape == (7, T)
    assert b.paths is None and b.failed == 0 and b.errors == [None] * 7
    for i, c in enumerate(C):
        m = model.synthesize(c)
        n = m.frames
        assert b.frames[i] == n
        np.testing.assert_array_equal(b.positions[i, :n], m.positions)
        np.testing.assert_array_equal(b.rotations[i, :n], m.rotations)
        np.testing.assert_array_equal(b.translations[i, :n], m.translations)
        assert np.isnan(b.positions[i, n:]).all()
        assert b.rho[i] == m.rho
        np.testing.assert_array_equal(b.rho_per_frame[i], m.rho_per_frame)
    # aim on threads: the same motions as one by one.
    a = model.synthesize_many(C[:3], aim=True, threads=2)
    for i in range(3):
        m = model.synthesize(C[i], aim=True)
        np.testing.assert_array_equal(a.positions[i, :m.frames], m.positions)
        np.testing.assert_array_equal(a.control_used[i], m.control_used)


def test_synthesize_many_into_files(model, tmp_path):
    C = controls_inside(model, 5, seed=4)
    b = model.synthesize_many(C, folder=tmp_path / "out", threads=2)
    assert b.positions is None
    assert b.paths == [str(tmp_path / "out" / "motion_{:06d}.bvh".format(i)) for i in range(5)]
    for i, c in enumerate(C):
        single = tmp_path / "single.bvh"
        model.synthesize(c).save(single)
        assert open(b.paths[i], "rb").read() == single.read_bytes()
    named = model.synthesize_many(C[:2], paths=[tmp_path / "a.bvh", tmp_path / "b.bvh"])
    assert named.paths == [str(tmp_path / "a.bvh"), str(tmp_path / "b.bvh")]
    assert (tmp_path / "b.bvh").read_bytes() == open(b.paths[1], "rb").read()


def test_synthesize_many_releases_the_gil(model):
    """A Python thread runs to the end while synthesize_many is still running."""
    C = controls_inside(model, 600, seed=5)
    started, done = threading.Event(), threading.Event()
    state = {"returned": False, "finished_during_call": None}

    def python_work():
        started.wait()
        total = 0
        for i in range(2000):
            total += i * i
        state["finished_during_call"] = not state["returned"]
        done.set()

    t = threading.Thread(target=python_work)
    t.start()
    started.set()
    model.synthesize_many(C, threads=1, positions=False, rotations=False)
    state["returned"] = True
    done.wait()
    t.join()
    assert state["finished_during_call"] is True


def test_weights_and_reliability_as_the_cli(model, model_path, exe):
    out, _ = run_cli(exe, "weights", model_path, "--at", "130,70", "--frame", "5", "--csv")
    header, row = out.strip().splitlines()
    assert header.split(",")[2:] == model.sample_names
    values = np.array([float(x) for x in row.split(",")[1:]])
    w = model.weights([130, 70], frame=5)
    assert w.shape == (8,) and w.sum() == pytest.approx(1, abs=1e-12)
    np.testing.assert_allclose(w, values[1:], atol=5e-7)
    assert model.reliability_per_frame([130, 70])[5] == pytest.approx(values[0], abs=5e-7)
    all_w = model.weights([130, 70])
    assert all_w.shape == (model.aligned_frames, 8)
    np.testing.assert_array_equal(all_w[5], w)
    C = controls_inside(model, 9, seed=6)
    rho = model.reliability(C)
    assert rho.shape == (9,) and rho.dtype == np.float64
    for i, c in enumerate(C):
        assert rho[i] == pytest.approx(model.reliability(c), abs=1e-12)
        assert model.reliability(c) == model.synthesize(c).rho
    assert model.reliability(model.controls[2]) == pytest.approx(1, abs=1e-12)
    assert model.frame_count([130, 70]) == model.synthesize([130, 70]).frames


def test_variogram(model, model_json):
    for t in (0, 40, model.aligned_frames - 1):
        v = model.variogram(t)
        j = model_json["variogram"][t]
        assert v["model"] == j["model"]
        for k in ("theta0", "theta1", "theta2"):
            assert v[k] == pytest.approx(j[k], rel=1e-12, abs=1e-300)
    e = model.variogram(40, experimental=True)
    P = 8 * 7 // 2
    assert e["pairwise"] is True
    for k in ("pair_i", "pair_j", "pair_h", "pair_gamma"):
        assert e[k].shape == (P,), k
    assert e["pair_i"].dtype == np.int32 and np.all(e["pair_i"] < e["pair_j"])
    assert np.all(e["pair_h"] > 0) and e["h_max"] == pytest.approx(e["pair_h"].max())
    B = e["bin_center"].shape[0]
    assert B >= 2 and all(e[k].shape == (B,) for k in ("bin_count", "bin_gamma", "fitted_to",
                                                         "fitted_gamma"))
    assert e["bin_count"].sum() <= P


def test_build_is_gmi_build(model_path, family_manifest, tmp_path):
    built = gmi.build(family_manifest)
    assert built.to_bytes() == open(model_path, "rb").read()
    rbf = gmi.build(family_manifest, mode="rbf", p="sph", output=tmp_path / "rbf.gmi")
    assert rbf.mode == "rbf" and rbf.p == "sph"
    assert gmi.Model.load(tmp_path / "rbf.gmi").to_bytes() == rbf.to_bytes()
    with pytest.raises(gmi.Error, match=r"^gmi.build: unknown setting 'bins'"):
        gmi.build(family_manifest, bins=3)
    with pytest.raises(gmi.Error, match=r"^mode: 'banana' is not a mode"):
        gmi.build(family_manifest, mode="banana")


def test_errors_are_gmis_messages(model, model_path, exe, source_dir, tmp_path):
    truncated = os.path.join(source_dir, "tests", "data", "interp", "truncated.gmi")
    with pytest.raises(gmi.Error) as e:
        gmi.Model.load(truncated)
    assert str(e.value) == cli_error(exe, "model", truncated)
    with pytest.raises(gmi.Error) as e:
        model.synthesize([1, 2, 3])
    assert str(e.value) == cli_error(exe, "synth", model_path, "--at", "1,2,3", "-o",
                                     tmp_path / "x.bvh")
    with pytest.raises(gmi.Error) as e:
        model.synthesize([500, 90])
    cli = cli_error(exe, "synth", model_path, "--at", "500,90", "-o", tmp_path / "x.bvh")
    assert str(e.value).split(" (hint")[0] == "c" + cli.split(" (hint")[0][len("--at"):]
    assert not (tmp_path / "x.bvh").exists()
    assert model.synthesize([500, 90], allow_extrapolation=True).frames > 0
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\nmode = "banana"\n')
    with pytest.raises(gmi.Error) as e:
        gmi.build(bad)
    assert str(e.value) == cli_error(exe, "build", bad, "-o", tmp_path / "bad.gmi")
    not_bvh = tmp_path / "not.bvh"
    not_bvh.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n")
    with pytest.raises(gmi.Error) as e:
        gmi.read_bvh(not_bvh)
    assert str(e.value) == cli_error(exe, "info", not_bvh)
    with pytest.raises(gmi.Error, match=r"^frame: 999 is outside the model's aligned frames"):
        model.weights([130, 70], frame=999)
    with pytest.raises(gmi.Error, match=r"^controls: has shape \[4\], expected \(S, 2\)"):
        model.synthesize_many(np.zeros(4))
    # One bad row: 'raise' names it after the others ran; 'keep' keeps the others.
    C = controls_inside(model, 4, seed=7)
    C[2] = [np.nan, 10]
    with pytest.raises(gmi.Error, match=r"^controls row 2: "):
        model.synthesize_many(C)
    b = model.synthesize_many(C, errors="keep", folder=tmp_path / "keep")
    assert b.failed == 1 and b.errors[2].startswith("controls row 2: ")
    assert [e is None for e in b.errors] == [True, True, False, True]
    assert b.frames[2] == 0 and np.isnan(b.rho[2]) and b.frames[3] > 0
    assert not os.path.exists(b.paths[2]) and os.path.exists(b.paths[3])
    assert issubclass(gmi.ModelFault, gmi.Error) and issubclass(gmi.Error, Exception)


def test_pickle(model):
    m2 = pickle.loads(pickle.dumps(model))
    assert m2.to_bytes() == model.to_bytes()
    motion = model.synthesize([30, 20])
    back = pickle.loads(pickle.dumps(motion))
    np.testing.assert_array_equal(back.positions, motion.positions)
    np.testing.assert_array_equal(back.rho_per_frame, motion.rho_per_frame)
    assert back.rho == motion.rho and back.skeleton.names == motion.skeleton.names
    np.testing.assert_array_equal(back.skeleton.offsets, model.skeleton.offsets)

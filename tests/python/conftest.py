"""Shared fixtures of the Python package's tests (tests/python/CMakeLists.txt sets the paths)."""

import json
import os
import subprocess

import pytest

import gmi


def env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail("{} is not set: run these tests through ctest (python.pytest)".format(name))
    return value


@pytest.fixture(scope="session")
def exe():
    return env_path("GMI_EXE")


@pytest.fixture(scope="session")
def model_path():
    return env_path("GMI_MODEL")


@pytest.fixture(scope="session")
def family_manifest():
    return env_path("GMI_FAMILY")


@pytest.fixture(scope="session")
def source_dir():
    return env_path("GMI_SOURCE_DIR")


@pytest.fixture(scope="session")
def shared_dir():
    return env_path("GMI_SHARED_DIR")


# Eight of the Bandai walks (straight, turning left and right): a gait model (two strides from a
# left-foot contact, the root's floor displacement as control), whose synthesis locks the feet.
WALKS = ["walk_normal_001", "walk_normal_013", "walk-turn-left_normal_001",
         "walk-turn-left_normal_018", "walk-turn-left_normal_033", "walk-turn-right_normal_001",
         "walk-turn-right_normal_013", "walk-turn-right_normal_033"]


@pytest.fixture(scope="session")
def walk_model_path(shared_dir, tmp_path_factory):
    folder = tmp_path_factory.mktemp("walk")
    data = os.path.join(shared_dir, "data", "mocap", "bandai-namco-research-motiondataset")
    text = ('mode = "per-pose"\nname = "walk8"\nup = "Y"\n[alignment]\ngait = true\n'
            '[control]\naxes = ["forward", "left"]\nextractor = "root-displacement"\n'
            'units = ["cm", "cm"]\n')
    for w in WALKS:
        path = os.path.join(data, "dataset-2_{}.bvh".format(w))
        if not os.path.exists(path):
            pytest.fail("{} is missing: the tests need ../shared beside the repository".format(path))
        text += '[[clip]]\nfile = "{}"\nname = "{}"\n'.format(path, w)
    manifest = folder / "walk.toml"
    manifest.write_text(text)
    out = folder / "walk.gmi"
    gmi.build(manifest, output=out)
    return str(out)


@pytest.fixture(scope="session")
def model(model_path):
    return gmi.Model.load(model_path)


@pytest.fixture(scope="session")
def model_json(exe, model_path):
    out = subprocess.run([exe, "model", model_path, "--json"], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)


def run_cli(exe, *args, rc=0):
    """Runs gmi; returns (stdout, stderr). Asserts the exit code."""
    p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
    assert p.returncode == rc, (args, p.returncode, p.stdout, p.stderr)
    return p.stdout, p.stderr


def cli_error(exe, *args):
    """gmi's one-line error message of a failing command, without the 'gmi: error: ' prefix."""
    _, err = run_cli(exe, *args, rc=1)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    prefix = "gmi: error: "
    assert lines[0].startswith(prefix), err
    return lines[0][len(prefix):]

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

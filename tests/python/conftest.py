"""Shared by the Python tests (run by ctest with PYTHONPATH at the built package and
RSTEP_BINARY, RSTEP_SOURCE_DIR set)."""

import json
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("RSTEP_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(scope="session")
def rstep_cli():
    """Runs the built `rstep` program with arguments; returns its standard output."""
    binary = os.environ.get("RSTEP_BINARY")
    if not binary:
        pytest.skip("RSTEP_BINARY is not set (ctest sets it)")

    def run(*arguments, cwd=None):
        done = subprocess.run([binary, *map(str, arguments)], capture_output=True, text=True,
                              cwd=cwd, check=False)
        assert done.returncode == 0, done.stderr
        return done.stdout

    return run


@pytest.fixture(scope="session")
def cli_json(rstep_cli):
    """`rstep <arguments> --out DIR` and the JSON file it wrote there."""

    def run(tmp_path, name, *arguments):
        rstep_cli(*arguments, "--out", tmp_path)
        return json.loads((tmp_path / name).read_text())

    return run

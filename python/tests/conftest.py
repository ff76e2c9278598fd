"""Shared fixtures: the project's test files and the `molfocus` binary of the same build."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data"


def binary() -> str:
    target = os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))
    path = pathlib.Path(target) / "release" / "molfocus"
    if not path.exists():
        pytest.fail(f"{path} is missing: build it first (cargo build --release)")
    return str(path)


def cli(*args: str) -> subprocess.CompletedProcess:
    """Runs the command line; fails the test with its stderr if it fails."""
    run = subprocess.run([binary(), *args], capture_output=True, text=True)
    if run.returncode != 0:
        pytest.fail(f"molfocus {' '.join(args)} failed: {run.stderr}")
    return run


@pytest.fixture
def data() -> pathlib.Path:
    return DATA

"""Shared fixtures of the Python tests: the repository root and the command-line binary
(``SHELLCRACK_BIN``, else ``target/release/shellcrack`` under the repository or
``$CARGO_TARGET_DIR``) that the module's results are compared with."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    candidates = [os.environ.get("SHELLCRACK_BIN")]
    if os.environ.get("CARGO_TARGET_DIR"):
        candidates.append(os.path.join(os.environ["CARGO_TARGET_DIR"], "release", "shellcrack"))
    candidates.append(str(ROOT / "target" / "release" / "shellcrack"))
    binary = next((c for c in candidates if c and os.path.isfile(c)), None)
    if binary is None:
        pytest.fail("no shellcrack binary: build it (cargo build --release) or set SHELLCRACK_BIN")

    def run(*args, check=True):
        p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, cwd=ROOT)
        if check and p.returncode != 0:
            raise AssertionError(f"shellcrack {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
        return p

    return run

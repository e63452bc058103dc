"""The cargo-built ``sta`` binary of the workspace, to compare the package's figures with."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def binary():
    """The debug or release ``sta`` of the workspace's target directory (CARGO_TARGET_DIR too),
    or a skip when none is built."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for kind in ("debug", "release"):
        exe = target / kind / "sta"
        if exe.exists():
            return str(exe)
    pytest.skip("no cargo-built sta binary (cargo build --bin sta)")


def run(*args, **kw):
    return subprocess.run([binary(), *args], capture_output=True, text=True, **kw)

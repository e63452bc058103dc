"""The matplotlib example runs and writes its figure."""

import importlib.util
from pathlib import Path

import pytest

pytest.importorskip("matplotlib")

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "python" / "plot_move.py"


def test_plot_move_writes_a_figure(tmp_path):
    spec = importlib.util.spec_from_file_location("plot_move", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "move.png"
    mod.main(["--out", str(out)])
    assert out.stat().st_size > 10_000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

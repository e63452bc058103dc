"""The command line's other commands as functions: ``min_time``, ``export``, ``map``, ``plot``
and ``animate`` run the ``sta`` command of the same name inside this process (the extension
links the command line), so every figure and file is the command line's own.

The keywords are the command's options with ``_`` for ``-`` (``--a-max 1`` is ``a_max=1``,
``--fixed-basis`` is ``fixed_basis=True``; a list is a comma-separated value, ``l=[8, 3]`` is
``--l 8,3``). A designed ``Protocol`` may be given first to ``export``, ``plot`` and
``animate`` in place of the design keywords (it is passed as a design file, ``--load``).
Errors are the package's: ValueError (bad input or proven infeasible, exit 2), Fell (exit 3,
with ``fell_at_s``), NoSolution (exit 4), their messages naming keywords, not options.
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from . import _sta


def _value(v: Any) -> str:
    """One option value as the command line reads it (floats exactly, by their repr)."""
    if isinstance(v, (bool, np.bool_)):
        raise TypeError("a bool is a switch: give it alone (True) or leave it out")
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return str(v)


def _arguments(options: dict[str, Any]) -> list[str]:
    """The command-line options of ``options``: ``None`` and ``False`` leave an option out."""
    args: list[str] = []
    for key, v in options.items():
        if v is None or v is False:
            continue
        flag = "--" + key.replace("_", "-")
        if v is True:
            args.append(flag)
        elif isinstance(v, (list, tuple, np.ndarray)):
            args += [flag, ",".join(_value(x) for x in np.ravel(np.asarray(v, dtype=object)))]
        else:
            args += [flag, _value(v)]
    return args


def _run(command: str, options: dict[str, Any], design: Any = None) -> bytes:
    """Runs ``sta COMMAND`` with ``options`` (and ``design`` as ``--load``); returns its
    standard output, its notes raised as warnings."""
    args = [command] + _arguments(options)
    path = None
    try:
        if design is not None:
            if not isinstance(design, _sta.Protocol):
                raise TypeError(
                    f"the design given first must be a sta.Protocol, not {type(design).__name__}"
                )
            fd, path = tempfile.mkstemp(prefix="sta-design-", suffix=".json")
            with os.fdopen(fd, "w") as f:
                f.write(_sta._design_file(design))
            args += ["--load", path]
        out, notes = _sta._invoke(args)
    finally:
        if path is not None:
            os.unlink(path)
    for line in notes:
        warnings.warn(line.removeprefix("note: "), stacklevel=3)
    return out


def _json(command: str, options: dict[str, Any], design: Any = None) -> dict:
    return json.loads(_run(command, {**options, "format": "json"}, design))


def min_time(**options: Any) -> dict:
    """The shortest move under limits (``sta min-time``): the least tf for which the design
    meets every limit.

    Takes the options of ``sta min-time`` as keywords: the plant (``l``, ``m``, ``g``,
    ``system``, ...), ``d`` (m), the design choice (``ansatz``, any of the command's,
    ``"optimal"`` included; ``objective``, ``robust``), the limits (``v_max`` m/s, ``a_max``
    m/s², ``j_max`` m/s³, ``x_min``/``x_max`` m, ``theta_max`` deg, ``theta_final_max`` deg)
    and the search's (``xtol``, ``tf_min``, ``tf_max``, ``growth``, ``fixed_basis``,
    ``free_jerk``, ...). Returns the report of ``sta min-time --format json`` as a dict:
    ``tf_s`` (s), the time-optimal bound ``lower_bound_s`` (s) and what it is
    (``lower_bound``), ``tf_below_s`` and ``below_reason`` (the bracket's infeasible side), the
    cart's peaks, ``attempts`` and ``params``.
    """
    return _json("min-time", options)


def map(**options: Any) -> dict:  # noqa: A001 - the command's name
    """Optimal tf and least Θ over a (d, l) grid (``sta map``, the paper's Fig. 5).

    Takes the options of ``sta map`` as keywords: ``d`` and ``l`` are ranges, ``"A:B:N"`` or a
    tuple ``(A, B, N)`` (m; with ``l_scale``, ``l`` is a chain's lengths), and the scan's,
    design's and integrator's options (``omega_tf_min``, ``scan_points``, ``ansatz``,
    ``rtol``, ...). Returns the report of ``sta map --format json`` (``cells``, ``params``,
    ``simulations``, ``seconds``) with the grid as numpy arrays too: ``d_m`` (N_d,), ``l_m``
    (N_l,) and, of shape (N_d, N_l), ``tf_opt_s`` (s), ``fictitious_angle_deg`` (deg),
    ``omega_tf_opt`` and ``local_minima``.
    """
    for key in ("d", "l"):
        v = options.get(key)
        if isinstance(v, tuple) and len(v) == 3 and not (key == "l" and "l_scale" in options):
            options = {**options, key: f"{_value(v[0])}:{_value(v[1])}:{_value(v[2])}"}
    report = _json("map", options)
    cells = report["cells"]
    d = np.unique([c["d"] for c in cells])
    ls = np.unique([c["l"] for c in cells])
    grid = {"d_m": d, "l_m": ls}
    for key in ("tf_opt_s", "fictitious_angle_deg", "omega_tf_opt", "local_minima"):
        a = np.full((len(d), len(ls)), np.nan)
        for c in cells:
            value = c[key]
            a[np.searchsorted(d, c["d"]), np.searchsorted(ls, c["l"])] = (
                np.nan if value is None else value
            )
        grid[key] = a
    return {**report, **grid}


def export(
    design: Any = None, *, out: str | os.PathLike | None = None, **options: Any
) -> dict | Path:
    """Samples a design for a drive (``sta export``), or writes it as a file.

    ``design`` is a ``sta.Protocol``, or give the design keywords (``l``, ``d``, ``tf``,
    ``ansatz``, ...) as for ``sta export``; ``rate`` (Hz) or ``dt`` (s) set the samples.
    Without ``out``, returns the report of ``sta export --format json`` as a dict:
    ``"columns"``, ``"description"``, ``"dt_s"``, ... and ``"data"``, a dict of one numpy array
    per column (``t_s``, ``x_m``, ``v_m_s``, ``a_m_s2``, ``j_m_s3``, ``theta_rad``, ...). With ``out`` (a path), writes the file in
    ``format`` (``"csv"``, ``"json"``, ``"c"`` a C99 header, ``"st"`` IEC 61131-3 Structured
    Text; by default from the file's suffix: .csv, .json, .h, .st), with ``name`` for the
    code's identifier, and returns the path.
    """
    if out is None:
        if options.get("format", "json") != "json":
            raise ValueError("export without out= returns arrays: give out= for format=")
        report = _json("export", {k: v for k, v in options.items() if k != "format"}, design)
        report["data"] = {
            k: np.asarray(v, dtype=float) for k, v in report["data"].items()
        }
        return report
    path = Path(out)
    if "format" not in options:
        suffix = {".csv": "csv", ".json": "json", ".h": "c", ".c": "c", ".st": "st"}
        fmt = suffix.get(path.suffix.lower())
        if fmt is None:
            raise ValueError(
                f"out= ends in '{path.suffix}': give format= (csv, json, c or st), or name the "
                "file .csv, .json, .h or .st"
            )
        options = {**options, "format": fmt}
    _run("export", {**options, "out": str(path)}, design)
    return path


def plot(
    design: Any = None,
    *,
    out: str | os.PathLike | None = None,
    figure: bool = False,
    **options: Any,
):
    """Plots a move (``sta plot``): θ(t) of every link, exact against linear, the phase
    portrait, and the cart's x, v, a and jerk.

    ``design`` is a ``sta.Protocol``, or give the design keywords as for ``sta plot``
    (``points``, the integrator's options, ``sensitivity``, ... too). With ``out`` (``.png`` or
    ``.svg``) writes the picture the command line draws and returns the path. With
    ``figure=True`` returns instead a matplotlib Figure drawn from the same data (the exact
    run's trace of ``sta simulate`` and the cart's samples of ``sta export``); matplotlib is
    imported only then. One of the two is needed.
    """
    if figure:
        if out is not None:
            raise ValueError("give out= (the command line's picture) or figure=True, not both")
        return _figure(design, options)
    if out is None:
        raise ValueError("plot needs out= (a .png or .svg file) or figure=True")
    _run("plot", {**options, "out": str(out)}, design)
    return Path(out)


def animate(design: Any = None, *, out: str | os.PathLike, **options: Any) -> Path:
    """Animates a move (``sta animate``): writes ``out`` (``.gif``, ``.svg`` or ``.png`` strip)
    as the command line does and returns the path. ``design`` is a ``sta.Protocol``, or give
    the design keywords; every option of ``sta animate`` is a keyword (``fps``, ``frames``,
    ``track=True``, ...)."""
    _run("animate", {**options, "out": str(out)}, design)
    return Path(out)


#: The options of ``sta plot`` that are not ``sta simulate``'s or ``sta export``'s.
_PLOT_ONLY = ("points", "sensitivity", "ratio")


def _figure(design: Any, options: dict[str, Any]):
    """The matplotlib Figure of ``plot(..., figure=True)``."""
    import matplotlib.pyplot as plt

    if options.get("sensitivity") is not None:
        raise ValueError("figure=True draws the move: for sensitivity= give out=")
    points = int(options.get("points", 1201))
    common = {k: v for k, v in options.items() if k not in _PLOT_ONLY}
    trace_text = _run(
        "simulate",
        {**common, "trace": "-", "trace_points": points},
        design,
    ).decode()
    rows = list(csv.reader(line for line in io.StringIO(trace_text) if not line.startswith("#")))
    head, body = rows[0], np.array(rows[1:], dtype=float)
    col = {name.split(" ")[0].split("(")[0]: body[:, i] for i, name in enumerate(head)}
    t = body[:, 0]
    tf = float(t[-1])
    export_options = {
        k: v
        for k, v in common.items()
        if k not in ("rtol", "atol", "method", "high_accuracy", "plant_l", "plant_m", "plant_g")
    }
    cart = export(design, dt=tf / max(points - 1, 1), **export_options)
    fig, axes = plt.subplots(3, 2, figsize=(11, 10), layout="constrained")
    links = 1 + sum(1 for k in col if k.startswith("theta_") and k[6:].isdigit())
    names = [("theta", "theta_dot", "theta_linear")] + [
        (f"theta_{k}", f"theta_dot_{k}", f"theta_linear_{k}") for k in range(2, links + 1)
    ]
    for i, (th, thd, lin) in enumerate(names):
        label = "" if links == 1 else f"link {i + 1}, "
        color = f"C{i}"
        axes[0, 0].plot(t, np.degrees(col[th]), color=color, label=f"{label}exact model")
        axes[0, 0].plot(t, np.degrees(col[lin]), color=color, ls="--", label=f"{label}linear model")
        axes[0, 1].plot(np.degrees(col[th]), np.degrees(col[thd]), color=color, label=label)
    axes[0, 0].set(title="swing angle", xlabel="t (s)", ylabel="θ (deg)")
    axes[0, 0].legend()
    axes[0, 1].set(title="phase portrait", xlabel="θ (deg)", ylabel="θ' (deg/s)")
    for ax, key, title, unit in (
        (axes[1, 0], "x_m", "cart position", "x (m)"),
        (axes[1, 1], "v_m_s", "cart velocity", "v (m/s)"),
        (axes[2, 0], "a_m_s2", "cart acceleration", "a (m/s²)"),
        (axes[2, 1], "j_m_s3", "cart jerk", "jerk (m/s³)"),
    ):
        ax.plot(cart["data"]["t_s"], cart["data"][key])
        ax.set(title=title, xlabel="t (s)", ylabel=unit)
    return fig

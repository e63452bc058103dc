"""sta: shortcuts to adiabaticity for cart-pole systems.

Design feedforward moves of a cart carrying a pendulum or a chain (inverted or hanging, a
crane) by invariant-based inverse engineering, validate them on the exact nonlinear model, and
sample them for a drive -- all computed in Rust (the ``sta`` workspace), with numpy arrays in
and out. The keywords are the command line's options (``--a-max`` is ``a_max=``) and the
results are plain dicts with the keys of ``sta ... --format json``.

Functions
---------
design(...)      -> Protocol   the move (cart trajectory and predicted angles)
simulate(...)    -> dict       the move validated on the exact model (Theta, final state, ...)
sweep(...)       -> dict       Theta against tf (single pendulum)
optimal_tf(...)  -> dict       the duration of least Theta (single pendulum)
track(...)       -> dict       the move under realistic errors: open loop, feedforward +
                               time-varying LQR, LQR only; one run or a Monte Carlo (runs=)
identify(...)    -> dict       the plant fitted to a measured free swing
min_time(...)    -> dict       the shortest move under limits (``sta min-time``)
export(...)      -> dict|Path  a design's samples as arrays, or a csv/json/C/ST file
map(...)         -> dict       optimal tf and least Theta over a (d, l) grid (``sta map``)
plot(...)        -> Path|Figure the command line's picture, or a matplotlib Figure
animate(...)     -> Path       the command line's GIF/SVG/PNG animation

The last five run the command line's own code inside the process; the wheel also installs
the ``sta`` command.

Classes
-------
Pendulum, Chain  the plant (or pass ``l=10`` / ``l=[1, 1]`` keywords directly); Chain takes
                 rigid links (com=, inertia=), damping= and a cart (cart_mass=,
                 cart_friction=); Rod(l, m) makes uniform rods
plant(kind, ...) a plant of any registered kind (``plant("flexure", omega=125.0)``), listed by
                 plant_kinds()
Protocol         a designed move: ``.sample(t)``, ``.to_json()``, ``.duration``, ``.label``
Replanner        a linear design re-planned from a measured state: ``.replan(t, state)``
                 gives a Plan (``.acceleration(s)``, ``.state(s)``); ``.with_target(d)``

Errors
------
ValueError       bad input, or limits proven infeasible (the command line's exit 2)
NoSolution       a numerical failure or a search that found no solution (exit 4); a RuntimeError
Fell             the plant fell, raised by ``simulate(..., raise_on_fall=True)`` (exit 3) and
                 ``track(..., raise_on_fall=True)``; by default both return the result with
                 ``"fell": True``

Example
-------
>>> import sta
>>> round(sta.simulate(l=10, d=2, tf=6)["fictitious_angle_deg"], 5)
0.3811
"""

from ._commands import animate, export, map, min_time, plot
from ._sta import (
    STANDARD_GRAVITY,
    Chain,
    Fell,
    NoSolution,
    Pendulum,
    Plant,
    Plan,
    Protocol,
    Replanner,
    Rod,
    __version__,
    design,
    identify,
    optimal_tf,
    plant,
    plant_kinds,
    simulate,
    sweep,
    track,
)

__all__ = [
    "STANDARD_GRAVITY",
    "Chain",
    "Fell",
    "NoSolution",
    "Pendulum",
    "Plan",
    "Plant",
    "Protocol",
    "Replanner",
    "Rod",
    "__version__",
    "animate",
    "design",
    "export",
    "identify",
    "map",
    "min_time",
    "optimal_tf",
    "plant",
    "plant_kinds",
    "plot",
    "simulate",
    "sweep",
    "track",
]

"""Type stubs of sta, the Python package of the sta workspace (see sta/__init__.py)."""

import os
import pathlib
from typing import Any, Dict, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
STANDARD_GRAVITY: float
"""Standard gravity, 9.81 m/s² (the default g)."""

System = Literal["inverted", "hanging"]
Lengths = Union[float, Sequence[float]]
Result = Dict[str, Any]

class NoSolution(RuntimeError):
    """No design or simulation result: a numerical failure, or a search that found no solution
    (which proves nothing; the command line's exit 4)."""

class Fell(RuntimeError):
    """The simulated plant fell (some |theta_i| reached 90 deg; the command line's exit 3).
    Raised by ``simulate(..., raise_on_fall=True)`` and ``track(..., raise_on_fall=True)``
    only."""

    fell_at_s: float
    """Time of the fall, s."""
    result: Result
    """The dict ``simulate`` (or ``track``) would have returned."""

class Pendulum:
    """A single pendulum on a cart: length l (m), gravity g (m/s²), system "inverted"
    (cart-pole) or "hanging" (crane). ValueError for a length or gravity that is not positive
    and finite."""

    def __init__(self, l: float, g: float = 9.81, system: System = "inverted") -> None: ...
    @property
    def l(self) -> float:
        """Length, m."""
    @property
    def g(self) -> float:
        """Gravity, m/s²."""
    @property
    def system(self) -> System:
        """"inverted" or "hanging"."""
    @property
    def links(self) -> int:
        """Number of links (1)."""
    @property
    def omega(self) -> float:
        """Natural angular frequency sqrt(g/l), rad/s."""
    def default_ansatz(self) -> str:
        """The plant's default ansatz (poly7)."""

class Chain:
    """A chain of len(l) links on a cart (double pendulum, crane hook and load): lengths l (m)
    and masses m (kg; default 1 each) cart outward, gravity g, system. ValueError for lengths or
    masses that are not positive and finite, or counts that differ."""

    def __init__(
        self,
        l: Sequence[float],
        m: Optional[Sequence[float]] = None,
        g: float = 9.81,
        system: System = "inverted",
        com: Optional[Sequence[float]] = None,
        inertia: Optional[Sequence[float]] = None,
        damping: Optional[Sequence[float]] = None,
        cart_mass: Optional[float] = None,
        cart_friction: Optional[float] = None,
    ) -> None: ...
    @property
    def com(self) -> Optional[list[float]]:
        """Centres of mass, m from the joint nearer the cart (None: point masses)."""
    @property
    def inertia(self) -> Optional[list[float]]:
        """Moments of inertia about the centres of mass, kg m² (None: point masses)."""
    @property
    def damping(self) -> Optional[list[float]]:
        """Joint damping, N m s/rad (None: undamped)."""
    @property
    def cart_mass(self) -> Optional[float]:
        """The cart's mass, kg (None: the cart follows any acceleration)."""
    @property
    def cart_friction(self) -> Optional[float]:
        """Viscous friction on the cart, N s/m."""
    @property
    def l(self) -> list[float]:
        """Link lengths, m, cart outward."""
    @property
    def m(self) -> list[float]:
        """Masses, kg, cart outward."""
    @property
    def g(self) -> float:
        """Gravity, m/s²."""
    @property
    def system(self) -> System:
        """"inverted" or "hanging"."""
    @property
    def links(self) -> int:
        """Number of links."""
    def default_ansatz(self) -> str:
        """The unique polynomial design of degree 4N+3 (poly:11 for two links)."""

def Rod(
    l: Union[float, Sequence[float]],
    m: Union[None, float, Sequence[float]] = None,
    g: float = 9.81,
    system: System = "inverted",
    damping: Optional[Sequence[float]] = None,
    cart_mass: Optional[float] = None,
    cart_friction: Optional[float] = None,
) -> Chain:
    """A chain of uniform rods: centres of mass at half length, J = m l²/12."""

class Plant:
    """A plant of any registered kind, made by plant(kind, name=value, ...)."""

    @property
    def kind(self) -> str: ...
    @property
    def params(self) -> dict[str, list[float]]: ...
    @property
    def g(self) -> float: ...
    @property
    def system(self) -> System: ...
    @property
    def links(self) -> int: ...
    def default_ansatz(self) -> str: ...

def plant(
    kind: str, g: float = 9.81, system: System = "inverted", **params: Union[float, Sequence[float]]
) -> Plant:
    """A plant of the registered kind `kind` with its parameters as keywords."""

def plant_kinds() -> list[tuple[str, str, list[tuple[str, str, str]]]]:
    """The registered kinds: name, summary, parameters (name, unit, help)."""

AnyPlant = Union[Pendulum, Chain, Plant]

class Protocol:
    """A designed move: the cart trajectory on [0, duration] and the predicted angles.
    Picklable (designed again from its description on unpickling)."""

    @property
    def duration(self) -> float:
        """Duration tf, s."""
    @property
    def d(self) -> float:
        """Displacement, m."""
    @property
    def label(self) -> str:
        """The design's label (ansatz name, "(robust)" when robust)."""
    @property
    def links(self) -> int:
        """Number of angles (links of the design plant)."""
    @property
    def is_exact(self) -> bool:
        """Whether it is an exact-model design."""
    @property
    def plant(self) -> AnyPlant:
        """The design plant."""
    @property
    def spec(self) -> Dict[str, Any]:
        """The design description (plant, d, tf, choice); Protocol.from_spec designs it again."""
    @property
    def report(self) -> Result:
        """The keys of ``sta design --format json``: coefficients, conditions, condition_number,
        the optimiser's report, the cart figures (peak_velocity_m_s, peak_acceleration_m_s2,
        peak_jerk_m_s3, cart_min_m, cart_max_m, cart_final_m, cart_final_velocity_m_s),
        label, links and params."""
    def to_json(self, indent: Optional[int] = None) -> str:
        """The report as a JSON string (pretty-printed when indent is given)."""
    @staticmethod
    def from_spec(spec: Dict[str, Any]) -> "Protocol":
        """The protocol of a design description (as returned by .spec)."""
    def sample(self, t: npt.ArrayLike) -> Dict[str, npt.NDArray[np.float64]]:
        """Samples the move at times t (s, 1-D): "t", "x" (m), "v" (m/s), "a" (m/s²),
        "jerk" (m/s³) of shape (len(t),) and "angles" (rad) of shape (len(t), links), the
        angles the design predicts. Computed in Rust in parallel, without the GIL (about a
        microsecond a sample for a linear design, 0.1 ms for an exact one, which integrates the
        cart's position at each instant)."""

def design(
    plant: Optional[AnyPlant] = None,
    *,
    l: Optional[Lengths] = None,
    m: Optional[Lengths] = None,
    g: Optional[float] = None,
    system: Optional[System] = None,
    d: float,
    tf: float,
    ansatz: Optional[str] = None,
    objective: Optional[Literal["accel-energy", "peak-accel"]] = None,
    robust: bool = False,
    v_max: Optional[float] = None,
    a_max: Optional[float] = None,
    j_max: Optional[float] = None,
    x_min: Optional[float] = None,
    x_max: Optional[float] = None,
    theta_max: Optional[float] = None,
    start_x: Optional[float] = None,
    start_v: Optional[float] = None,
    start_a: Optional[float] = None,
    start_theta_deg: Optional[Sequence[float]] = None,
    start_omega_deg_s: Optional[Sequence[float]] = None,
    end_v: Optional[float] = None,
) -> Protocol:
    """Designs a move by d metres in tf seconds on a plant (a Pendulum/Chain, or the keywords
    l, m, g, system). ansatz: "poly7", "poly:N", "fourier:N", "bernstein:N", "exact",
    "exact:BASIS" (default: the plant's unique polynomial design). An objective, a limit
    (v_max m/s, a_max m/s², j_max m/s³, x_min/x_max m, theta_max deg) or robust runs the
    optimiser. ValueError for bad input or limits proven infeasible; NoSolution for a numerical
    failure or no solution found."""

def simulate(
    plant: Optional[Union[AnyPlant, Protocol]] = None,
    *,
    l: Optional[Lengths] = None,
    m: Optional[Lengths] = None,
    g: Optional[float] = None,
    system: Optional[System] = None,
    d: Optional[float] = None,
    tf: Optional[float] = None,
    ansatz: Optional[str] = None,
    objective: Optional[Literal["accel-energy", "peak-accel"]] = None,
    robust: bool = False,
    v_max: Optional[float] = None,
    a_max: Optional[float] = None,
    j_max: Optional[float] = None,
    x_min: Optional[float] = None,
    x_max: Optional[float] = None,
    theta_max: Optional[float] = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: Literal["dop853", "dopri5", "dop853-ode-solvers"] = "dop853",
    high_accuracy: bool = False,
    plant_l: Optional[Lengths] = None,
    plant_m: Optional[Lengths] = None,
    plant_g: Optional[float] = None,
    error_estimate: bool = False,
    trace_points: Optional[int] = None,
    raise_on_fall: bool = False,
    start_x: Optional[float] = None,
    start_v: Optional[float] = None,
    start_a: Optional[float] = None,
    start_theta_deg: Optional[Sequence[float]] = None,
    start_omega_deg_s: Optional[Sequence[float]] = None,
    end_v: Optional[float] = None,
) -> Result:
    """Simulates a Protocol (or the move designed from the keywords of design) on the exact
    model and the linear one (an exact design, or high_accuracy, in the deviation form, as the
    command line; theta_error_estimate_deg is None unless error_estimate=True). Keys of ``sta simulate --format json``: fictitious_angle_deg,
    theta_final_rad, theta_dot_final_rad_s, max_abs_theta_deg, fell, fell_at_s,
    excitation_energy_j_per_kg, links (per link), linear, integrator, the cart figures, conditions,
    params; "trace" (numpy arrays) with trace_points. A fall gives "fell": True, or raises Fell
    with raise_on_fall=True."""

def sweep(
    plant: Optional[Pendulum] = None,
    *,
    l: Optional[float] = None,
    m: Optional[Lengths] = None,
    g: Optional[float] = None,
    system: Optional[System] = None,
    d: float,
    tf_min: float,
    tf_max: float,
    points: int = 50,
    ansatz: Optional[str] = None,
    objective: Optional[Literal["accel-energy", "peak-accel"]] = None,
    robust: bool = False,
    v_max: Optional[float] = None,
    a_max: Optional[float] = None,
    j_max: Optional[float] = None,
    x_min: Optional[float] = None,
    x_max: Optional[float] = None,
    theta_max: Optional[float] = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: Literal["dop853", "dopri5", "dop853-ode-solvers"] = "dop853",
    high_accuracy: bool = False,
    plant_l: Optional[float] = None,
    plant_g: Optional[float] = None,
    start_x: Optional[float] = None,
    start_v: Optional[float] = None,
    start_a: Optional[float] = None,
    start_theta_deg: Optional[Sequence[float]] = None,
    start_omega_deg_s: Optional[Sequence[float]] = None,
    end_v: Optional[float] = None,
) -> Result:
    """Theta against tf at evenly spaced durations (single pendulum). Keys of
    ``sta sweep --format json``: points (tf_s, fictitious_angle_deg, theta_final_rad,
    theta_dot_final_rad_s, fell, fell_at_s, status) and params."""

def optimal_tf(
    plant: Optional[Pendulum] = None,
    *,
    l: Optional[float] = None,
    m: Optional[Lengths] = None,
    g: Optional[float] = None,
    system: Optional[System] = None,
    d: float,
    tf_min: Optional[float] = None,
    tf_max: Optional[float] = None,
    scan_points: Optional[int] = None,
    xtol: float = 1e-6,
    ansatz: Optional[str] = None,
    objective: Optional[Literal["accel-energy", "peak-accel"]] = None,
    robust: bool = False,
    v_max: Optional[float] = None,
    a_max: Optional[float] = None,
    j_max: Optional[float] = None,
    x_min: Optional[float] = None,
    x_max: Optional[float] = None,
    theta_max: Optional[float] = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: Literal["dop853", "dopri5", "dop853-ode-solvers"] = "dop853",
    high_accuracy: bool = False,
    plant_l: Optional[float] = None,
    plant_g: Optional[float] = None,
    start_x: Optional[float] = None,
    start_v: Optional[float] = None,
    start_a: Optional[float] = None,
    start_theta_deg: Optional[Sequence[float]] = None,
    start_omega_deg_s: Optional[Sequence[float]] = None,
    end_v: Optional[float] = None,
) -> Result:
    """The duration of least Theta (single pendulum): scan, then Brent refinement of every local
    minimum. Keys of ``sta optimal-tf --format json``: tf_opt_s, omega_tf_opt,
    fictitious_angle_deg, local_minima, simulations, params."""

def track(
    plant: Optional[Union[AnyPlant, Protocol]] = None,
    *,
    l: Optional[Lengths] = None,
    m: Optional[Lengths] = None,
    g: Optional[float] = None,
    system: Optional[System] = None,
    d: Optional[float] = None,
    tf: Optional[float] = None,
    ansatz: Optional[str] = None,
    objective: Optional[Literal["accel-energy", "peak-accel"]] = None,
    robust: bool = False,
    v_max: Optional[float] = None,
    a_max: Optional[float] = None,
    j_max: Optional[float] = None,
    x_min: Optional[float] = None,
    x_max: Optional[float] = None,
    theta_max: Optional[float] = None,
    plant_l: Optional[Lengths] = None,
    plant_m: Optional[Lengths] = None,
    plant_g: Optional[float] = None,
    settle: Optional[float] = None,
    q_cart: float = 1.0,
    q_angle: float = 1.0,
    r: float = 1.0,
    theta0_deg: Optional[Lengths] = None,
    noise_deg: float = 0.0,
    seed: int = 0,
    rate: Optional[float] = None,
    delay_ms: float = 0.0,
    push_at: Optional[float] = None,
    push_rad_s: Optional[float] = None,
    drive_a_max: Optional[float] = None,
    drive_v_max: Optional[float] = None,
    input: str = "acceleration",
    drive_f_max: Optional[float] = None,
    runs: Optional[int] = None,
    l_error_std: float = 0.0,
    theta0_std_deg: float = 0.0,
    success_deg: float = 1.0,
    raise_on_fall: bool = False,
    measure: Literal["full", "angle"] = "full",
    start_x: Optional[float] = None,
    start_v: Optional[float] = None,
    start_a: Optional[float] = None,
    start_theta_deg: Optional[Sequence[float]] = None,
    start_omega_deg_s: Optional[Sequence[float]] = None,
    end_v: Optional[float] = None,
) -> Result:
    """The move under realistic errors on the exact true plant, three ways: open loop,
    feedforward + time-varying LQR ("tracked") and the time-invariant LQR alone ("lqr_only");
    one run, or a seeded Monte Carlo with ``runs=N`` (as ``sta track``, docs/tracking.md).

    The move is a Protocol, or designed from the keywords of design (``a_max`` and the other
    limits are the design's). The drive: drive_a_max (m/s², the command is clipped to it),
    drive_v_max (m/s, no acceleration beyond it); input "acceleration" or "force" (on a plant
    with a cart_mass; the force clipped to drive_f_max, N). True plant: plant_l, plant_m, plant_g
    (default the design's). Feedback: settle (s after tf; None: two periods of the slowest
    mode), q_cart, q_angle, r (weights on the plant's own scales). Errors: theta0_deg (per
    link), noise_deg, seed, rate (Hz; continuous when None, 1000 Hz with noise or a delay),
    delay_ms, push_at (s) with push_rad_s. Monte Carlo: runs (1 to 1000000), l_error_std
    (below 0.5), theta0_std_deg, success_deg; a run succeeds when it does not fall, Θ settled
    is below success_deg and the cart stays within the design's x_min/x_max.

    Keys of ``sta track --format json``. One run: open_loop, tracked, lqr_only (each
    fictitious_angle_deg at tf, fictitious_angle_settled_deg, fell, fell_at_s,
    cart_final_error_m, peak_acceleration_m_s2, peak_applied_acceleration_m_s2,
    peak_speed_m_s, cart_min_m, cart_max_m, max_abs_theta_deg, saturated_fraction; None where
    undefined), exact_model_theta_deg (design_plant_deg, true_plant_deg) and params. Monte
    Carlo: runs, seed, uncertainty, success_deg, x_min, x_max, success_rate, fell_rate,
    off_track_rate, saturated_rate, quantiles (p50/p95/worst per figure and controller; for
    cart_min_m "max" is the least position), params, and "per_run": per controller, each figure
    as a numpy array of one value per run (NaN where undefined; "fell" of dtype bool).

    A fall gives "fell": True; raise_on_fall=True (one run only) raises Fell when the tracked
    run fell. ValueError for bad input; NoSolution when the design, the Riccati equation or an
    integration fails."""

def min_time(**options: Any) -> dict[str, Any]:
    """The shortest move under limits, as ``sta min-time --format json`` (the options as
    keywords: ``a_max=`` for ``--a-max``): ``tf_s``, ``lower_bound_s``, ``tf_below_s``, ..."""

def export(
    design: Protocol | None = None, *, out: str | os.PathLike[str] | None = None, **options: Any
) -> dict[str, Any] | pathlib.Path:
    """A design's samples (``sta export --format json`` with ``"data"`` as numpy arrays), or
    with ``out=`` the file written (csv, json, C header or Structured Text)."""

def map(**options: Any) -> dict[str, Any]:
    """``sta map --format json`` with the grid as arrays (``d_m``, ``l_m``, ``tf_opt_s``,
    ``fictitious_angle_deg``, ...)."""

def plot(
    design: Protocol | None = None,
    *,
    out: str | os.PathLike[str] | None = None,
    figure: bool = False,
    **options: Any,
) -> Any:
    """``sta plot`` writing ``out`` (returns the path), or with ``figure=True`` a matplotlib
    Figure of the same data."""

def animate(
    design: Protocol | None = None, *, out: str | os.PathLike[str], **options: Any
) -> pathlib.Path:
    """``sta animate`` writing ``out`` (.gif, .svg or .png); returns the path."""

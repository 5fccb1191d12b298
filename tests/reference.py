"""Independent numerical reference for the SLIP one-step maps R_alpha and D_alpha.

This module deliberately shares no code and no formulation with ``slipgait.core``:

* every chart (flight, single stance, double stance) is integrated in *Cartesian*
  coordinates ``(x, y, vx, vy)`` with the spring forces written as vectors from the feet,
  ``F_i = k (r0 - l_i) d_i / l_i`` with ``d_i = (x - x_i, y)``, instead of the paper's polar
  equations (4)-(8);
* the flight phase is integrated numerically too (no closed form);
* events are located by :func:`scipy.integrate.solve_ivp` (DOP853, tight tolerances) with
  terminal events and directions (root finding on the dense output).

The decisions follow the book's model chapter (notebooks/model.md) exactly: touchdown
height ``r0 sin(alpha)``;
section S = single stance, mass directly above the stance foot moving forward
(``x - x_foot`` crossing 0 upwards); lift-off when a leg length reaches ``r0`` increasing;
an event fires on a sign change in its stated direction only.

Besides the image on S, every result carries the located events (guard value, guard rate,
the other guards of the chart at that instant) and a *decision margin*: the smallest guard
value that decided the outcome (see :func:`reference_step`). Tests compare outcome codes only
where that margin is comfortable.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

OUTCOME_NAMES: tuple[str, ...] = (
    "success",
    "fell",
    "moved_backwards",
    "liftoff_before_touchdown",
    "liftoff_before_section",
    "front_liftoff_in_double_stance",
    "section_in_double_stance",
    "no_touchdown",
    "time_limit",
    "wrong_gait",
    "outside_stance_domain",
    "invalid_state",
    "integrator_failure",
)
CODE: dict[str, int] = {name: i for i, name in enumerate(OUTCOME_NAMES)}

#: Steps in which a guard makes a short excursion past zero (in and out within ~1-15 ms: a
#: leg stretching past r0, the body dipping below the touchdown height, vx dipping below 0).
#: An event locator that compares guard signs only at the ends of its steps misses them
#: (solve_ivp did, in a first version of this reference). Columns: energy [J], gait,
#: r [m], vy [m/s], alpha [deg], the excursion.
HARD_CASES: tuple[tuple[float, str, float, float, float, str], ...] = (
    (820.0, "W", 0.9459317329351745, 0.6399149250346801, 71.10943068737103, "leg > r0"),
    (820.0, "R", 0.9459317329351745, 0.6399149250346801, 71.10943068737103, "leg > r0"),
    (790.0, "W", 0.9724269134472407, 0.29070084588628453, 55.09687793879432, "leg > r0"),
    (790.0, "R", 0.9909204130782625, -0.20062896723156, 67.59369997649777, "leg > r0"),
    (790.0, "W", 0.9031653313555035, -0.24348147141336687, 70.1723419621874, "leg > r0"),
    (820.0, "W", 0.9630298548787762, -1.061694635673316, 60.32029770193371, "y < h_td"),
    (790.0, "GR", 0.9343018165638298, 0.5499289377257359, 61.1697464999272, "y < h_td"),
    (900.0, "GR", 0.9115986343611451, -0.8255396715210909, 61.26838050567126, "y < h_td"),
    (820.0, "W", 0.9310266818098171, -0.3573362961718827, 63.69717639137793, "vx < 0"),
    (790.0, "W", 0.970255252603558, -0.3091332704708514, 63.443014747323126, "vx < 0"),
)

#: Guard values [m] or [m/s] closer to zero than this at a decisive instant make a case
#: "near an outcome boundary" (see :func:`reference_step`).
DEFAULT_GUARD_TOL = 1e-6


@dataclass(frozen=True)
class RefParams:
    """Model parameters (paper Table I by default).

    Parameters
    ----------
    m : float
        Point mass [kg].
    k : float
        Leg stiffness [N/m].
    r0 : float
        Rest length of the legs [m].
    g : float
        Gravitational acceleration [m/s^2].
    energy : float
        Total mechanical energy [J].
    """

    m: float = 80.0
    k: float = 15000.0
    r0: float = 1.0
    g: float = 9.81
    energy: float = 820.0

    @property
    def omega(self) -> float:
        """Natural angular frequency sqrt(k/m) [rad/s]."""
        return math.sqrt(self.k / self.m)

    @property
    def L(self) -> float:  # noqa: N802 - the paper's symbol
        """Radius of the energy disk in hat coordinates [m]."""
        m, k, g = self.m, self.k, self.g
        return math.sqrt(2.0 / k * (self.energy - m * g * (self.r0 - m * g / (2.0 * k))))

    def to_hat(self, r, vy):
        """Section coordinates (r [m], vy [m/s]) to hat coordinates (r_hat [m], vy_hat [m])."""
        return np.asarray(r) - (self.r0 - self.m * self.g / self.k), np.asarray(vy) / self.omega

    def from_hat(self, r_hat, vy_hat):
        """Hat coordinates (r_hat [m], vy_hat [m]) to section coordinates (r [m], vy [m/s])."""
        return (
            np.asarray(r_hat) + (self.r0 - self.m * self.g / self.k),
            np.asarray(vy_hat) * self.omega,
        )

    def vx_from_energy(self, r: float, vy: float) -> float:
        """Forward speed [m/s] on S from the energy; NaN off the disk.

        Computed from the energy equation (paper eq. 9), not from the hat coordinates.
        """
        m, k, r0, g = self.m, self.k, self.r0, self.g
        kinetic = self.energy - 0.5 * k * (r0 - r) ** 2 - m * g * r - 0.5 * m * vy**2
        return math.sqrt(2.0 * kinetic / m) if kinetic >= 0.0 else math.nan


TABLE_I = RefParams()


def as_ref_params(params) -> RefParams:
    """Read ``m, k, r0, g, energy`` from any object (e.g. ``slipgait.Params``).

    Parameters
    ----------
    params : object
        Anything with attributes ``m`` [kg], ``k`` [N/m], ``r0`` [m], ``g`` [m/s^2] and
        ``energy`` [J].

    Returns
    -------
    RefParams
        The same numbers as a reference parameter set.
    """
    if isinstance(params, RefParams):
        return params
    return RefParams(
        m=float(params.m),
        k=float(params.k),
        r0=float(params.r0),
        g=float(params.g),
        energy=float(params.energy),
    )


def mechanical_energy(state, feet: tuple[float, ...], p: RefParams):
    """Total energy [J] of a Cartesian state with the legs on ``feet`` compressed.

    Parameters
    ----------
    state : array_like, shape (4,) or (4, n)
        ``x`` [m], ``y`` [m], ``vx`` [m/s], ``vy`` [m/s].
    feet : tuple of float
        Horizontal positions [m] of the feet on the ground.
    p : RefParams
        Parameters.

    Returns
    -------
    float or ndarray
        Kinetic + gravitational + elastic energy [J].
    """
    x, y, vx, vy = np.asarray(state, dtype=float)
    e = 0.5 * p.m * (vx**2 + vy**2) + p.m * p.g * y
    for xf in feet:
        e = e + 0.5 * p.k * (p.r0 - np.hypot(x - xf, y)) ** 2
    return e


def _make_rhs(feet: tuple[float, ...], p: RefParams) -> Callable:
    """Cartesian vector field: gravity plus one spring force vector per foot."""
    km = p.k / p.m
    r0, g = p.r0, p.g
    if len(feet) == 0:

        def rhs(t, s):
            return (s[2], s[3], 0.0, -g)

    elif len(feet) == 1:
        (xa,) = feet

        def rhs(t, s):
            dx, dy = s[0] - xa, s[1]
            length = math.hypot(dx, dy)
            f = km * (r0 - length) / length
            return (s[2], s[3], f * dx, f * dy - g)

    else:
        xa, xb = feet

        def rhs(t, s):
            dxa, dxb, dy = s[0] - xa, s[0] - xb, s[1]
            la, lb = math.hypot(dxa, dy), math.hypot(dxb, dy)
            fa = km * (r0 - la) / la
            fb = km * (r0 - lb) / lb
            return (s[2], s[3], fa * dxa + fb * dxb, (fa + fb) * dy - g)

    return rhs


@dataclass(frozen=True)
class Guard:
    """One event function of a chart.

    Attributes
    ----------
    name : str
        Identifier (``"liftoff"``, ``"touchdown"``, ``"section"``, ...).
    kind : str
        ``"height"`` (y - level), ``"over"`` (x - level), ``"leg"`` (|mass - foot| - r0) or
        ``"vx"`` (vx).
    level : float
        Height [m] for ``height``, foot position [m] for ``over`` and ``leg``.
    direction : int
        +1: fires when the guard goes from negative to positive; -1: the opposite.
    result : str
        ``"switch"`` (go to the next chart) or an outcome name.
    zero_at_start : bool
        The guard is zero by construction at the start of the chart (a newly placed leg).
    """

    name: str
    kind: str
    level: float
    direction: int
    result: str
    zero_at_start: bool = False

    def value(self, s, p: RefParams):
        """Guard value for a state of shape (4,) or (4, n)."""
        x, y, vx, _ = s[0], s[1], s[2], s[3]
        if self.kind == "height":
            return y - self.level
        if self.kind == "over":
            return x - self.level
        if self.kind == "leg":
            return np.hypot(x - self.level, y) - p.r0
        return vx

    def rate(self, s, rhs_value) -> float:
        """Time derivative of the guard along the vector field."""
        x, y, vx, vy = s
        if self.kind == "height":
            return vy
        if self.kind == "over":
            return vx
        if self.kind == "leg":
            dx = x - self.level
            return (dx * vx + y * vy) / math.hypot(dx, y)
        return rhs_value[2]


@dataclass(frozen=True)
class EventRecord:
    """A located event.

    Attributes
    ----------
    chart : int
        Index of the chart in which it fired.
    name : str
        Guard name.
    t : float
        Time since the start of the step [s].
    state : tuple of float
        ``(x, y, vx, vy)`` [m, m, m/s, m/s] at the event.
    guard : float
        Guard value at the located event (should be ~0).
    rate : float
        Guard time derivative at the event (its sign should equal ``direction``).
    direction : int
        Required crossing direction.
    others : dict
        Values of the chart's other guards at the event.
    """

    chart: int
    name: str
    t: float
    state: tuple[float, float, float, float]
    guard: float
    rate: float
    direction: int
    others: dict[str, float]


@dataclass
class ChartRecord:
    """One integrated chart.

    Attributes
    ----------
    kind : str
        ``"single"``, ``"flight"`` or ``"double"``.
    feet : tuple of float
        Foot positions [m] of the loaded legs.
    t_start, t_end : float
        Times since the start of the step [s].
    sol : scipy OdeSolution
        Dense output, local time ``t - t_start``.
    ended_by : str
        Name of the guard that ended the chart, or ``"time_limit"``.
    energy_drift : float
        Max |E(t) - E(t_start)| [J] on a dense sample of the chart.
    recovered_event : bool
        True when solve_ivp stepped over a crossing (in and out within one step) and the
        event was found on the fine sample of the dense output instead.
    """

    kind: str
    feet: tuple[float, ...]
    t_start: float
    t_end: float
    sol: object
    ended_by: str
    energy_drift: float
    recovered_event: bool = False


@dataclass
class RefResult:
    """Result of one reference step.

    Attributes
    ----------
    family : str
        ``"R"`` or ``"D"``.
    outcome : int
        Outcome code (index into :data:`OUTCOME_NAMES`).
    gait : str or None
        ``"R"``, ``"W"``, ``"GR"`` or None when no gait was decided.
    r, vy, vx : float
        Image on S: leg length [m], vertical and horizontal speed [m/s]; NaN on failure.
    step_time : float
        Time from S to S [s]; NaN on failure.
    step_length : float
        Distance between the stance foot at the start and the one at the end [m]; NaN on
        failure.
    energy_error : float
        |E_after - E| [J] at the end of the step (NaN if it never started).
    energy_drift : float
        Max |E(t) - E| [J] over dense samples of all charts and at every switch.
    margin : float
        Smallest guard value [m or m/s] at a decisive instant (inf when nothing decided).
    margin_reason : str
        Which check produced ``margin``.
    min_event_rate : float
        Smallest |guard rate| of a fired event (a small value means a near-tangent crossing).
    events : list of EventRecord
        Located events, in order.
    charts : list of ChartRecord
        Integrated charts, in order.
    liftoff_height : float
        Height [m] of the mass when the old leg left the ground (R: take-off into flight,
        D: back-leg lift-off); NaN if not reached.
    touchdown_rdot : float
        D only: old leg's rdot [m/s] at the swing-leg touchdown.
    touchdown_gait : str or None
        D only: "W" (rdot < 0) or "GR" (rdot > 0) once the swing leg touched down, whatever
        happened afterwards; None before.
    """

    family: str
    outcome: int
    gait: str | None = None
    r: float = math.nan
    vy: float = math.nan
    vx: float = math.nan
    step_time: float = math.nan
    step_length: float = math.nan
    energy_error: float = math.nan
    energy_drift: float = math.nan
    margin: float = math.inf
    margin_reason: str = ""
    min_event_rate: float = math.inf
    events: list[EventRecord] = field(default_factory=list)
    charts: list[ChartRecord] = field(default_factory=list)
    liftoff_height: float = math.nan
    touchdown_rdot: float = math.nan
    touchdown_gait: str | None = None

    @property
    def outcome_name(self) -> str:
        """Name of the outcome code."""
        return OUTCOME_NAMES[self.outcome]

    @property
    def ok(self) -> bool:
        """True for a successful step."""
        return self.outcome == CODE["success"]

    def near_boundary(self, tol: float = DEFAULT_GUARD_TOL) -> bool:
        """True when a decisive guard value is within ``tol`` of zero."""
        return self.margin < tol

    def outcome_for(self, gait: str) -> int:
        """Outcome code of the gait map ``gait`` ("R", "W", "GR") from this simulation.

        The D simulation gives W or GR; the other label is ``wrong_gait``.
        """
        if gait == "R":
            if self.family != "R":
                raise ValueError(f"gait 'R' needs an R-family result, got {self.family!r}")
            return self.outcome
        if gait not in ("W", "GR") or self.family != "D":
            raise ValueError(f"gait {gait!r} does not belong to family {self.family!r}")
        if self.outcome == CODE["success"] and self.gait != gait:
            return CODE["wrong_gait"]
        return self.outcome


class _Margin:
    """Running minimum of the decisive guard values."""

    def __init__(self) -> None:
        self.value = math.inf
        self.reason = ""

    def add(self, value: float, reason: str) -> None:
        value = abs(float(value))
        if value < self.value:
            self.value, self.reason = value, reason


def _graze_margin(guard: Guard, sol, t_end: float, p: RefParams, margin: _Margin, label: str):
    """Record interior local extrema of ``guard`` over [0, t_end] (near-grazing crossings)."""
    n = max(64, 8 * len(sol.ts))
    ts = np.linspace(0.0, t_end, n)
    gs = guard.value(sol(ts), p)
    interior = np.nonzero(
        ((gs[1:-1] >= gs[:-2]) & (gs[1:-1] >= gs[2:]))
        | ((gs[1:-1] <= gs[:-2]) & (gs[1:-1] <= gs[2:]))
    )[0]
    for i in interior + 1:
        # only extrema that are candidates for a (missed or nearly made) crossing
        if abs(gs[i]) > 1e-2:
            continue
        sign = 1.0 if gs[i] >= gs[i - 1] else -1.0  # +1: local maximum

        def objective(t, sign=sign):
            return -sign * float(guard.value(sol(t), p))

        opt = minimize_scalar(
            objective, bounds=(ts[i - 1], ts[i + 1]), method="bounded", options={"xatol": 1e-12}
        )
        margin.add(opt.fun, f"{label}: {guard.name} grazes zero at t={opt.x:.6g}")


def _first_crossing(guards: list[Guard], sol, t_end: float, p: RefParams):
    """Earliest crossing in its stated direction of any guard on (0, t_end], or None.

    Each integrator step is sampled at 16 sub-intervals; a crossing is a strict sign change
    (``g < 0 <= g_next`` upwards, ``g > 0 >= g_next`` downwards), so a guard that is zero
    at the start of the chart and moves away does not fire. Returns (guard index, time).
    """
    steps = np.asarray(sol.ts, dtype=float)
    steps = steps[steps < t_end]
    if steps.size == 0:  # the chart ended where it started
        return None
    grid = np.unique(
        np.concatenate(
            [
                np.linspace(a, min(b, t_end), 17)
                for a, b in zip(steps, np.append(steps[1:], t_end), strict=True)
            ]
            + [[t_end]]
        )
    )
    states = sol(grid)
    best = None
    for j, guard in enumerate(guards):
        gs = guard.value(states, p)
        if guard.direction > 0:
            idx = np.nonzero((gs[:-1] < 0.0) & (gs[1:] >= 0.0))[0]
        else:
            idx = np.nonzero((gs[:-1] > 0.0) & (gs[1:] <= 0.0))[0]
        if len(idx) == 0:
            continue
        a, b = grid[idx[0]], grid[idx[0] + 1]
        if best is not None and a >= best[1]:
            continue
        t_root = brentq(lambda t, guard=guard: float(guard.value(sol(t), p)), a, b, xtol=1e-15)
        if best is None or t_root < best[1]:
            best = (j, float(t_root))
    return best


def _run_chart(
    kind: str,
    feet: tuple[float, ...],
    state0: np.ndarray,
    guards: list[Guard],
    p: RefParams,
    rtol: float,
    atol: float,
    t_max: float,
    max_step: float,
    index: int,
    t_offset: float,
    margin: _Margin,
):
    """Integrate one chart until its first terminal event or ``t_max``."""
    rhs = _make_rhs(feet, p)
    label = f"chart {index} ({kind})"
    events = []
    for guard in guards:

        def ev(t, s, guard=guard):
            return float(guard.value(s, p))

        ev.terminal = True
        ev.direction = guard.direction
        events.append(ev)
        if not guard.zero_at_start:
            margin.add(guard.value(state0, p), f"{label}: {guard.name} ~ 0 at chart start")
    sol = solve_ivp(
        rhs,
        (0.0, t_max),
        state0,
        method="DOP853",
        rtol=rtol,
        atol=atol,
        max_step=max_step,
        events=events,
        dense_output=True,
    )
    if sol.status == -1:
        raise RuntimeError(f"reference integrator failed in {label}: {sol.message}")
    t_end = float(sol.t[-1])
    state_end = np.array(sol.y[:, -1], dtype=float)
    fired = None
    if sol.status == 1:
        hits = [i for i, te in enumerate(sol.t_events) if len(te) and te[-1] == t_end]
        fired = hits[0]
        if len(hits) > 1:
            margin.add(0.0, f"{label}: exact tie of {[guards[i].name for i in hits]}")
    # solve_ivp only compares guard signs at step ends, so a guard that crosses and comes
    # back within one step (a long flight step is exact for a parabola) is missed. Look for
    # an earlier crossing on a fine sample of the dense output and take it if there is one.
    early = _first_crossing(guards, sol.sol, t_end, p)
    recovered = False
    if early is not None and early[1] < t_end - 1e-12:
        fired, t_end = early
        state_end = np.asarray(sol.sol(t_end), dtype=float)
        recovered = True
    if fired is not None:
        if t_max - t_end < DEFAULT_GUARD_TOL:  # an event just before the limit ties with it
            margin.add(t_max - t_end, f"{label}: event ties the time limit")
    # decisive guard values
    for j, guard in enumerate(guards):
        _graze_margin(guard, sol.sol, t_end, p, margin, label)
        if fired is not None and j != fired:
            tie = f"{label}: {guard.name} ties {guards[fired].name}"
            margin.add(guard.value(state_end, p), tie)
    # energy along the chart
    ts = np.linspace(0.0, t_end, max(32, 2 * len(sol.t)))
    e_samples = mechanical_energy(sol.sol(ts), feet, p)
    e_start = mechanical_energy(state0, feet, p)
    drift = float(np.max(np.abs(e_samples - e_start)))
    record = None
    if fired is not None:
        guard = guards[fired]
        rate = guard.rate(state_end, rhs(t_end, state_end))
        record = EventRecord(
            chart=index,
            name=guard.name,
            t=t_offset + t_end,
            state=tuple(float(v) for v in state_end),
            guard=float(guard.value(state_end, p)),
            rate=float(rate),
            direction=guard.direction,
            others={
                g.name: float(g.value(state_end, p)) for j, g in enumerate(guards) if j != fired
            },
        )
    chart = ChartRecord(
        kind=kind,
        feet=feet,
        t_start=t_offset,
        t_end=t_offset + t_end,
        sol=sol.sol,
        ended_by=guards[fired].name if fired is not None else "time_limit",
        energy_drift=drift,
        recovered_event=recovered,
    )
    result = guards[fired].result if fired is not None else "time_limit"
    return result, state_end, record, chart


def _single_guards(foot: float, final: bool, p: RefParams, r_result: str, fresh_leg: bool):
    guards = [
        Guard("liftoff", "leg", foot, +1, r_result, zero_at_start=fresh_leg),
        Guard("ground", "height", 0.0, -1, "fell"),
        Guard("backwards", "vx", 0.0, -1, "moved_backwards"),
    ]
    if final:
        guards.insert(0, Guard("section", "over", foot, +1, "success"))
    return guards


def reference_step(
    family: str,
    r: float,
    vy: float,
    alpha_deg: float,
    params=TABLE_I,
    *,
    rtol: float = 1e-12,
    atol: float = 1e-13,
    t_max: float = 5.0,
    max_step: float = math.inf,
) -> RefResult:
    """One step of R_alpha (``family="R"``) or D_alpha (``family="D"``) from S.

    Parameters
    ----------
    family : {"R", "D"}
        Running map or double-support map (W and GR are D with a label, see
        :meth:`RefResult.outcome_for`).
    r : float
        Leg length on S [m].
    vy : float
        Vertical speed on S [m/s].
    alpha_deg : float
        Angle of attack from the horizontal [deg].
    params : object
        Parameters (``RefParams`` or anything with ``m, k, r0, g, energy``).
    rtol, atol : float
        DOP853 tolerances.
    t_max : float
        Time limit per chart [s].
    max_step : float
        Largest integrator step [s] (default: unbounded, as accuracy dictates).

    Returns
    -------
    RefResult
        Outcome, image on S and diagnostics.

    Notes
    -----
    The decision margin is the smallest of: each guard that is not zero by construction at
    the start of its chart; each other guard of a chart at the instant its terminal event
    fired (a tie); each interior local extremum of a guard (a near-grazing or missed double
    crossing); the old leg's rdot at a D touchdown (the W/GR label); the distance of a chart's
    end to ``t_max``. When it is below ~1e-6 the outcome may differ between two correct
    integrators.
    """
    if family not in ("R", "D"):
        raise ValueError(f"family must be 'R' or 'D', got {family!r}")
    p = as_ref_params(params)
    res = RefResult(family=family, outcome=CODE["invalid_state"])
    if not (math.isfinite(r) and math.isfinite(vy) and math.isfinite(alpha_deg)):
        return res
    r_hat, vy_hat = p.to_hat(r, vy)
    rho2 = float(r_hat**2 + vy_hat**2)
    res.margin = abs(p.L - math.sqrt(rho2))
    res.margin_reason = "distance to the disk boundary"
    if rho2 > p.L**2 or r <= 0.0:  # off the disk, or the body at/below the ground (soft legs)
        return res
    if r >= p.r0:
        res.outcome = CODE["outside_stance_domain"]
        res.margin = min(res.margin, r - p.r0)
        res.margin_reason = "r - r0"
        return res
    margin = _Margin()
    margin.add(p.r0 - r, "start: r0 - r")
    vx = p.vx_from_energy(r, vy)
    alpha = math.radians(alpha_deg)
    h_td = p.r0 * math.sin(alpha)
    state = np.array([0.0, r, vx, vy], dtype=float)
    foot = 0.0
    t = 0.0
    common = dict(p=p, rtol=rtol, atol=atol, t_max=t_max, max_step=max_step, margin=margin)
    e_nominal = p.energy
    drift = abs(mechanical_energy(state, (foot,), p) - e_nominal)

    def run(kind, feet, guards):
        nonlocal t, drift
        index = len(res.charts)
        result, end, record, chart = _run_chart(
            kind, feet, state, guards, index=index, t_offset=t, **common
        )
        res.charts.append(chart)
        drift = max(drift, chart.energy_drift + abs(mechanical_energy(state, feet, p) - e_nominal))
        if record is not None:
            res.events.append(record)
            res.min_event_rate = min(res.min_event_rate, abs(record.rate))
        t = chart.t_end
        return result, end

    def finish(outcome: str, end: np.ndarray, feet: tuple[float, ...]):
        res.outcome = CODE[outcome]
        res.energy_error = float(abs(mechanical_energy(end, feet, p) - e_nominal))
        res.energy_drift = float(max(drift, res.energy_error))
        res.margin, res.margin_reason = margin.value, margin.reason
        return res

    # chart 0: single stance on the start foot, from S
    if family == "R":
        guards = _single_guards(foot, False, p, "switch", fresh_leg=False)
    else:
        guards = [Guard("touchdown", "height", h_td, -1, "switch")]
        guards += _single_guards(foot, False, p, "liftoff_before_touchdown", fresh_leg=False)
    result, end = run("single", (foot,), guards)
    if result != "switch":
        return finish(result, end, (foot,))
    if family == "R":
        res.liftoff_height = float(end[1])
        # flight (integrated, not closed form); reaching the ground first = apex too low
        state = end
        drift = max(drift, abs(mechanical_energy(state, (), p) - e_nominal))
        guards = [
            Guard("touchdown", "height", h_td, -1, "switch"),
            Guard("ground", "height", 0.0, -1, "no_touchdown"),
        ]
        result, end = run("flight", (), guards)
        if result != "switch":
            return finish(result, end, ())
        new_foot = float(end[0] + p.r0 * math.cos(alpha))
        state = end
        guards = _single_guards(new_foot, True, p, "liftoff_before_section", fresh_leg=True)
        result, end = run("single", (new_foot,), guards)
        final_feet = (new_foot,)
        res.gait = "R" if result == "success" else None
    else:
        if end[0] <= foot:  # theta <= pi/2: only when the guard starts at zero (a boundary)
            margin.add(0.0, "touchdown with theta <= pi/2 at the chart start")
        old = foot
        dx, y = end[0] - old, end[1]
        res.touchdown_rdot = float((dx * end[2] + y * end[3]) / math.hypot(dx, y))
        margin.add(res.touchdown_rdot, "W/GR label: old leg rdot at touchdown")
        label = "W" if res.touchdown_rdot < 0.0 else "GR"
        res.touchdown_gait = label
        new_foot = float(end[0] + p.r0 * math.cos(alpha))
        state = end
        guards = [
            Guard("back_liftoff", "leg", old, +1, "switch"),
            Guard("front_liftoff", "leg", new_foot, +1, "front_liftoff_in_double_stance", True),
            Guard("section", "over", new_foot, +1, "section_in_double_stance"),
            Guard("ground", "height", 0.0, -1, "fell"),
            Guard("backwards", "vx", 0.0, -1, "moved_backwards"),
        ]
        result, end = run("double", (old, new_foot), guards)
        if result != "switch":
            return finish(result, end, (old, new_foot))
        res.liftoff_height = float(end[1])
        state = end
        guards = _single_guards(new_foot, True, p, "liftoff_before_section", fresh_leg=False)
        result, end = run("single", (new_foot,), guards)
        final_feet = (new_foot,)
        res.gait = label if result == "success" else None
    if result != "success":
        return finish(result, end, final_feet)
    res.r = float(math.hypot(end[0] - new_foot, end[1]))
    res.vy = float(end[3])
    res.vx = float(end[2])
    res.step_time = float(t)
    res.step_length = float(new_foot - 0.0)
    return finish("success", end, final_feet)


def reference_gait_step(gait: str, r: float, vy: float, alpha_deg: float, params=TABLE_I, **kw):
    """Reference step of a gait map R, W or GR (W/GR: D with the other label = wrong_gait).

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Gait map.
    r, vy, alpha_deg, params, **kw
        As for :func:`reference_step`.

    Returns
    -------
    tuple of (int, RefResult)
        The outcome code of that gait map and the underlying simulation.
    """
    family = "R" if gait == "R" else "D"
    res = reference_step(family, r, vy, alpha_deg, params, **kw)
    return res.outcome_for(gait), res

"""The ``paper_numerics`` variant against SciPy ``solve_ivp(method="RK45")`` at the same settings.

``Tolerances.paper_numerics()`` is MATLAB ode45 as the paper ran it: Dormand-Prince 5(4) at
rtol 1e-6, atol 1e-8, events found only by sign changes between step ends. The reference
below runs SciPy's RK45 with the same tolerances on the paper's polar charts (eqs. 5-8),
with terminal, direction-aware events, which solve_ivp also finds only as sign changes
between step ends and then locates on the step's quartic dense output; flight is in closed
form in both. SciPy and the kernels take the same first step (Hairer's heuristic), the same
error norm (RMS) and the same step-size controller, so both take the same steps up to
rounding, and the images agree far below the tolerances.

The reference shares no code with ``slipgait.core``; the outcome rules are those of
the model chapter, notebooks/model.md (as in ``tests/reference.py``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import slipgait
from slipgait import OUTCOME_NAMES, Params, Tolerances
from slipgait.core import layout
from slipgait.data.provenance import provenance_attrs, tolerances_from_attrs
from slipgait.params import PAPER_NUMERICS, TOLERANCE_CHOICES, TOLERANCE_RANGES

P = Params()
PAPER = Tolerances.paper_numerics()
CODE = {name: i for i, name in enumerate(OUTCOME_NAMES)}

# ---------------------------------------------------------------- the SciPy reference


def _single_rhs(p: Params):
    km = p.k / p.m

    def f(t, u):
        r, th, rd, thd = u
        return [rd, thd, km * (p.r0 - r) + r * thd * thd - p.g * math.sin(th),
                -(2.0 * rd * thd + p.g * math.cos(th)) / r]  # fmt: skip

    return f


def _back_leg(u, x_to):
    r, th = u[0], u[1]
    return math.sqrt(r * r + x_to * x_to - 2.0 * r * x_to * math.cos(th))


def _double_rhs(p: Params, x_to: float):
    km = p.k / p.m

    def f(t, u):
        r, th, rd, thd = u
        b = 1.0 - p.r0 / _back_leg(u, x_to)
        s, c = math.sin(th), math.cos(th)
        return [rd, thd,
                km * ((p.r0 - r) + b * (x_to * c - r)) + r * thd * thd - p.g * s,
                -(km * b * x_to * s + 2.0 * rd * thd + p.g * c) / r]  # fmt: skip

    return f


def _vx(u):
    return -u[2] * math.cos(u[1]) + u[0] * u[3] * math.sin(u[1])


def _vy(u):
    return u[2] * math.sin(u[1]) + u[0] * u[3] * math.cos(u[1])


def _event(fun, direction, terminal=True):
    def e(t, u):
        return fun(u)

    e.terminal = terminal
    e.direction = direction
    return e


def _run(rhs, u0, guards, tol: Tolerances):
    """solve_ivp RK45 until the first terminal event: (name or None, t, state).

    ``guards``: (name, function, direction, terminal, allowed); a non-terminal guard is
    reported when ``allowed(state)`` holds at its first crossing before the end (the kernels'
    extra firing condition); integration does not depend on it.
    """
    events = [_event(g, d, term) for _, g, d, term, _ in guards]
    sol = solve_ivp(rhs, (0.0, tol.t_max), u0, method="RK45", rtol=tol.rtol, atol=tol.atol,
                    events=events)  # fmt: skip
    hits = []
    for (name, _, _, terminal, allowed), te, ye in zip(
        guards, sol.t_events, sol.y_events, strict=True
    ):
        for t, y in zip(te, ye, strict=True):
            if terminal or allowed(y):
                hits.append((t, name, y))
                break
    if not hits:
        return None, sol.t[-1], sol.y[:, -1]
    t, name, y = min(hits, key=lambda h: h[0])
    return name, t, y


def _common(p: Params):
    return [
        ("fell", lambda u: u[0] * math.sin(u[1]), -1, True, None),
        ("moved_backwards", _vx, -1, True, None),
    ]


def _until_section(p, u, tol):
    guards = [
        ("liftoff_before_section", lambda u: u[0] - p.r0, 1, True, None),
        ("success", lambda u: u[1] - 0.5 * math.pi, 1, True, None),
        *_common(p),
    ]
    name, t, u = _run(_single_rhs(p), u, guards, tol)
    return name or "time_limit", u


def _touchdown(p, alpha, vx, vy):
    s, c = math.sin(alpha), math.cos(alpha)
    return np.array([p.r0, alpha, -vx * c + vy * s, (vx * s + vy * c) / p.r0])


def scipy_rk45_step(gait: str, r: float, vy: float, alpha_deg: float, p: Params, tol: Tolerances):
    """One step of ``gait`` with SciPy RK45: (outcome code, r', vy') (NaN on failure)."""
    fail = (None, math.nan, math.nan)
    a = math.radians(alpha_deg)
    if r >= p.r0:
        return (CODE["outside_stance_domain"],) + fail[1:]
    u = np.array([r, 0.5 * math.pi, vy, float(p.vx_on_section(r, vy)) / r])
    liftoff = (lambda u: u[0] - p.r0, 1, True, None)
    if gait == "R":
        name, _, u = _run(_single_rhs(p), u, [("liftoff", *liftoff), *_common(p)], tol)
        if name != "liftoff":
            return (CODE[name or "time_limit"],) + fail[1:]
        y, vx, vy0 = u[0] * math.sin(u[1]), _vx(u), _vy(u)
        if vx < 0.0:
            return (CODE["moved_backwards"],) + fail[1:]
        h = p.r0 * math.sin(a)
        disc = vy0 * vy0 + 2.0 * p.g * (y - h)
        if disc < 0.0:
            return (CODE["no_touchdown"],) + fail[1:]
        t_fl = (vy0 + math.sqrt(disc)) / p.g  # the falling root
        if t_fl < 0.0 or (t_fl == 0.0 and vy0 >= 0.0):  # lift-off below h, falling
            return (CODE["no_touchdown"],) + fail[1:]
        if t_fl > tol.t_max:
            return (CODE["time_limit"],) + fail[1:]
        u = _touchdown(p, a, vx, vy0 - p.g * t_fl)
        if u[1] >= 0.5 * math.pi:
            return CODE["success"], u[0], u[2]
        name, u = _until_section(p, u, tol)
    else:
        guards = [
            ("liftoff_before_touchdown", *liftoff),
            *_common(p),
            ("touchdown", lambda u: u[0] * math.sin(u[1]) - p.r0 * math.sin(a), -1, False,
             lambda u: u[1] > 0.5 * math.pi),
        ]  # fmt: skip
        name, _, u = _run(_single_rhs(p), u, guards, tol)
        if name != "touchdown":
            return (CODE[name or "time_limit"],) + fail[1:]
        label = "W" if u[2] < 0.0 else "GR"
        x_to = p.r0 * math.cos(a) - u[0] * math.cos(u[1])
        u2 = _touchdown(p, a, _vx(u), _vy(u))
        guards = [
            ("back_liftoff", lambda u: _back_leg(u, x_to) - p.r0, 1, True, None),
            ("front_liftoff_in_double_stance", lambda u: u[0] - p.r0, 1, True, None),
            ("section_in_double_stance", lambda u: u[1] - 0.5 * math.pi, 1, True, None),
            *_common(p),
        ]
        name, _, u = _run(_double_rhs(p, x_to), u2, guards, tol)
        if name != "back_liftoff":
            return (CODE[name or "time_limit"],) + fail[1:]
        name, u = _until_section(p, u, tol)
        if name == "success" and label != gait:
            return (CODE["wrong_gait"],) + fail[1:]
    if name != "success":
        return (CODE[name],) + fail[1:]
    return CODE["success"], u[0], u[2]


# ---------------------------------------------------------------- the switch itself


def test_paper_numerics_settings():
    assert PAPER.rtol == 1e-6 and PAPER.atol == 1e-8
    assert PAPER.method == "rk45" and PAPER.events == "step_ends"
    assert PAPER.is_paper_numerics and not Tolerances().is_paper_numerics
    assert PAPER.t_max == Tolerances().t_max and PAPER.max_steps == Tolerances().max_steps
    assert Tolerances.paper_numerics(t_max=2.0).t_max == 2.0
    for name, value in PAPER_NUMERICS.items():
        if name in TOLERANCE_RANGES:
            lo, hi = TOLERANCE_RANGES[name]
            assert lo <= value <= hi
        else:
            assert value in TOLERANCE_CHOICES[name]
    a = PAPER.tol_array()
    assert a[layout.T_METHOD] == layout.METHOD_RK45
    assert a[layout.T_EVENTS] == layout.EVENTS_STEP_ENDS
    d = Tolerances().tol_array()
    assert d[layout.T_METHOD] == layout.METHOD_DOP853
    assert d[layout.T_EVENTS] == layout.EVENTS_DENSE
    assert Tolerances().method == TOLERANCE_CHOICES["method"][0]
    assert Tolerances().events == TOLERANCE_CHOICES["events"][0]


@pytest.mark.parametrize(
    "bad", [{"method": "ode45"}, {"method": 1}, {"events": "sparse"}, {"events": None}]
)
def test_bad_choices_are_rejected(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        Tolerances(**bad)


@pytest.mark.parametrize("tol", [PAPER, Tolerances(), Tolerances(method="rk45")])
def test_provenance_round_trip(tol):
    attrs = provenance_attrs(P, tol)
    assert attrs["tolerance_method"] == tol.method
    assert attrs["tolerance_events"] == tol.events
    assert tolerances_from_attrs(attrs) == tol
    # numpy scalars and strings, as read back from netCDF
    read = {k: (np.str_(v) if isinstance(v, str) else v) for k, v in attrs.items()}
    assert tolerances_from_attrs(read) == tol
    # results written before the switch existed read back as the default numerics
    old = {k: v for k, v in attrs.items() if k not in ("tolerance_method", "tolerance_events")}
    assert tolerances_from_attrs(old).method == "dop853"


# ---------------------------------------------------------------- against SciPy RK45


def _sample(n, seed):
    rng = np.random.default_rng(seed)
    rho = P.L * np.sqrt(rng.uniform(0.0, 1.0, n))
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    r, vy = P.from_hat(rho * np.cos(phi), rho * np.sin(phi))
    keep = r < P.r0
    return r[keep], vy[keep], rng.uniform(55.0, 80.0, n)[keep]


#: Agreement of the images with SciPy RK45 [m, m/s]: both take the same steps up to
#: rounding, so the images agree far below the tolerances (observed: <= 8e-14 on ~5000
#: random steps and on every cell where the event rule changes an outcome).
IMAGE_ATOL = 1e-12

#: Steps (820 J) whose outcome depends on the event rule: under the default rule a guard's
#: excursion past zero within one step fires; at step ends only it goes unseen, as in ode45.
#: Columns: gait, r [m], vy [m/s], alpha [deg], default outcome, paper_numerics outcome.
EVENT_RULE_CASES = (
    # vx dips below 0 within one step of the first stance; unseen, the leg lifts off too low
    ("R", 0.9786468401775698, 0.5434815471452793, 55.0, "moved_backwards", "no_touchdown"),
    # the leg briefly reaches r0 (lift-off); unseen, the stance goes on and lifts off too low
    ("R", 0.9126767764327791, 0.27161888092023007, 75.57894736842105, "success", "no_touchdown"),
    # the stance leg briefly reaches r0 before the swing foot lands: a failure becomes a W step
    ("W", 0.9786468401775698, 0.5434815471452793, 59.8421052631579,
     "liftoff_before_touchdown", "success"),
)  # fmt: skip


def _mixed_sample(gait, n_success=20, n_other=30):
    """Random (r, vy, alpha) with up to ``n_success`` successful steps (GR succeeds rarely)."""
    r, vy, alpha = _sample(3000, {"R": 1, "W": 2, "GR": 3}[gait])
    ok = slipgait.step_arrays(gait, r, vy, alpha, P, PAPER)["outcome"] == CODE["success"]
    pick = np.concatenate([np.flatnonzero(ok)[:n_success], np.flatnonzero(~ok)[:n_other]])
    return r[pick], vy[pick], alpha[pick]


@pytest.mark.parametrize("gait", ["R", "W", "GR"])
def test_matches_scipy_rk45(gait):
    r, vy, alpha = _mixed_sample(gait)
    ours = slipgait.step_arrays(gait, r, vy, alpha, P, PAPER)
    ref = [scipy_rk45_step(gait, *x, P, PAPER) for x in zip(r, vy, alpha, strict=True)]
    codes = np.array([c for c, _, _ in ref])
    np.testing.assert_array_equal(ours["outcome"], codes)
    ok = codes == CODE["success"]
    assert ok.any(), f"no successful {gait} step in the sample"
    np.testing.assert_allclose(ours["r"][ok], [x[1] for x in np.array(ref)[ok]], atol=IMAGE_ATOL)
    np.testing.assert_allclose(ours["vy"][ok], [x[2] for x in np.array(ref)[ok]], atol=IMAGE_ATOL)


def test_sweep_equals_step_arrays():
    """The sweep's shared first stance follows the same rule as a single step, bit for bit."""
    r, vy, _ = _sample(80, 4)
    alphas = np.linspace(56.0, 78.0, 6)
    maps = slipgait.sweep(r, vy, alphas, P, PAPER)
    pi, ai = np.meshgrid(np.arange(r.size), np.arange(alphas.size))
    for gait in ("R", "W", "GR"):
        view = slipgait.gait_view(maps, gait)
        single = slipgait.step_arrays(gait, r[pi], vy[pi], alphas[ai], P, PAPER)
        np.testing.assert_array_equal(single["outcome"], view["outcome"])
        np.testing.assert_array_equal(single["r"], view["r"])
        np.testing.assert_array_equal(single["vy"], view["vy"])


@pytest.mark.parametrize("case", EVENT_RULE_CASES, ids=lambda c: f"{c[0]}-{c[4]}-{c[5]}")
def test_event_rule_cases(case):
    """The event rule alone changes these outcomes, and SciPy RK45 sides with step ends."""
    gait, r, vy, alpha, default, paper = case
    assert slipgait.step(gait, r, vy, alpha, P).outcome_name == default
    dense = Tolerances.paper_numerics(events="dense")
    assert slipgait.step(gait, r, vy, alpha, P, dense).outcome_name == default
    assert slipgait.step(gait, r, vy, alpha, P, PAPER).outcome_name == paper
    assert OUTCOME_NAMES[scipy_rk45_step(gait, r, vy, alpha, P, PAPER)[0]] == paper

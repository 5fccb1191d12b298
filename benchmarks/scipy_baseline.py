"""The baseline of the benchmark: the one-step maps as a Python user would write them today.

SciPy ``solve_ivp`` (DOP853) with terminal, direction-aware events on the paper's
polar equations, one chart after the other, flight integrated as well. It implements
the same model and outcome rules as slipgait (the book's model chapter) but none of its code, so
the benchmark also cross-checks the outcome of every map it times.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

M, K, R0, G = 80.0, 15000.0, 1.0, 9.81
#: atol = ATOL_RATIO * rtol, the ratio of slipgait's defaults (1e-12 / 1e-10).
ATOL_RATIO = 1e-2


def _single(t, u):
    r, th, rd, thd = u
    return [
        rd,
        thd,
        K / M * (R0 - r) + r * thd**2 - G * np.sin(th),
        -(2 * rd * thd + G * np.cos(th)) / r,
    ]


def _double(x_to):
    def f(t, u):
        r, th, rd, thd = u
        rto = np.sqrt(r * r + x_to * x_to - 2 * r * x_to * np.cos(th))
        b = 1 - R0 / rto
        return [
            rd,
            thd,
            K / M * ((R0 - r) + b * (x_to * np.cos(th) - r)) + r * thd**2 - G * np.sin(th),
            -(K / M * b * x_to * np.sin(th) + 2 * rd * thd + G * np.cos(th)) / r,
        ]

    return f


def _event(fun, direction):
    def e(t, u):
        return fun(u)

    e.terminal = True
    e.direction = direction
    return e


def _vx(u):
    r, th, rd, thd = u
    return -rd * np.cos(th) + r * thd * np.sin(th)


def _run(rhs, u0, events, rtol, method="DOP853", t_max=5.0):
    sol = solve_ivp(
        rhs, (0.0, t_max), u0, method=method, rtol=rtol, atol=rtol * ATOL_RATIO, events=events
    )
    for i, te in enumerate(sol.t_events):
        if len(te):
            return i, te[0], sol.y_events[i][0]
    return -1, sol.t[-1], sol.y[:, -1]


def baseline_step(
    family: str,
    r: float,
    vy: float,
    alpha_deg: float,
    energy: float = 820.0,
    rtol: float = 1e-11,
    method: str = "DOP853",
):
    """One R or D map; returns (outcome name, r' [m], vy' [m/s], label).

    ``method`` is any ``solve_ivp`` method ("DOP853", "RK45", "LSODA", ...); the
    absolute tolerance is ``ATOL_RATIO * rtol`` for every chart.
    """
    a = np.radians(alpha_deg)
    omega = np.sqrt(K / M)
    L2 = 2 / K * (energy - M * G * (R0 - M * G / (2 * K)))
    q = L2 - (r - (R0 - M * G / K)) ** 2 - (vy / omega) ** 2
    if r >= R0:
        return "outside_stance_domain", np.nan, np.nan, None
    u = np.array([r, np.pi / 2, vy, omega * np.sqrt(max(q, 0.0)) / r])
    common = [_event(lambda u: u[0] * np.sin(u[1]), -1), _event(_vx, -1)]
    fails = ["fell", "moved_backwards"]
    if family == "R":
        i, t, u = _run(_single, u, [_event(lambda u: u[0] - R0, 1)] + common, rtol, method)
        if i != 0:
            return (fails[i - 1] if i > 0 else "time_limit"), np.nan, np.nan, None
        x, y = -R0 * np.cos(u[1]), R0 * np.sin(u[1])
        vx, vyf = _vx(u), u[2] * np.sin(u[1]) + u[0] * u[3] * np.cos(u[1])
        h = R0 * np.sin(a)

        def fly(t, s):
            return [s[2], s[3], 0.0, -G]

        sol = solve_ivp(
            fly,
            (0, 5.0),
            [x, y, vx, vyf],
            method=method,
            rtol=rtol,
            atol=rtol * ATOL_RATIO,
            events=[_event(lambda s: s[1] - h, -1)],
        )
        if not len(sol.t_events[0]):
            return "no_touchdown", np.nan, np.nan, None
        s = sol.y_events[0][0]
        label = "R"
    else:
        td = _event(lambda u: u[0] * np.sin(u[1]) - R0 * np.sin(a), -1)
        i, t, u = _run(_single, u, [_event(lambda u: u[0] - R0, 1)] + common + [td], rtol, method)
        if i == 0:
            return "liftoff_before_touchdown", np.nan, np.nan, None
        if i in (1, 2):
            return fails[i - 1], np.nan, np.nan, None
        if i < 0:
            return "time_limit", np.nan, np.nan, None
        label = "W" if u[2] < 0 else "GR"
        x_to = R0 * np.cos(a) - u[0] * np.cos(u[1])
        s = [0, 0, _vx(u), u[2] * np.sin(u[1]) + u[0] * u[3] * np.cos(u[1])]
        ud = np.array(
            [
                R0,
                a,
                -s[2] * np.cos(a) + s[3] * np.sin(a),
                (s[2] * np.sin(a) + s[3] * np.cos(a)) / R0,
            ]
        )
        ev = [
            _event(lambda u: np.sqrt(u[0] ** 2 + x_to**2 - 2 * u[0] * x_to * np.cos(u[1])) - R0, 1),
            _event(lambda u: u[0] - R0, 1),
            _event(lambda u: u[1] - np.pi / 2, 1),
        ] + common
        i, t, u = _run(_double(x_to), ud, ev, rtol, method)
        names = [None, "front_liftoff_in_double_stance", "section_in_double_stance"] + fails
        if i != 0:
            return (names[i] if i > 0 else "time_limit"), np.nan, np.nan, label
        u_start = u
    if family == "R":
        u_start = np.array(
            [
                R0,
                a,
                -s[2] * np.cos(a) + s[3] * np.sin(a),
                (s[2] * np.sin(a) + s[3] * np.cos(a)) / R0,
            ]
        )
    ev = [_event(lambda u: u[0] - R0, 1), _event(lambda u: u[1] - np.pi / 2, 1)] + common
    i, t, u = _run(_single, u_start, ev, rtol, method)
    if i != 1:
        names = ["liftoff_before_section", None] + fails
        return (names[i] if i >= 0 else "time_limit"), np.nan, np.nan, label
    return "success", u[0], u[2], label

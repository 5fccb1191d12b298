"""Search for every orbit of period 1 or 2 of a gait map: roots of P^p(x) - x = 0 in 2-D.

The symmetric search (:mod:`.roots`) finds fixed points on the diameter vy = 0 from sign
changes of vy'(r, 0); it misses a fixed point where vy' only touches zero (next to a
period-doubling, e.g. GR at 62.0 degree and 820 J), every asymmetric fixed point (vy != 0)
and every period-2 orbit. This module solves the 2-D system instead, with no sign change
needed.

Method (the exact choices; the book repeats them)
    Unknowns: the stereographic chart (u, w) of :mod:`.chart` (smooth up to the rim, where the
    running fixed points sit). Starts: a square grid of ``n_starts`` x ``n_starts`` points of
    the chart disk |(u, w)| < L and ``2 n_starts`` points of its diameter w = 0, those with
    r >= r0 left out; and the :data:`ORBIT_SCAN_STARTS` deepest local minima of |G| on a
    dense scan (:data:`ORBIT_SCAN` x :data:`ORBIT_SCAN` points and :data:`ORBIT_SCAN_DIAMETER`
    points of the diameter), for roots whose Newton basin is narrower than the grid (the
    running fixed points at the rim). Solver: Newton's method on
    G(z) = chart(P^p(z)) - z, all starts at once (one vectorised step call per evaluation),
    Jacobian by forward differences (step :data:`ORBIT_FD_STEP` * L), the Newton step capped
    at :data:`ORBIT_MAX_STEP` * L and damped: the longest of the steps 1, 1/2, ...
    (:data:`ORBIT_HALVINGS` of them, all tried in one step call) that decreases |G|; a start
    is dropped when a step fails or no step length decreases |G|. Converged:
    |G| < :data:`ORBIT_RESIDUAL_TOL` [m] within :data:`ORBIT_MAX_ITER` iterations.
Deduplication
    Two roots are one orbit if their points agree within :data:`ORBIT_SAME_TOL` [m] in the
    chart (for period 2, up to the order of the two points); a period-2 root whose two points
    agree is a fixed point and is left to the period-1 search.
Classification
    ``symmetric`` (period 1, |w| < :data:`SYMMETRIC_TOL`, i.e. on vy = 0), ``asymmetric``
    (period 1 off the diameter), ``period-2`` (two distinct points; ``on_diameter`` says if
    both lie on vy = 0).
Stability
    Eigenvalues of the product of the chart Jacobians of the orbit's points
    (:func:`.jacobian.stereo_jacobians`, central differences at :data:`.jacobian.JACOBIAN_TOL`);
    ``stable``: spectral radius below 1.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from slipgait.analyses.fixed_points.chart import section_from_stereo, stereo_from_section
from slipgait.analyses.fixed_points.jacobian import (
    JACOBIAN_TOL,
    eigenvalue_pairs,
    eigenvalues_by_modulus,
    spectral_radius,
    stereo_jacobians,
)
from slipgait.maps import step_arrays
from slipgait.params import Params, Tolerances, check_alpha_deg, check_gait
from slipgait.vocabulary import GAITS, is_success

__all__ = [
    "ORBIT_FD_STEP",
    "ORBIT_KINDS",
    "ORBIT_MAX_ITER",
    "ORBIT_RESIDUAL_TOL",
    "ORBIT_SAME_TOL",
    "ORBIT_STARTS",
    "SYMMETRIC_TOL",
    "Orbit",
    "OrbitSearch",
    "orbit_search",
    "search_orbits",
]

#: Starts per axis of the square grid in the chart disk [-].
ORBIT_STARTS = 9
#: Points per axis of the dense scan of |G| whose local minima are further starts [-].
ORBIT_SCAN = 41
#: Points of the diameter w = 0 in that scan [-].
ORBIT_SCAN_DIAMETER = 400
#: Local minima of the scan used as starts, smallest |G| first [-].
ORBIT_SCAN_STARTS = 24
#: Newton iterations per start [-].
ORBIT_MAX_ITER = 40
#: |chart(P^p(z)) - z| below which a start has converged [m].
ORBIT_RESIDUAL_TOL = 1e-9
#: Two roots closer than this in the chart are the same orbit point [m].
ORBIT_SAME_TOL = 1e-6
#: A period-1 root with |w| below this lies on the diameter vy = 0 [m].
SYMMETRIC_TOL = 1e-7
#: Forward-difference step of the Newton Jacobian, relative to L [-].
ORBIT_FD_STEP = 1e-7
#: Largest Newton step, relative to L [-].
ORBIT_MAX_STEP = 0.2
#: Step lengths tried by the line search, 1, 1/2, ... [-].
ORBIT_HALVINGS = 10

#: The orbit kinds, in report order.
ORBIT_KINDS = ("symmetric", "asymmetric", "period-2")


@dataclass(frozen=True)
class Orbit:
    """A periodic orbit of period 1 or 2 of a gait map at one angle.

    Attributes
    ----------
    gait : str
        "R", "W" or "GR".
    alpha : float
        Angle of attack [degree].
    period : int
        1 or 2 [steps].
    kind : str
        One of :data:`ORBIT_KINDS`.
    r, vy : tuple of float
        The orbit's points on S [m, m/s], ``period`` of each.
    on_diameter : bool
        Every point has vy = 0 (within :data:`SYMMETRIC_TOL` in the chart).
    residual : float
        |P^p(x) - x| in (r [m], vy [m/s]) at the search tolerances.
    eigenvalues : numpy.ndarray
        Complex eigenvalues of the return map's Jacobian, largest modulus first (NaN: unknown).
    stable : bool
        Spectral radius below 1 (False if unknown).
    n_starts : int
        Starts that converged to this orbit [-].
    """

    gait: str
    alpha: float
    period: int
    kind: str
    r: tuple[float, ...]
    vy: tuple[float, ...]
    on_diameter: bool
    residual: float
    eigenvalues: NDArray = field(repr=False)
    stable: bool
    n_starts: int

    @property
    def spectral_radius(self) -> float:
        """Largest eigenvalue modulus [-] (NaN if unknown)."""
        return float(spectral_radius(self.eigenvalues))

    def as_dict(self) -> dict:
        """Plain dict (numbers, strings, lists); eigenvalues as [re, im] pairs."""
        return {
            "gait": self.gait,
            "alpha": self.alpha,
            "period": self.period,
            "kind": self.kind,
            "r": list(self.r),
            "vy": list(self.vy),
            "on_diameter": bool(self.on_diameter),
            "residual": self.residual,
            "eigenvalues": eigenvalue_pairs(self.eigenvalues),
            "spectral_radius": self.spectral_radius,
            "stable": bool(self.stable),
            "n_starts": self.n_starts,
        }


def _grid(params: Params, n: int, n_diameter: int) -> NDArray:
    """Chart points (k, 2) [m]: an n x n grid and n_diameter points of w = 0, r < r0."""
    big_l = params.L
    axis = np.linspace(-big_l, big_l, int(n) + 2)[1:-1]
    u, w = (a.ravel() for a in np.meshgrid(axis, axis, indexing="ij"))
    diameter = np.linspace(-big_l, big_l, int(n_diameter) + 2)[1:-1]
    u = np.concatenate([u, diameter])
    w = np.concatenate([w, np.zeros_like(diameter)])
    r, _ = section_from_stereo(params, u, w)
    keep = (np.hypot(u, w) < big_l) & (np.asarray(r) < params.r0)
    return np.stack([u[keep], w[keep]], axis=1)


def _starts(params: Params, n: int) -> NDArray:
    """The regular starts (k, 2) [m]: an n x n grid and 2n diameter points of the disk."""
    if int(n) != n or n < 1:
        raise ValueError(f"n_starts must be a positive integer, got {n!r}")
    return _grid(params, n, 2 * int(n))


def _local_minima(values: NDArray, n: int) -> NDArray:
    """Indices of the scan points whose |G| is below all their grid neighbours'.

    ``values`` holds the n x n grid (row-major, NaN where the step failed), then the
    diameter points; both are tested against their own neighbours only.
    """
    v = np.where(np.isfinite(values), values, np.inf)
    grid, line = v[: n * n].reshape(n, n), v[n * n :]
    pad = np.pad(grid, 1, constant_values=np.inf)
    best = np.isfinite(grid)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                best &= grid <= pad[1 + di : 1 + di + n, 1 + dj : 1 + dj + n]
    lpad = np.pad(line, 1, constant_values=np.inf)
    lbest = np.isfinite(line) & (line <= lpad[:-2]) & (line <= lpad[2:])
    return np.concatenate([np.flatnonzero(best.ravel()), n * n + np.flatnonzero(lbest)])


def _scan_starts(gait, alphas, period, params, tol) -> tuple[NDArray, NDArray]:
    """Extra starts (k, 2) [m] and their angles: local minima of |G| on a dense scan.

    The scan (:data:`ORBIT_SCAN` squared grid points and :data:`ORBIT_SCAN_DIAMETER` diameter
    points of the chart disk, at every angle) keeps every point (failed ones as NaN) so that
    the neighbours are the grid's; the :data:`ORBIT_SCAN_STARTS` smallest minima of each
    angle are returned.
    """
    n, big_l = ORBIT_SCAN, params.L
    axis = np.linspace(-big_l, big_l, n + 2)[1:-1]
    u, w = (a.ravel() for a in np.meshgrid(axis, axis, indexing="ij"))
    diameter = np.linspace(-big_l, big_l, ORBIT_SCAN_DIAMETER + 2)[1:-1]
    z = np.stack([np.concatenate([u, diameter]), np.concatenate([w, 0.0 * diameter])], axis=1)
    r, _ = section_from_stereo(params, z[:, 0], z[:, 1])
    usable = np.flatnonzero((np.hypot(z[:, 0], z[:, 1]) < big_l) & (np.asarray(r) < params.r0))
    n_a = alphas.size
    g, ok = _residual(
        gait, np.tile(z[usable], (n_a, 1)), np.repeat(alphas, usable.size), period, params, tol
    )
    norm = np.where(ok, np.hypot(g[:, 0], g[:, 1]), np.nan).reshape(n_a, usable.size)
    starts, angles = [], []
    for i, alpha in enumerate(alphas):
        values = np.full(z.shape[0], np.nan)
        values[usable] = norm[i]
        idx = _local_minima(values, n)
        idx = idx[np.argsort(values[idx], kind="stable")][:ORBIT_SCAN_STARTS]
        starts.append(z[idx])
        angles.append(np.full(idx.size, alpha))
    return np.concatenate(starts), np.concatenate(angles)


def _apply(gait, z, alpha, period, params, tol) -> tuple[NDArray, NDArray]:
    """Chart images (k, 2) of ``period`` steps from chart points z, and which succeeded.

    ``alpha`` [degree] is one angle or one per point: the whole search is one step call per
    evaluation (a call has a fixed cost that dominates when few points are left).
    """
    z = np.asarray(z, dtype=np.float64).reshape(-1, 2)
    alpha = np.broadcast_to(np.asarray(alpha, dtype=np.float64), (z.shape[0],))
    ok = np.hypot(z[:, 0], z[:, 1]) < params.L
    r, vy = (np.asarray(x, dtype=np.float64) for x in section_from_stereo(params, z[:, 0], z[:, 1]))
    r, vy = r.copy(), vy.copy()
    for _ in range(period):
        idx = np.flatnonzero(ok)
        if idx.size == 0:
            break
        res = step_arrays(gait, r[idx], vy[idx], alpha[idx], params, tol)
        good = is_success(res["outcome"]) & np.isfinite(res["r"]) & np.isfinite(res["vy"])
        ok[idx[~good]] = False
        r[idx[good]], vy[idx[good]] = res["r"][good], res["vy"][good]
    img = np.full_like(z, np.nan)
    if ok.any():
        u, w = stereo_from_section(params, r[ok], vy[ok])
        img[ok, 0], img[ok, 1] = u, w
    return img, ok


def _residual(gait, z, alpha, period, params, tol) -> tuple[NDArray, NDArray]:
    img, ok = _apply(gait, z, alpha, period, params, tol)
    return img - z, ok


def _newton_jacobian(gait, z, g0, alpha, period, params, tol):
    """Forward-difference Jacobians (k, 2, 2) of G at z; ok (k,) where both columns exist."""
    hh = ORBIT_FD_STEP * params.L
    k = z.shape[0]
    pert = np.concatenate([z + [hh, 0.0], z + [0.0, hh]])
    g, ok = _residual(gait, pert, np.tile(alpha, 2), period, params, tol)
    jac = np.stack([(g[:k] - g0) / hh, (g[k:] - g0) / hh], axis=2)
    return jac, ok[:k] & ok[k:]


def _line_search(gait, z, g, dz, alpha, period, params, tol):
    """Damped update: the longest of the steps dz / 2^j (j < ORBIT_HALVINGS) that decreases
    |G|, all tried in one step call; returns z, G and which were accepted (k,)."""
    k = z.shape[0]
    lam = 0.5 ** np.arange(ORBIT_HALVINGS)
    trial = (z[None] + lam[:, None, None] * dz[None]).reshape(-1, 2)
    gt, ok = _residual(gait, trial, np.tile(alpha, lam.size), period, params, tol)
    gt, ok = gt.reshape(lam.size, k, 2), ok.reshape(lam.size, k)
    norm0 = np.hypot(g[:, 0], g[:, 1])
    with np.errstate(invalid="ignore"):
        better = ok & (np.hypot(gt[..., 0], gt[..., 1]) < (1.0 - 1e-4 * lam[:, None]) * norm0)
    accepted = better.any(axis=0)
    pick = np.argmax(better, axis=0)  # the first (longest) step that decreases |G|
    rows = np.arange(k)
    z_new = np.where(accepted[:, None], trial.reshape(lam.size, k, 2)[pick, rows], z)
    g_new = np.where(accepted[:, None], gt[pick, rows], g)
    return z_new, g_new, accepted


def _newton(gait, starts, alpha, period, params, tol) -> tuple[NDArray, NDArray]:
    """Converged chart roots (m, 2) of G from the starts (all at once), and their angles."""
    z = starts.copy()
    alpha = np.asarray(alpha, dtype=np.float64)
    g, active = _residual(gait, z, alpha, period, params, tol)
    converged = np.zeros(z.shape[0], dtype=bool)
    cap = ORBIT_MAX_STEP * params.L
    for _ in range(ORBIT_MAX_ITER):
        done = active & (np.hypot(g[:, 0], g[:, 1]) < ORBIT_RESIDUAL_TOL)
        converged |= done
        active &= ~done
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        jac, ok = _newton_jacobian(gait, z[idx], g[idx], alpha[idx], period, params, tol)
        det = np.linalg.det(np.where(ok[:, None, None], jac, np.eye(2)))
        ok &= np.isfinite(det) & (det != 0.0)
        dz = np.zeros((idx.size, 2))
        if ok.any():
            dz[ok] = np.linalg.solve(jac[ok], -g[idx][ok][:, :, None])[:, :, 0]
        size = np.hypot(dz[:, 0], dz[:, 1])
        dz *= np.minimum(1.0, cap / np.maximum(size, 1e-300))[:, None]
        zn, gn, acc = _line_search(gait, z[idx], g[idx], dz, alpha[idx], period, params, tol)
        acc &= ok
        z[idx], g[idx] = zn, gn
        active[idx[~acc]] = False
    converged |= active & (np.hypot(g[:, 0], g[:, 1]) < ORBIT_RESIDUAL_TOL)
    return z[converged], alpha[converged]


def _same_orbit(a: NDArray, b: NDArray) -> bool:
    """The two orbits' point sets agree within ORBIT_SAME_TOL (any cyclic order)."""
    return any(
        np.max(np.hypot(*(np.roll(b, s, axis=0) - a).T)) < ORBIT_SAME_TOL for s in range(len(a))
    )


def _unique_orbits(gait, roots, alphas, period, params, tol) -> list[tuple[float, NDArray, int]]:
    """Distinct orbits (angle, chart points (period, 2), starts converged to it)."""
    pts = [roots]
    for _ in range(period - 1):
        img, ok = _apply(gait, pts[-1], alphas, 1, params, tol)
        pts.append(np.where(ok[:, None], img, np.nan))
    orbit = np.stack(pts, axis=1)  # (m, period, 2)
    found: list[list] = []
    for alpha, o in zip(alphas, orbit, strict=True):
        if not np.all(np.isfinite(o)):
            continue
        if period > 1 and np.max(np.hypot(*(o - o[0]).T)) < ORBIT_SAME_TOL:
            continue  # a fixed point: the period-1 search reports it
        for entry in found:
            if entry[0] == alpha and _same_orbit(entry[1], o):
                entry[2] += 1
                break
        else:
            found.append([float(alpha), o, 1])
    return [(a, o, n) for a, o, n in found]


def _make_orbits(gait, found, period, params, tol) -> list[Orbit]:
    """Classify the orbits and compute their residuals and eigenvalues (batched steps)."""
    if not found:
        return []
    alphas = np.array([a for a, _, _ in found])
    pts = np.stack([o for _, o, _ in found])  # (m, period, 2)
    r, vy = (np.asarray(x, dtype=np.float64) for x in section_from_stereo(params, *pts.T))
    r, vy = r.T, vy.T  # (m, period)
    jac = stereo_jacobians(
        gait, r.ravel(), vy.ravel(), np.repeat(alphas, period), params, JACOBIAN_TOL
    ).reshape(len(found), period, 2, 2)
    img, ok = _apply(gait, pts[:, 0], alphas, period, params, tol)
    r1, vy1 = section_from_stereo(params, img[:, 0], img[:, 1])
    residual = np.where(ok, np.hypot(np.asarray(r1) - r[:, 0], np.asarray(vy1) - vy[:, 0]), np.nan)
    out = []
    for i, (alpha, o, n) in enumerate(found):
        monodromy = np.eye(2)
        for k in range(period):
            monodromy = jac[i, k] @ monodromy
        eig = eigenvalues_by_modulus(monodromy)
        on_diameter = bool(np.all(np.abs(o[:, 1]) < SYMMETRIC_TOL))
        kind = "period-2" if period == 2 else ("symmetric" if on_diameter else "asymmetric")
        rho = float(spectral_radius(eig))
        out.append(
            Orbit(
                gait=gait,
                alpha=float(alpha),
                period=int(period),
                kind=kind,
                r=tuple(float(x) for x in r[i]),
                vy=tuple(np.where(np.abs(o[:, 1]) < SYMMETRIC_TOL, 0.0, vy[i]).tolist()),
                on_diameter=on_diameter,
                residual=float(residual[i]),
                eigenvalues=eig,
                stable=bool(np.isfinite(rho) and rho < 1.0),
                n_starts=int(n),
            )
        )
    return out


def _search_gait(gait, alphas, periods, params, tol, n_starts) -> list[Orbit]:
    """The orbits of one gait at every angle: every Newton iteration is one step call."""
    grid = _starts(params, n_starts)
    out = []
    for period in sorted(set(periods)):
        # the regular grid, and the local minima of |G| on a dense scan: a root whose
        # Newton basin is narrower than the grid (the running rim) still gets a start
        scan, scan_alpha = _scan_starts(gait, alphas, period, params, tol)
        starts = np.concatenate([np.tile(grid, (alphas.size, 1)), scan])
        angles = np.concatenate([np.repeat(alphas, grid.shape[0]), scan_alpha])
        roots, root_alpha = _newton(gait, starts, angles, period, params, tol)
        found = _unique_orbits(gait, roots, root_alpha, period, params, tol)
        out.extend(_make_orbits(gait, found, period, params, tol))
    return sorted(out, key=lambda o: (o.alpha, o.period, o.r[0], o.vy[0]))


def _check_periods(periods: Sequence[int]) -> None:
    if not periods or any(p not in (1, 2) for p in periods):
        raise ValueError(f"periods must be 1 and/or 2, got {periods!r}")


def search_orbits(
    gait: str,
    alpha_deg: float,
    params: Params | None = None,
    tol: Tolerances | None = None,
    periods: Sequence[int] = (1, 2),
    n_starts: int = ORBIT_STARTS,
) -> list[Orbit]:
    """Every orbit of period 1 or 2 of one gait map at one angle that the starts reach.

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Gait map.
    alpha_deg : float
        Angle of attack [degree], in (0, 90].
    params : Params, optional
        Model parameters and energy (default: paper Table I at 820 J).
    tol : Tolerances, optional
        Integrator tolerances of the search.
    periods : sequence of int, optional
        Periods searched (1 and/or 2) [steps].
    n_starts : int, optional
        Starts per axis of the grid in the chart disk [-].

    Returns
    -------
    list of Orbit
        Sorted by period, then by the first point's r.

    Raises
    ------
    ValueError
        Unknown gait, alpha out of (0, 90], a period other than 1 or 2, or bad ``n_starts``.
    """
    params = params or Params()
    tol = tol or Tolerances()
    _check_periods(periods)
    alpha = np.array([check_alpha_deg(alpha_deg)])
    return _search_gait(check_gait(gait), alpha, periods, params, tol, n_starts)


@dataclass
class OrbitSearch:
    """The orbit search over a grid of angles, for every gait.

    Attributes
    ----------
    alphas : numpy.ndarray
        Searched angles [degree].
    gaits : tuple of str
        Searched gaits.
    orbits : list of Orbit
        Every orbit found.
    settings : dict
        The search's parameters (starts, tolerances, periods).
    """

    alphas: NDArray
    gaits: tuple[str, ...]
    orbits: list[Orbit]
    settings: dict

    def summary(self) -> dict:
        """Per gait: counts by kind, stable counts, smallest spectral radius and where."""
        out = {}
        for g in self.gaits:
            mine = [o for o in self.orbits if o.gait == g]
            rho = [o.spectral_radius for o in mine if np.isfinite(o.spectral_radius)]
            best = min((o for o in mine if np.isfinite(o.spectral_radius)),
                       key=lambda o: o.spectral_radius, default=None)  # fmt: skip
            stable = [o for o in mine if o.stable]
            out[g] = {
                "n_orbits": len(mine),
                "n_orbits_by_kind": {k: sum(o.kind == k for o in mine) for k in ORBIT_KINDS},
                "n_stable": len(stable),
                "n_stable_by_kind": {k: sum(o.kind == k for o in stable) for k in ORBIT_KINDS},
                "stable_alphas": sorted({o.alpha for o in stable}),
                "n_alpha_with_orbits": len({o.alpha for o in mine}),
                "min_spectral_radius": min(rho) if rho else float("nan"),
                "min_spectral_radius_alpha": best.alpha if best else float("nan"),
                "min_spectral_radius_kind": best.kind if best else None,
            }
        return out

    def as_dict(self) -> dict:
        """Plain dict: the angle grid, the settings, the summary and every orbit."""
        a = self.alphas
        return {
            "alpha": [float(x) for x in a],
            "n_alpha": int(a.size),
            "alpha_min_deg": float(a.min()) if a.size else float("nan"),
            "alpha_max_deg": float(a.max()) if a.size else float("nan"),
            "d_alpha_deg": float(np.mean(np.diff(a))) if a.size > 1 else float("nan"),
            "gaits": list(self.gaits),
            "settings": dict(self.settings),
            "summary": self.summary(),
            "orbits": [o.as_dict() for o in self.orbits],
        }


def orbit_search(
    alphas: Sequence[float] | NDArray,
    params: Params | None = None,
    tol: Tolerances | None = None,
    gaits: Sequence[str] = GAITS,
    periods: Sequence[int] = (1, 2),
    n_starts: int = ORBIT_STARTS,
) -> OrbitSearch:
    """:func:`search_orbits` for every gait and every angle of a grid.

    Parameters
    ----------
    alphas : sequence of float
        Angles of attack [degree] (may be coarser than the continuation's grid).
    params, tol, periods, n_starts
        As for :func:`search_orbits`.
    gaits : sequence of str, optional
        Gait maps searched (default all).

    Returns
    -------
    OrbitSearch
        Every orbit found, with the settings of the search.
    """
    params = params or Params()
    tol = tol or Tolerances()
    _check_periods(periods)
    a = np.asarray([check_alpha_deg(float(x)) for x in np.atleast_1d(alphas)], dtype=np.float64)
    orbits = [
        o for g in gaits for o in _search_gait(check_gait(g), a, periods, params, tol, n_starts)
    ]
    settings = {
        "periods": [int(p) for p in sorted(set(periods))],
        "n_starts_per_axis": int(n_starts),
        "n_starts": int(_starts(params, n_starts).shape[0]),
        "scan_per_axis": ORBIT_SCAN,
        "scan_diameter": ORBIT_SCAN_DIAMETER,
        "scan_starts": ORBIT_SCAN_STARTS,
        "max_iter": ORBIT_MAX_ITER,
        "residual_tol_m": ORBIT_RESIDUAL_TOL,
        "same_tol_m": ORBIT_SAME_TOL,
        "symmetric_tol_m": SYMMETRIC_TOL,
        "fd_step_relative": ORBIT_FD_STEP,
        "rtol": tol.rtol,
        "atol": tol.atol,
        "jacobian_rtol": JACOBIAN_TOL.rtol,
        "jacobian_atol": JACOBIAN_TOL.atol,
    }
    return OrbitSearch(alphas=a, gaits=tuple(check_gait(g) for g in gaits), orbits=orbits,
                       settings=settings)  # fmt: skip

"""Public one-step maps: validated inputs, degrees in, named results out.

Everything here wraps a kernel of :mod:`slipgait.core.maps`; this layer checks
the inputs, converts degrees to radians, allocates the output buffers and turns
integer codes into names.
"""

from __future__ import annotations

import contextlib
import math
import numbers
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .core import layout
from .core import maps as kernels
from .core.outcomes import GAIT_NAMES, OUTCOME_NAMES
from .memory import (
    MemoryRequestError,
    available_memory_bytes,
    check_memory,
    estimate_step_arrays_bytes,
    estimate_sweep_bytes,
)
from .motion import Trajectory
from .params import Params, Tolerances, check_alpha_deg, check_gait
from .vocabulary import Family, Gait, Outcome

__all__ = [
    "StepResult",
    "Trajectory",
    "step",
    "step_arrays",
    "sweep",
    "gait_view",
    "iterate",
    "trajectory",
    "gait_code",
    "numba_threads",
    "MemoryRequestError",
    "available_memory_bytes",
    "check_memory",
    "estimate_sweep_bytes",
    "estimate_step_arrays_bytes",
]


def gait_code(gait: str) -> int:
    """Integer label of a gait name (R -> 1, W -> 2, GR -> 3)."""
    return Gait.parse(gait).code


@contextlib.contextmanager
def numba_threads(threads: int | None) -> Iterator[None]:
    """Run the parallel kernels inside the block on ``threads`` threads (None: unchanged)."""
    if threads is None:
        yield
        return
    import numba

    n = int(threads)
    if n < 1:
        raise ValueError(f"threads must be a positive integer, got {threads!r}")
    old = numba.get_num_threads()
    numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))
    try:
        yield
    finally:
        numba.set_num_threads(old)


def _none_if_nan(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


@dataclass(frozen=True, repr=False)
class StepResult:
    """Outcome of one step on the section S.

    Attributes
    ----------
    ok : bool
        True when a step of the requested gait reached S.
    outcome : int
        Outcome code (:class:`slipgait.Outcome`, :data:`slipgait.OUTCOME_NAMES`).
    outcome_name : str
        Name of the code (``"success"``, ``"fell"``, ...).
    gait : str or None
        Label of the step that actually happened ("R", "W", "GR"), None if none.
    r : float
        Leg length on S after the step [m]; NaN when not ok.
    vy : float
        Vertical velocity on S after the step [m/s]; NaN when not ok.
    vx : float
        Horizontal velocity on S after the step [m/s]; NaN when not ok.
    step_time : float
        Time from S to S [s]; NaN when not ok.
    step_length : float
        Distance between the stance feet at the two crossings of S [m].
    energy_error : float
        |E_after - E| [J]; NaN when not ok.

    Examples
    --------
    >>> import slipgait
    >>> slipgait.step("W", 0.976289775, 0.0, 70.0)  # doctest: +ELLIPSIS
    StepResult(W success: r = 0.97629 m, vy = ... m/s, vx = 1.1135 m/s, T = 0.4192 s, ...)
    """

    ok: bool
    outcome: int
    outcome_name: str
    gait: str | None
    r: float
    vy: float
    vx: float
    step_time: float
    step_length: float
    energy_error: float

    @classmethod
    def from_buffer(cls, requested: int, code: int, out: NDArray) -> StepResult:
        label = int(out[layout.OUT_GAIT]) if math.isfinite(out[layout.OUT_GAIT]) else 0
        ok = code == Outcome.SUCCESS
        return cls(
            ok=ok,
            outcome=int(code),
            outcome_name=OUTCOME_NAMES[int(code)],
            gait=GAIT_NAMES[label] if label else None,
            r=float(out[layout.OUT_R]),
            vy=float(out[layout.OUT_VY]),
            vx=float(out[layout.OUT_VX]),
            step_time=float(out[layout.OUT_STEP_TIME]),
            step_length=float(out[layout.OUT_STEP_LENGTH]),
            energy_error=float(out[layout.OUT_ENERGY_ERROR]),
        )

    def __repr__(self) -> str:
        gait = self.gait or "-"
        if not self.ok:
            return f"StepResult({gait} failed: {self.outcome_name})"
        return (
            f"StepResult({gait} {self.outcome_name}: r = {self.r:.5f} m, vy = {self.vy:.3g} m/s, "
            f"vx = {self.vx:.4f} m/s, T = {self.step_time:.4f} s, "
            f"length = {self.step_length:.4f} m)"
        )

    @property
    def description(self) -> str:
        """One sentence saying what happened (:attr:`slipgait.Outcome.description`)."""
        return Outcome(self.outcome).description

    def to_dict(self) -> dict:
        """The same as :meth:`as_dict`."""
        return self.as_dict()

    def as_dict(self) -> dict:
        """JSON-ready dict (NaN becomes None): ``ok``, ``outcome`` (name), ``outcome_code``,
        ``gait``, ``r`` [m], ``vy``, ``vx`` [m/s], ``step_time`` [s], ``step_length`` [m],
        ``energy_error`` [J]."""
        return {
            "ok": self.ok,
            "outcome": self.outcome_name,
            "outcome_code": self.outcome,
            "gait": self.gait,
            "r": _none_if_nan(self.r) if self.ok else None,
            "vy": _none_if_nan(self.vy) if self.ok else None,
            "vx": _none_if_nan(self.vx) if self.ok else None,
            "step_time": _none_if_nan(self.step_time),
            "step_length": _none_if_nan(self.step_length),
            "energy_error": _none_if_nan(self.energy_error),
        }


def step(
    gait: str,
    r: float,
    vy: float,
    alpha_deg: float,
    params: Params | None = None,
    tol: Tolerances | None = None,
) -> StepResult:
    """One step of ``gait`` from the section point (r, vy) at angle of attack alpha.

    Parameters
    ----------
    gait : {"R", "W", "GR"}
        Running, walking or grounded running. W and GR are the double-support map
        with the other label counted as a failure (``wrong_gait``).
    r : float
        Leg length on S [m].
    vy : float
        Vertical speed on S [m/s].
    alpha_deg : float
        Angle of attack from the horizontal [degree], in (0, 90].
    params : Params, optional
        Model parameters and energy (default: the paper's Table I).
    tol : Tolerances, optional
        Integrator settings.

    Returns
    -------
    StepResult

    Raises
    ------
    ValueError
        Unknown gait, alpha outside (0, 90], or (r, vy) not on the energy disk.
    """
    params = params or Params()
    tol = tol or Tolerances()
    code_gait = gait_code(gait)
    alpha = check_alpha_deg(alpha_deg)
    params.check_point(r, vy)
    out = np.empty(layout.N_OUT)
    rec = np.empty((0, layout.N_SAMPLE))
    count = np.zeros(1, dtype=np.int64)
    code = kernels.gait_map(
        code_gait,
        float(r),
        float(vy),
        math.radians(alpha),
        params.model_array(),
        tol.tol_array(),
        out,
        rec,
        count,
        0.0,
        0.0,
        0.0,
    )
    return StepResult.from_buffer(code_gait, code, out)


def _as_1d(name: str, values: ArrayLike) -> NDArray[np.float64]:
    a = np.ascontiguousarray(np.atleast_1d(np.asarray(values, dtype=float)))
    if a.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {a.shape}")
    return a


def _alphas_rad(alphas_deg: ArrayLike) -> NDArray[np.float64]:
    a = _as_1d("alphas_deg", alphas_deg)
    bad = ~np.isfinite(a) | (a <= 0.0) | (a > 90.0)
    if bad.any():
        raise ValueError(f"alpha must lie in (0, 90] degrees, got {a[bad][0]!r}")
    return np.radians(a)


def _unpack(out: NDArray, outcome: NDArray) -> dict[str, NDArray]:
    return {
        "r": out[..., layout.OUT_R],
        "vy": out[..., layout.OUT_VY],
        "vx": out[..., layout.OUT_VX],
        "outcome": outcome.astype(np.int8),
        "gait": np.nan_to_num(out[..., layout.OUT_GAIT], nan=0.0).astype(np.int8),
        "step_time": out[..., layout.OUT_STEP_TIME],
        "step_length": out[..., layout.OUT_STEP_LENGTH],
        "energy_error": out[..., layout.OUT_ENERGY_ERROR],
    }


def step_arrays(
    gait: str,
    r: ArrayLike,
    vy: ArrayLike,
    alpha_deg: ArrayLike,
    params: Params | None = None,
    tol: Tolerances | None = None,
) -> dict[str, NDArray]:
    """One ``gait`` step for each element of the broadcast arrays (r, vy, alpha), in parallel.

    Points off the energy disk are not rejected: they get the outcome
    ``invalid_state``, so the function can be used inside root finders.

    Returns
    -------
    dict
        Arrays ``r``, ``vy``, ``vx`` [m, m/s], ``outcome`` (int8), ``gait`` (int8
        label), ``step_time`` [s], ``step_length`` [m], ``energy_error`` [J].

    Raises
    ------
    MemoryRequestError
        If the arrays (:func:`estimate_step_arrays_bytes`) exceed the available memory.
    """
    params = params or Params()
    tol = tol or Tolerances()
    code_gait = gait_code(gait)
    rb, vb, ab = np.broadcast_arrays(
        np.asarray(r, float), np.asarray(vy, float), np.asarray(alpha_deg, float)
    )
    shape = rb.shape
    # broadcasting made views; the copies and images below are checked before they exist
    check_memory(
        estimate_step_arrays_bytes(rb.size),
        f"step_arrays of {rb.size} elements",
        "use fewer points or angles per call",
    )
    rr, vv = _as_1d("r", rb.ravel()), _as_1d("vy", vb.ravel())
    aa = _alphas_rad(ab.ravel()) if ab.size else ab.ravel()
    out = np.empty((rr.size, layout.N_OUT))
    outcome = np.empty(rr.size, dtype=np.int64)
    kernels.map_elementwise(
        code_gait, rr, vv, aa, params.model_array(), tol.tol_array(), out, outcome
    )
    return {k: v.reshape(shape) for k, v in _unpack(out, outcome).items()}


def sweep(
    r: ArrayLike,
    vy: ArrayLike,
    alphas_deg: ArrayLike,
    params: Params | None = None,
    tol: Tolerances | None = None,
    families: Sequence[str] = ("R", "D"),
    progress: bool | Callable[[int, int], None] = False,
    chunk_points: int = 2048,
) -> dict[str, NDArray]:
    """One-step maps R_alpha and D_alpha for every point and angle, on both cores.

    Parameters
    ----------
    r, vy : array_like (n_point,)
        Section points [m, m/s].
    alphas_deg : array_like (n_alpha,)
        Angles of attack [degree].
    families : sequence of {"R", "D"}
        Which maps to compute.
    progress : bool or callable
        True draws a progress bar on stderr; a callable gets ``(done, total)``
        point counts after each chunk.
    chunk_points : int
        Points per kernel call (the granularity of the progress report), an integer >= 1.

    Returns
    -------
    dict
        For each family F: ``F_r``, ``F_vy``, ``F_vx``, ``F_outcome`` (int8),
        ``F_step_time``, ``F_step_length``, ``F_energy_error`` of shape
        (n_alpha, n_point), plus ``D_gait`` (int8 label). Failed entries are NaN.

    Raises
    ------
    ValueError
        On a bad ``chunk_points``, family, angle or unequal ``r`` and ``vy``.
    MemoryRequestError
        If the result (:func:`estimate_sweep_bytes`) exceeds the available memory.
    """
    params = params or Params()
    tol = tol or Tolerances()
    # a chunk size < 1 skipped the kernel loop and returned uninitialised memory
    if isinstance(chunk_points, bool) or not isinstance(chunk_points, numbers.Integral):
        raise ValueError(f"chunk_points must be an integer >= 1, got {chunk_points!r}")
    if chunk_points < 1:
        raise ValueError(f"chunk_points must be an integer >= 1, got {chunk_points!r}")
    chunk_points = int(chunk_points)
    rr, vv = _as_1d("r", r), _as_1d("vy", vy)
    if rr.shape != vv.shape:
        raise ValueError(f"r and vy must have the same length, got {rr.size} and {vv.size}")
    alphas = _alphas_rad(alphas_deg)
    fams = tuple(families)
    for f in fams:
        if f not in ("R", "D"):
            raise ValueError(f"unknown map family {f!r}: expected 'R' or 'D'")
    model, tolv = params.model_array(), tol.tol_array()
    n_point, n_alpha = rr.size, alphas.size
    chunk_bytes = n_alpha * min(chunk_points, n_point) * (layout.N_OUT + 1) * 8
    check_memory(
        estimate_sweep_bytes(n_point, n_alpha, len(fams)) + chunk_bytes,
        f"sweep of {n_point} points x {n_alpha} angles",
        "use fewer points or angles, or run the workflow (it sweeps in chunks)",
    )
    report = _progress_reporter(progress, n_point * len(fams))
    result: dict[str, NDArray] = {}
    done = 0
    for fam in fams:
        out = np.empty((n_alpha, n_point, layout.N_OUT))
        outcome = np.empty((n_alpha, n_point), dtype=np.int64)
        kernel = kernels.sweep_running if fam == "R" else kernels.sweep_double_support
        for start in range(0, n_point, chunk_points):
            stop = min(start + chunk_points, n_point)
            o = np.empty((n_alpha, stop - start, layout.N_OUT))
            c = np.empty((n_alpha, stop - start), dtype=np.int64)
            kernel(rr[start:stop], vv[start:stop], alphas, model, tolv, o, c)
            out[:, start:stop] = o
            outcome[:, start:stop] = c
            done += stop - start
            report(done)
        fields = _unpack(out, outcome)
        for key, value in fields.items():
            if key == "gait" and fam == "R":
                continue
            result[f"{fam}_{key}"] = value
    report(None)
    return result


def _progress_reporter(progress, total: int) -> Callable[[int | None], None]:
    import sys

    if callable(progress):
        return lambda done: progress(done, total) if done is not None else None
    if not progress:
        return lambda done: None

    def draw(done: int | None) -> None:
        if done is None:
            sys.stderr.write("\n")
            return
        width = 40
        filled = int(width * done / max(total, 1))
        sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} points")
        sys.stderr.flush()

    return draw


#: The per-step quantities of a map family (``R_<key>``, ``D_<key>`` of a :func:`sweep` result).
STEP_KEYS = ("r", "vy", "vx", "outcome", "step_time", "step_length", "energy_error")


def gait_view(
    maps: dict[str, NDArray], gait: str, keys: Sequence[str] = STEP_KEYS
) -> dict[str, NDArray]:
    """The one-step map of one gait from a :func:`sweep` result.

    R is the running family; W and GR are the double-support family with the
    other label turned into the outcome ``wrong_gait`` (and NaN images). ``keys`` selects
    the quantities returned (default :data:`STEP_KEYS`, all); only they need to be in
    ``maps`` (with ``D_gait`` and ``D_outcome`` for W and GR).
    """
    gait = check_gait(gait)
    unknown = [k for k in keys if k not in STEP_KEYS]
    if unknown:
        raise ValueError(f"unknown step quantities {unknown}: expected some of {STEP_KEYS}")
    if Gait.parse(gait).family is Family.R:
        return {k: np.asarray(maps[f"R_{k}"]) for k in keys}
    label = np.asarray(maps["D_gait"])
    outcome = np.asarray(maps["D_outcome"]).copy()
    wrong = (outcome == Outcome.SUCCESS) & (label != Gait.parse(gait).code)
    outcome[wrong] = Outcome.WRONG_GAIT
    view = {"outcome": outcome} if "outcome" in keys else {}
    for k in keys:
        if k != "outcome":
            v = np.asarray(maps[f"D_{k}"], dtype=float).copy()
            v[wrong] = np.nan
            view[k] = v
    return view


def iterate(
    gaits: str | Sequence[str],
    r: float,
    vy: float,
    alphas_deg: Sequence[float],
    params: Params | None = None,
    tol: Tolerances | None = None,
) -> list[StepResult]:
    """Steps from (r, vy) under a sequence of angles; stops after the first failure.

    ``gaits`` is one gait for every step or a sequence as long as ``alphas_deg``.
    """
    alphas = list(alphas_deg)
    labels = [gaits] * len(alphas) if isinstance(gaits, str) else list(gaits)
    if len(labels) != len(alphas):
        raise ValueError(f"got {len(labels)} gaits for {len(alphas)} angles")
    params = params or Params()
    results = []
    for g, a in zip(labels, alphas, strict=True):
        res = step(g, r, vy, a, params, tol)
        results.append(res)
        if not res.ok:
            break
        r, vy = res.r, res.vy
    return results


def trajectory(
    r: float,
    vy: float,
    alphas_deg: Sequence[float],
    gaits: str | Sequence[str],
    params: Params | None = None,
    tol: Tolerances | None = None,
    dt: float = 0.002,
) -> Trajectory:
    """Sample the continuous motion of a sequence of steps from (r, vy) on S.

    Samples are taken every ``dt`` [s] on the integrator's dense output, plus
    every chart switch exactly. Stops after the first failed step (its samples
    up to the failure are kept).

    Parameters
    ----------
    r, vy : float
        Start point on S [m, m/s].
    alphas_deg : sequence of float
        Angle of attack of each step [degree].
    gaits : str or sequence of str
        One gait for every step, or one per step.
    params, tol : Params, Tolerances, optional
        Model and integrator (defaults: the paper's).
    dt : float
        Sampling interval [s].

    Returns
    -------
    Trajectory
        Samples, steps, and the derived ground reaction forces and energies.

    Examples
    --------
    >>> import slipgait
    >>> tr = slipgait.trajectory(0.976289775, 0.0, [70.0] * 2, "W")
    >>> tr  # doctest: +ELLIPSIS
    Trajectory(W,W: 2 of 2 steps; ... samples, 0.838 s, ... m; E = 820 J)
    >>> ds = tr.to_xarray()  # dims time; forces grf_* [N] and grf_*_bw [body weights]
    """
    params = params or Params()
    tol = tol or Tolerances()
    dt = float(dt)
    if not math.isfinite(dt) or dt <= 0.0:
        raise ValueError(f"dt must be positive, got {dt!r}")
    alphas = [check_alpha_deg(a) for a in alphas_deg]
    labels = [gaits] * len(alphas) if isinstance(gaits, str) else list(gaits)
    if len(labels) != len(alphas):
        raise ValueError(f"got {len(labels)} gaits for {len(alphas)} angles")
    codes = [gait_code(g) for g in labels]
    params.check_point(r, vy)
    model, tolv = params.model_array(), tol.tol_array()
    chunks = []
    section_index = [0]
    steps: list[StepResult] = []
    t0 = 0.0
    foot = 0.0
    total = 0
    for code_gait, a in zip(codes, alphas, strict=True):
        capacity = int(3.0 * tol.t_max / dt) + 16
        rec = np.full((capacity, layout.N_SAMPLE), np.nan)
        count = np.zeros(1, dtype=np.int64)
        out = np.empty(layout.N_OUT)
        code = kernels.gait_map(
            code_gait,
            float(r),
            float(vy),
            math.radians(a),
            model,
            tolv,
            out,
            rec,
            count,
            t0,
            foot,
            dt,
        )
        res = StepResult.from_buffer(code_gait, code, out)
        steps.append(res)
        rows = rec[: count[0]]
        # the first sample of each step repeats the last one of the previous step
        if chunks:
            rows = rows[1:]
        chunks.append(rows)
        total += rows.shape[0]
        if not res.ok:
            break
        section_index.append(total - 1)
        t0 += res.step_time
        foot += res.step_length
        r, vy = res.r, res.vy
    data = np.concatenate(chunks, axis=0) if chunks else np.empty((0, layout.N_SAMPLE))
    return Trajectory(
        t=data[:, layout.S_TIME],
        x=data[:, layout.S_X],
        y=data[:, layout.S_Y],
        vx=data[:, layout.S_VX],
        vy=data[:, layout.S_VY],
        chart=data[:, layout.S_CHART].astype(np.int8),
        energy=data[:, layout.S_ENERGY],
        foot=data[:, layout.S_FOOT],
        back_foot=data[:, layout.S_BACK_FOOT],
        steps=steps,
        section_index=np.asarray(section_index, dtype=np.int64),
        params=params,
        alphas_deg=tuple(float(a) for a in alphas),
        gaits=tuple(Gait.parse(g).name for g in labels),
    )

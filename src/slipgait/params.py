"""Model parameters, integrator tolerances and section coordinates.

:class:`Params` holds the physical parameters of the bipedal SLIP (paper
Table I) and the energy of the study; :class:`Tolerances` the integrator's
settings. Both validate on construction and raise :class:`ValueError` with one
line naming the bad value.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .core import layout
from .vocabulary import GAITS, Gait

__all__ = [
    "GAITS",
    "PAPER_NUMERICS",
    "PARAM_RANGES",
    "TOLERANCE_CHOICES",
    "TOLERANCE_RANGES",
    "Params",
    "Tolerances",
    "check_alpha_deg",
    "check_gait",
]


#: Documented range of every physical parameter [its unit]: (lowest, highest), both allowed.
#: Outside these the model is not a legged body on Earth-like scales and the kernels'
#: floating-point arithmetic is no longer meaningful (1e200 J overflows the disk radius).
PARAM_RANGES: dict[str, tuple[float, float]] = {
    "m": (1e-3, 1e6),  # [kg]
    "k": (1e-3, 1e9),  # [N/m]
    "r0": (1e-3, 1e3),  # [m]
    "g": (1e-3, 1e3),  # [m/s^2]
}

#: Highest energy, as a multiple of m g r0 (the potential energy of the standing body) [-].
MAX_ENERGY_FACTOR = 1e3

#: Documented range of every integrator setting: (lowest, highest), both allowed.
#: rtol/atol below ~1e-14 ask for more than float64 arithmetic gives; above 1e-2 (atol in m,
#: m/s on states of order 1) a step controller accepts anything, and an unbounded atol made the
#: step-size loop run forever. t_max [s] bounds one chart (a stance lasts well below 1 s);
#: max_steps bounds the integrator steps of one chart, accepted and rejected.
TOLERANCE_RANGES: dict[str, tuple[float, float]] = {
    "rtol": (1e-14, 1e-2),
    "atol": (1e-16, 1e-2),
    "t_max": (1e-3, 1e3),
    "max_steps": (10, 10_000_000),
}


#: Documented choices of the non-numeric integrator settings; the first is the default.
#: ``method``: "dop853" (Dormand-Prince 8(5,3), 7th-order dense output) or "rk45"
#: (Dormand-Prince 5(4) with Shampine's 4th-order dense output: the pair of MATLAB's ode45
#: and SciPy's RK45). ``events``: "dense" (a guard fires on a sign change between step ends
#: or on an excursion past zero within a step, seen from the guard's rate) or "step_ends"
#: (sign changes between step ends only, as ode45 and solve_ivp detect events).
TOLERANCE_CHOICES: dict[str, tuple[str, ...]] = {
    "method": ("dop853", "rk45"),
    "events": ("dense", "step_ends"),
}

#: Kernel codes of the choices (slots ``T_METHOD``, ``T_EVENTS`` of :mod:`slipgait.core.layout`).
_CHOICE_CODES: dict[str, dict[str, int]] = {
    "method": {"dop853": layout.METHOD_DOP853, "rk45": layout.METHOD_RK45},
    "events": {"dense": layout.EVENTS_DENSE, "step_ends": layout.EVENTS_STEP_ENDS},
}

#: The paper's numerics (MATLAB ode45 as the paper ran it): see :meth:`Tolerances.paper_numerics`.
PAPER_NUMERICS: dict[str, float | str] = {
    "rtol": 1e-6,
    "atol": 1e-8,
    "method": "rk45",
    "events": "step_ends",
}


def _choice_in(name: str, value: object, choices: tuple[str, ...]) -> str:
    """``value`` if it is one of ``choices``, else a one-line ValueError."""
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(choices)}, got {value!r}")
    return value


def _number_in(name: str, value: float, lo: float, hi: float) -> float:
    """``value`` as a float if it is a number in [lo, hi], else a one-line ValueError."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v < lo or v > hi:
        raise ValueError(f"{name} must lie in [{lo:g}, {hi:g}], got {value!r}")
    return v


@dataclass(frozen=True)
class Params:
    """Physical parameters of the bipedal SLIP and the energy of the study.

    Every parameter must lie in its documented range, :data:`PARAM_RANGES`.

    Parameters
    ----------
    m : float
        Body mass [kg].
    k : float
        Leg stiffness [N/m].
    r0 : float
        Rest length of the legs [m].
    g : float
        Gravitational acceleration [m/s^2].
    energy : float
        Total mechanical energy [J]; it must exceed :attr:`min_energy`, the
        energy below which the section disk is empty (L^2 <= 0), and not exceed
        :attr:`max_energy`.

    Examples
    --------
    >>> p = Params()
    >>> round(p.L, 4)
    0.0862
    """

    m: float = 80.0
    k: float = 15000.0
    r0: float = 1.0
    g: float = 9.81
    energy: float = 820.0

    def __post_init__(self) -> None:
        for name, (lo, hi) in PARAM_RANGES.items():
            object.__setattr__(self, name, _number_in(name, getattr(self, name), lo, hi))
        try:
            e = float(self.energy)
        except (TypeError, ValueError):
            raise ValueError(f"energy must be a number, got {self.energy!r}") from None
        if not math.isfinite(e):
            raise ValueError(f"energy must be finite, got {self.energy!r}")
        object.__setattr__(self, "energy", e)
        if e <= self.min_energy:
            raise ValueError(
                f"energy {e:g} J is too low: the section disk exists only above "
                f"{self.min_energy:.6g} J for these parameters"
            )
        if e > self.max_energy:
            raise ValueError(
                f"energy {e:g} J is too high: at most {self.max_energy:.6g} J "
                f"({MAX_ENERGY_FACTOR:g} m g r0) for these parameters"
            )

    @property
    def max_energy(self) -> float:
        """Highest energy the package accepts [J]: ``MAX_ENERGY_FACTOR`` m g r0."""
        return MAX_ENERGY_FACTOR * self.m * self.g * self.r0

    @property
    def min_energy(self) -> float:
        """Energy [J] at which the section disk shrinks to a point (L = 0)."""
        return self.m * self.g * (self.r0 - self.m * self.g / (2.0 * self.k))

    @property
    def L(self) -> float:  # noqa: N802 - the paper's symbol
        """Radius of the section disk in hat coordinates [m] (paper eq. 11)."""
        return math.sqrt(2.0 / self.k * (self.energy - self.min_energy))

    @property
    def omega(self) -> float:
        """Natural frequency of the leg sqrt(k/m) [rad/s] (paper eq. 12)."""
        return math.sqrt(self.k / self.m)

    @property
    def r_offset(self) -> float:
        """Static leg length under the body's weight r0 - m g / k [m]: r_hat = r - r_offset."""
        return self.r0 - self.m * self.g / self.k

    def to_hat(self, r: ArrayLike, vy: ArrayLike) -> tuple[NDArray, NDArray]:
        """Section point (r [m], vy [m/s]) in hat coordinates (r_hat [m], vy_hat [m])."""
        return np.asarray(r, float) - self.r_offset, np.asarray(vy, float) / self.omega

    def from_hat(self, r_hat: ArrayLike, vy_hat: ArrayLike) -> tuple[NDArray, NDArray]:
        """Hat coordinates (r_hat [m], vy_hat [m]) back to (r [m], vy [m/s])."""
        return np.asarray(r_hat, float) + self.r_offset, np.asarray(vy_hat, float) * self.omega

    def vx_on_section(self, r: ArrayLike, vy: ArrayLike) -> NDArray:
        """Forward speed vx [m/s] on S from the energy; NaN off the disk."""
        r_hat, vy_hat = self.to_hat(r, vy)
        q = self.L**2 - r_hat**2 - vy_hat**2
        with np.errstate(invalid="ignore"):
            return np.where(q >= 0.0, self.omega * np.sqrt(np.maximum(q, 0.0)), np.nan)

    def on_disk(self, r: ArrayLike, vy: ArrayLike) -> NDArray:
        """Whether (r [m], vy [m/s]) lies on the closed energy disk."""
        r_hat, vy_hat = self.to_hat(r, vy)
        return r_hat**2 + vy_hat**2 <= self.L**2 * (1.0 + 1e-12)

    def check_point(self, r: float, vy: float) -> None:
        """Raise ValueError unless (r, vy) is a finite point of the energy disk."""
        for name, v in (("r", r), ("vy", vy)):
            if not math.isfinite(float(v)):
                raise ValueError(f"{name} must be finite, got {v!r}")
        if not bool(self.on_disk(r, vy)):
            r_lo, r_hi = self.r_offset - self.L, self.r_offset + self.L
            raise ValueError(
                f"point (r={r:g} m, vy={vy:g} m/s) is outside the energy disk at "
                f"E={self.energy:g} J (r in [{r_lo:.4f}, {r_hi:.4f}] m, "
                f"|vy| <= {self.omega * self.L:.4f} m/s)"
            )

    def model_array(self) -> NDArray[np.float64]:
        """Parameters as the kernels' ``model`` vector (:mod:`slipgait.core.layout`)."""
        a = np.empty(layout.N_MODEL)
        a[layout.M_MASS] = self.m
        a[layout.M_STIFFNESS] = self.k
        a[layout.M_REST_LENGTH] = self.r0
        a[layout.M_GRAVITY] = self.g
        a[layout.M_ENERGY] = self.energy
        return a

    def as_dict(self) -> dict[str, float]:
        """Parameters as a plain dict (for dataset attributes and JSON)."""
        return asdict(self)

    def with_energy(self, energy: float) -> Params:
        """The same parameters at another energy [J]."""
        return Params(self.m, self.k, self.r0, self.g, energy)


@dataclass(frozen=True)
class Tolerances:
    """Integrator settings.

    Every numeric setting must lie in its documented range, :data:`TOLERANCE_RANGES`
    (the config schema of the workflow states the same ranges), and every other one
    must be one of :data:`TOLERANCE_CHOICES`.

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute local error tolerances of the integrator. The
        defaults reproduce a tight-tolerance reference to better than 1e-8 in r
        and vy on the section.
    t_max : float
        Time limit of any one chart [s]; beyond it the step fails with
        ``time_limit``.
    max_steps : int
        Integrator steps allowed in one chart, accepted and rejected ones.
    method : {"dop853", "rk45"}
        Runge-Kutta pair: Dormand-Prince 8(5,3) with 7th-order dense output
        (default), or Dormand-Prince 5(4) with Shampine's 4th-order dense output,
        the pair of MATLAB's ``ode45`` (its step-size control as in SciPy's
        ``solve_ivp(method="RK45")``: RMS error norm, safety 0.9, factors in
        [0.2, 10], the same starting step).
    events : {"dense", "step_ends"}
        Event rule. ``"dense"`` (default): a guard fires where it crosses zero
        in its direction, also within one step (an excursion past zero and back
        seen from the guard's rate). ``"step_ends"``: only where its sign
        changes between the ends of a step, as ``ode45`` and ``solve_ivp`` find
        events; a guard that crosses and comes back within a step goes unseen.
        Either way the event time is then located on the method's dense output.

    Examples
    --------
    >>> Tolerances.paper_numerics().method
    'rk45'
    """

    rtol: float = 1e-10
    atol: float = 1e-12
    t_max: float = 5.0
    max_steps: int = 100_000
    method: str = "dop853"
    events: str = "dense"

    @classmethod
    def paper_numerics(cls, **overrides: float | str) -> Tolerances:
        """The paper's numerics: MATLAB ``ode45`` at rtol 1e-6, atol 1e-8.

        Dormand-Prince 5(4) (``method="rk45"``) with events found only by sign
        changes between step ends (``events="step_ends"``); the time and step
        limits keep their defaults. ``overrides`` replace any field.

        Returns
        -------
        Tolerances
        """
        return cls(**{**PAPER_NUMERICS, **overrides})

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "t_max"):
            lo, hi = TOLERANCE_RANGES[name]
            object.__setattr__(self, name, _number_in(name, getattr(self, name), lo, hi))
        lo, hi = TOLERANCE_RANGES["max_steps"]
        steps = _number_in("max_steps", self.max_steps, lo, hi)
        if steps != int(steps):
            raise ValueError(f"max_steps must be an integer, got {self.max_steps!r}")
        object.__setattr__(self, "max_steps", int(steps))
        for name, choices in TOLERANCE_CHOICES.items():
            _choice_in(name, getattr(self, name), choices)

    @property
    def is_paper_numerics(self) -> bool:
        """Whether these are the paper's numerics (:meth:`paper_numerics`, any limits)."""
        return all(getattr(self, k) == v for k, v in PAPER_NUMERICS.items())

    def tol_array(self) -> NDArray[np.float64]:
        """Tolerances as the kernels' ``tol`` vector."""
        a = np.empty(layout.N_TOL)
        a[layout.T_RTOL] = self.rtol
        a[layout.T_ATOL] = self.atol
        a[layout.T_MAX_CHART_TIME] = self.t_max
        a[layout.T_MAX_STEPS] = self.max_steps
        a[layout.T_METHOD] = _CHOICE_CODES["method"][self.method]
        a[layout.T_EVENTS] = _CHOICE_CODES["events"][self.events]
        return a

    def as_dict(self) -> dict[str, float | str]:
        """Tolerances as a plain dict (for dataset attributes and JSON; choices as strings)."""
        return asdict(self)


def check_gait(gait: str) -> str:
    """Return ``gait`` if it is one of R, W, GR, else raise ValueError."""
    return Gait.parse(gait).name


def check_alpha_deg(alpha: float, name: str = "alpha") -> float:
    """Return the angle of attack [degree] if it lies in (0, 90], else raise ValueError."""
    try:
        a = float(alpha)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number of degrees, got {alpha!r}") from None
    if not math.isfinite(a) or a <= 0.0 or a > 90.0:
        raise ValueError(f"{name} must lie in (0, 90] degrees, got {alpha!r}")
    return a

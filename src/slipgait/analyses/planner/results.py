"""Results of the planner: planned steps, plans and Monte Carlo runs (JSON-ready)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["MonteCarloResult", "Plan", "PlannedStep"]


@dataclass(frozen=True)
class PlannedStep:
    """One step of a plan.

    Attributes
    ----------
    gait : str
        Gait of the step.
    alpha : float
        Angle of attack [degree].
    r_before, vy_before : float
        State on S before the step [m, m/s].
    r, vy : float
        State on S after the step [m, m/s].
    window : tuple of float
        Viable window (alpha_min, alpha_max) of the gait at ``(r_before, vy_before)`` that
        contains alpha [degree].
    margin : float
        min(alpha - alpha_min, alpha_max - alpha) [degree].
    landing : bool
        Whether this is the step onto the target's fixed point.
    goal_tolerance : float or None
        For the landing step: the angle error [degree] that keeps |vy'| below
        :data:`~slipgait.analyses.planner.GOAL_VY_TOL`, from the slope d vy'/d alpha.
    """

    gait: str
    alpha: float
    r_before: float
    vy_before: float
    r: float
    vy: float
    window: tuple[float, float]
    margin: float
    landing: bool = False
    goal_tolerance: float | None = None

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        return {
            "gait": self.gait,
            "alpha": self.alpha,
            "r_before": self.r_before,
            "vy_before": self.vy_before,
            "r": self.r,
            "vy": self.vy,
            "window": list(self.window),
            "margin": self.margin,
            "landing": self.landing,
            "goal_tolerance": self.goal_tolerance,
        }


@dataclass(frozen=True)
class Plan:
    """An angle sequence from a state to a fixed point of the target gait.

    Attributes
    ----------
    ok : bool
        Whether a verified plan was found.
    reason : str
        Why not, when not ok ("" otherwise).
    target : str
        Target gait.
    start : tuple of float
        (r [m], vy [m/s]) of the start.
    steps : list of PlannedStep
        The steps, the landing step last.
    goal : dict
        The fixed point reached: ``gait``, ``alpha`` [degree], ``r`` [m], ``vy`` [m/s],
        ``stable``, ``eigenvalues`` ([re, im] pairs), ``hold_steps`` (constant-alpha steps
        verified), ``window`` and ``margin`` of the hold angle [degree].
    verified : bool
        The whole sequence, hold included, succeeded under direct simulation
        (:func:`slipgait.iterate`).
    """

    ok: bool
    reason: str
    target: str
    start: tuple[float, float]
    steps: list[PlannedStep] = field(default_factory=list)
    goal: dict = field(default_factory=dict)
    verified: bool = False

    @property
    def alphas(self) -> list[float]:
        """Angles of the steps [degree]."""
        return [s.alpha for s in self.steps]

    @property
    def gaits(self) -> list[str]:
        """Gaits of the steps."""
        return [s.gait for s in self.steps]

    @property
    def min_margin(self) -> float:
        """Smallest margin of the steps [degree] (NaN without steps)."""
        return min((s.margin for s in self.steps), default=math.nan)

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        return {
            "ok": self.ok,
            "reason": self.reason,
            "target": self.target,
            "start": {"r": self.start[0], "vy": self.start[1]},
            "steps": [s.as_dict() for s in self.steps],
            "alphas": self.alphas,
            "gaits": self.gaits,
            "min_margin": self.min_margin,
            "goal": self.goal,
            "verified": self.verified,
        }


@dataclass(frozen=True)
class MonteCarloResult:
    """Closed-loop execution of a plan with angle noise.

    Attributes
    ----------
    sigma : float
        Standard deviation of the angle noise [degree].
    trials, successes : int
        Number of trials and of successful ones.
    outcomes : dict
        Count of each way a trial ended ("success", a step outcome name, "no_plan",
        "step_budget").
    mean_steps : float
        Mean number of steps of the successful trials [-].
    seed : int
        Seed of the noise generator.
    """

    sigma: float
    trials: int
    successes: int
    outcomes: dict
    mean_steps: float
    seed: int

    @property
    def success_rate(self) -> float:
        """successes / trials [-]."""
        return self.successes / self.trials if self.trials else math.nan

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        return {
            "sigma": self.sigma,
            "trials": self.trials,
            "successes": self.successes,
            "success_rate": self.success_rate,
            "outcomes": dict(self.outcomes),
            "mean_steps": self.mean_steps,
            "seed": self.seed,
        }

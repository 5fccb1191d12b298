"""The continuous motion of the body: :class:`Trajectory` and what follows from its samples.

:func:`slipgait.trajectory` samples the motion; a :class:`Trajectory` holds the samples
(time, position, velocity, chart, energy, feet) and derives from them, with the spring law
``F = k (r0 - l)`` along each leg on the ground, the ground reaction forces per leg (in
newtons and in body weights) and the energy components. :meth:`Trajectory.to_xarray`
returns all of it as one dataset with units.

The module is named ``motion`` rather than ``trajectory`` so that it never shadows the
function :func:`slipgait.trajectory`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .core.outcomes import CHART_DOUBLE_STANCE, CHART_FLIGHT, CHART_NAMES
from .params import Params

if TYPE_CHECKING:  # xarray is imported when a dataset is asked for: `import slipgait` stays light
    import xarray as xr

__all__ = ["Trajectory"]

#: Keys of :meth:`Trajectory.ground_reaction_forces`.
FORCE_KEYS = ("front_x", "front_y", "back_x", "back_y", "x", "y")

# (units, long name) of every variable of Trajectory.to_xarray; long names are short
# enough for xarray's automatic axis labels.
_VARIABLES: dict[str, tuple[str, str]] = {
    "x": ("m", "horizontal position"),
    "y": ("m", "height"),
    "vx": ("m s-1", "horizontal velocity"),
    "vy": ("m s-1", "vertical velocity"),
    "chart": ("1", "chart"),
    "step": ("1", "step index"),
    "energy": ("J", "total energy (integrator)"),
    "foot": ("m", "front foot x"),
    "back_foot": ("m", "back foot x"),
    "front_leg": ("1", "front leg (0, 1; -1 none)"),
    "back_leg": ("1", "back leg (0, 1; -1 none)"),
    "front_leg_length": ("m", "front leg length"),
    "back_leg_length": ("m", "back leg length"),
    "grf_front_x": ("N", "front leg GRF x"),
    "grf_front_y": ("N", "front leg GRF y"),
    "grf_back_x": ("N", "back leg GRF x"),
    "grf_back_y": ("N", "back leg GRF y"),
    "grf_x": ("N", "total GRF x"),
    "grf_y": ("N", "total GRF y"),
    "kinetic_energy": ("J", "kinetic energy"),
    "potential_energy": ("J", "gravitational energy"),
    "elastic_energy_front": ("J", "front leg elastic energy"),
    "elastic_energy_back": ("J", "back leg elastic energy"),
    "total_energy": ("J", "total energy"),
}


@dataclass(frozen=True, repr=False)
class Trajectory:
    """Continuous path of the centre of mass through a sequence of steps.

    Built by :func:`slipgait.trajectory`. Array attributes have one value per sample,
    shape (n_sample,). Leg ``front`` is the stance leg (in double stance the newest
    one), leg ``back`` the trailing leg of double stance; feet are on the ground y = 0.

    Derived from the samples and ``params`` (computed on first use):
    :attr:`step`, :attr:`front_leg`, :attr:`back_leg` (which physical leg),
    :attr:`front_leg_length`, :attr:`back_leg_length` [m],
    :attr:`grf_front_x`, :attr:`grf_front_y`, :attr:`grf_back_x`, :attr:`grf_back_y`,
    :attr:`grf_x`, :attr:`grf_y` [N], :attr:`body_weight` [N], :attr:`kinetic_energy`,
    :attr:`potential_energy`, :attr:`elastic_energy_front`, :attr:`elastic_energy_back`,
    :attr:`total_energy` [J]; :meth:`ground_reaction_forces` returns the forces in
    newtons or in body weights, :meth:`to_xarray` everything as a dataset.

    Attributes
    ----------
    t : ndarray
        Time [s], 0 at the start point on S.
    x, y : ndarray
        Position of the body [m]; x from the first stance foot, y above the ground.
    vx, vy : ndarray
        Velocity of the body [m/s].
    chart : ndarray of int8
        0 flight, 1 single stance, 2 double stance (:data:`CHART_NAMES`).
    energy : ndarray
        Total energy along the path as the integrator evaluated it [J].
    foot, back_foot : ndarray
        x of the (front) stance foot and of the back foot in double stance [m]
        (NaN where there is none).
    steps : list of StepResult
        The steps taken (the last one failed if the sequence did not complete).
    section_index : ndarray of int
        Sample index of every crossing of S, the start included.
    params : Params
        Model parameters of the simulation (mass [kg], stiffness [N/m], rest length [m],
        gravity [m/s^2], energy [J]); the forces and energies are derived with them.
    alphas_deg : tuple of float
        Angle of attack of each requested step [degree].
    gaits : tuple of str
        Requested gait of each step ("R", "W", "GR").
    chart_names : tuple of str
        Name of every chart id (class attribute).
    """

    t: NDArray
    x: NDArray
    y: NDArray
    vx: NDArray
    vy: NDArray
    chart: NDArray
    energy: NDArray
    foot: NDArray
    back_foot: NDArray
    steps: list
    section_index: NDArray
    params: Params = field(default_factory=Params)
    alphas_deg: tuple = ()
    gaits: tuple = ()

    chart_names = CHART_NAMES

    # --- summary ---------------------------------------------------------------------------

    @property
    def n_completed(self) -> int:
        """Number of steps that reached S [1]."""
        return sum(1 for s in self.steps if s.ok)

    @property
    def failure(self) -> str | None:
        """Outcome name of the failed last step, None if every step reached S."""
        if self.steps and not self.steps[-1].ok:
            return self.steps[-1].outcome_name
        return None

    def __repr__(self) -> str:
        gaits = ",".join(self.gaits) if self.gaits else "?"
        done = f"{self.n_completed} of {len(self.gaits) or len(self.steps)} steps"
        if self.failure:
            done += f", step {len(self.steps)} failed ({self.failure})"
        span = ""
        if self.t.size:
            span = f", {self.t[-1] - self.t[0]:.3f} s, {self.x[-1] - self.x[0]:.3f} m"
        return (
            f"Trajectory({gaits}: {done}; {self.t.size} samples{span}; "
            f"E = {self.params.energy:g} J)"
        )

    # --- legs and forces -------------------------------------------------------------------

    @cached_property
    def step(self) -> NDArray[np.int64]:
        """Index of the step each sample belongs to [1] (a crossing of S starts a step)."""
        idx = np.searchsorted(self.section_index, np.arange(self.t.size), side="right") - 1
        return np.clip(idx, 0, max(len(self.steps) - 1, 0)).astype(np.int64)

    def _leg(self, foot: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """Length [m] and the spring force components [N] of the leg to ``foot`` (0 if none)."""
        dx = self.x - foot  # from the foot to the body
        length = np.hypot(dx, self.y)
        on_ground = np.isfinite(foot)
        with np.errstate(invalid="ignore", divide="ignore"):
            # spring law along the leg, pushing the body away from the foot
            scale = np.where(on_ground, self.params.k * (self.params.r0 - length) / length, 0.0)
        return (
            np.where(on_ground, length, np.nan),
            scale * np.where(on_ground, dx, 0.0),
            scale * np.where(on_ground, self.y, 0.0),
        )

    @cached_property
    def _front(self) -> tuple[NDArray, NDArray, NDArray]:
        return self._leg(np.where(self.chart != CHART_FLIGHT, self.foot, np.nan))

    @cached_property
    def _back(self) -> tuple[NDArray, NDArray, NDArray]:
        return self._leg(np.where(self.chart == CHART_DOUBLE_STANCE, self.back_foot, np.nan))

    @property
    def front_leg_length(self) -> NDArray:
        """Length of the front (stance) leg [m]; NaN in flight."""
        return self._front[0]

    @property
    def back_leg_length(self) -> NDArray:
        """Length of the back leg in double stance [m]; NaN otherwise."""
        return self._back[0]

    @property
    def grf_front_x(self) -> NDArray:
        """Horizontal ground reaction force of the front leg on the body [N]; 0 in flight."""
        return self._front[1]

    @property
    def grf_front_y(self) -> NDArray:
        """Vertical ground reaction force of the front leg on the body [N]; 0 in flight."""
        return self._front[2]

    @property
    def grf_back_x(self) -> NDArray:
        """Horizontal ground reaction force of the back leg [N]; 0 outside double stance."""
        return self._back[1]

    @property
    def grf_back_y(self) -> NDArray:
        """Vertical ground reaction force of the back leg [N]; 0 outside double stance."""
        return self._back[2]

    @property
    def grf_x(self) -> NDArray:
        """Total horizontal ground reaction force [N]."""
        return self.grf_front_x + self.grf_back_x

    @property
    def grf_y(self) -> NDArray:
        """Total vertical ground reaction force [N]."""
        return self.grf_front_y + self.grf_back_y

    @property
    def body_weight(self) -> float:
        """Body weight m g [N], the unit of forces in body weights."""
        return self.params.m * self.params.g

    def _leg_id(self, foot: NDArray) -> NDArray[np.int8]:
        # footholds alternate between the two legs: the parity of a foothold's rank
        holds = np.unique(self.foot[np.isfinite(self.foot)])
        rank = np.searchsorted(holds, np.nan_to_num(foot, nan=0.0) - 1e-9)
        return np.where(np.isfinite(foot), rank % 2, -1).astype(np.int8)

    @cached_property
    def front_leg(self) -> NDArray[np.int8]:
        """Which leg is the front leg [1]: 0 the leg of the first foothold, 1 the other, -1 none.

        A biped's footholds alternate between its two legs, so the front leg of one step is
        the back leg of the next double stance.
        """
        return self._leg_id(np.where(self.chart != CHART_FLIGHT, self.foot, np.nan))

    @cached_property
    def back_leg(self) -> NDArray[np.int8]:
        """Which leg is the back leg of double stance [1] (as :attr:`front_leg`; -1 none)."""
        return self._leg_id(np.where(self.chart == CHART_DOUBLE_STANCE, self.back_foot, np.nan))

    def ground_reaction_forces(self, unit: str = "N", by: str = "role") -> dict[str, NDArray]:
        """Ground reaction forces per leg and in total.

        Parameters
        ----------
        unit : {"N", "body weights", "bw"}
            Newtons, or multiples of the body weight m g.
        by : {"role", "leg"}
            ``"role"``: the front (stance) and the back leg, keys ``front_*``, ``back_*``
            (the roles swap at every touchdown). ``"leg"``: the two physical legs, keys
            ``leg1_*`` (the leg of the first foothold) and ``leg2_*``, each continuous in
            time.

        Returns
        -------
        dict
            ``front_x``, ``front_y``, ``back_x``, ``back_y`` (or ``leg1_x``, ``leg1_y``,
            ``leg2_x``, ``leg2_y``), and the totals ``x``, ``y``: arrays of shape
            (n_sample,) [N or body weights].
        """
        if unit not in ("N", "body weights", "bw"):
            raise ValueError(f"unit must be 'N' or 'body weights', got {unit!r}")
        if by not in ("role", "leg"):
            raise ValueError(f"by must be 'role' or 'leg', got {by!r}")
        scale = 1.0 if unit == "N" else 1.0 / self.body_weight
        out = {key: getattr(self, f"grf_{key}") * scale for key in FORCE_KEYS}
        if by == "role":
            return out
        legs = {}
        for n in (0, 1):
            front, back = self.front_leg == n, self.back_leg == n
            for c in ("x", "y"):
                legs[f"leg{n + 1}_{c}"] = np.where(front, out[f"front_{c}"], 0.0) + np.where(
                    back, out[f"back_{c}"], 0.0
                )
        return {**legs, "x": out["x"], "y": out["y"]}

    # --- energy ----------------------------------------------------------------------------

    @property
    def kinetic_energy(self) -> NDArray:
        """Kinetic energy m (vx^2 + vy^2) / 2 [J]."""
        return 0.5 * self.params.m * (self.vx**2 + self.vy**2)

    @property
    def potential_energy(self) -> NDArray:
        """Gravitational potential energy m g y [J], zero on the ground."""
        return self.params.m * self.params.g * self.y

    def _elastic(self, length: NDArray) -> NDArray:
        return np.where(
            np.isfinite(length), 0.5 * self.params.k * (self.params.r0 - length) ** 2, 0.0
        )

    @property
    def elastic_energy_front(self) -> NDArray:
        """Elastic energy of the front leg k (r0 - l)^2 / 2 [J]; 0 in flight."""
        return self._elastic(self.front_leg_length)

    @property
    def elastic_energy_back(self) -> NDArray:
        """Elastic energy of the back leg [J]; 0 outside double stance."""
        return self._elastic(self.back_leg_length)

    @property
    def total_energy(self) -> NDArray:
        """Sum of the kinetic, gravitational and elastic energies [J] (constant: conservative)."""
        return (
            self.kinetic_energy
            + self.potential_energy
            + self.elastic_energy_front
            + self.elastic_energy_back
        )

    # --- export ----------------------------------------------------------------------------

    def to_xarray(self) -> xr.Dataset:
        """Every sampled and derived quantity as a dataset along ``time``.

        Returns
        -------
        xarray.Dataset
            Dim and coordinate ``time`` [s] (the samples' ``t``); one variable per
            sampled and derived attribute (see :class:`Trajectory`), forces in newtons
            (``grf_*``) and in body weights (``grf_*_bw``), each with ``units`` and a
            short ``long_name``. Dataset attributes: the parameters, the requested
            gaits and angles, the completed steps, the failure (empty if none) and
            ``section_index``. ``.to_dataframe()`` gives a pandas DataFrame.
        """
        data = {name: ("time", np.asarray(getattr(self, name))) for name in _VARIABLES}
        import xarray as xr

        ds = xr.Dataset(data, coords={"time": ("time", np.asarray(self.t))})
        for name, (units, long_name) in _VARIABLES.items():
            ds[name].attrs = {"units": units, "long_name": long_name}
        ds["chart"].attrs.update(
            flag_values=np.arange(len(CHART_NAMES), dtype=np.int8),
            flag_meanings=" ".join(n.replace(" ", "_") for n in CHART_NAMES),
        )
        for key in FORCE_KEYS:
            name = f"grf_{key}"
            ds[f"{name}_bw"] = ("time", ds[name].values / self.body_weight)
            ds[f"{name}_bw"].attrs = {
                "units": "1",
                "long_name": f"{ds[name].attrs['long_name']} / body weight",
            }
        ds["time"].attrs = {"units": "s", "long_name": "time"}
        ds.attrs = {
            "title": "Trajectory of the bipedal SLIP",
            **{f"param_{k}": float(v) for k, v in self.params.as_dict().items()},
            "body_weight": self.body_weight,
            "gaits": " ".join(self.gaits),
            "alphas_deg": np.asarray(self.alphas_deg, dtype=np.float64),
            "completed_steps": np.int32(self.n_completed),
            "failure": self.failure or "",
            "section_index": np.asarray(self.section_index, dtype=np.int64),
        }
        return ds

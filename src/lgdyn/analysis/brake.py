"""Brake chatter and squeal: the modes, and the negative damping each tolerates, against speed.

Seed 000 ("Brake chatter and squeal"): studies of the three-degree-of-freedom
model "establish the amount of negative damping that can be tolerated by both
the chatter motion and the high frequency squeal motion".  For a
:class:`~lgdyn.system.model.BlockModel` of a braked wheel
(``docs/brake_chatter.md``, ``examples/brake_chatter.toml``):

* :func:`brake_modes` names the two vibration modes of a linearisation: the
  **chatter** mode, the oscillatory root whose kinetic energy lies most in the
  strut's fore-aft bending, and the **squeal** mode, the one whose kinetic
  energy lies most in the brake's wind-up;
* :func:`tolerable_negative_damping` finds, at each speed, the lining slope
  ``mu'`` at which each mode loses stability (its root's real part crosses
  zero), with the operating point solved again at every slope (the clamp
  force adjusted to the slip target), and the negative damping
  ``g = -n N r_b^2 mu'`` that slope gives at that point's clamp force.

At each speed the search scans ``slope_count`` slopes evenly from 0 down to the
slope at which the lining's friction coefficient at the operating point's
sliding velocity ``v = r_b Omega`` would fall to ``friction_floor`` times
``mu_0`` (a falling characteristic cannot go further and still brake; in steady
braking ``v`` does not depend on the slope), or to ``lowest_slope`` where that is
higher, and
refines the first sign change of each mode's real part by Brent's method to
``1e-10`` relative.  It finds the first loss of stability below 0; it can miss
a pair of crossings (loss and recovery) between two adjacent samples, so the
scan step must be fine against the slope range over which a mode stays
unstable.  A mode stable over the whole scan has no tolerable slope in it
(``NaN``, status ``"stable"``); one already unstable at ``mu' = 0`` has
``"unstable"``.  The tests check the search against a dense scan.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from lgdyn.analysis.provenance import describe
from lgdyn.analysis.validation import require_numbers
from lgdyn.core.errors import ParameterError
from lgdyn.core.roots import bracketed_root
from lgdyn.core.types import FloatArray
from lgdyn.system.linear import LinearSystem
from lgdyn.system.model import BlockModel

#: The two modes, in result order.
MODES = ("chatter", "squeal")
FOUND = "found"
STABLE = "stable"
UNSTABLE = "unstable"


@dataclass(frozen=True)
class BrakeParts:
    """Where the brake chatter model keeps its parts: the block names."""

    strut: str = "strut"
    lining: str = "brake"
    wheel: str = "wheel"


@dataclass(frozen=True)
class BrakeModes:
    """The chatter and squeal roots of one linearisation [1/s]; frequencies [Hz]."""

    chatter: complex
    squeal: complex

    @property
    def chatter_frequency(self) -> float:
        """Damped frequency of the chatter mode [Hz]."""
        return float(self.chatter.imag / (2.0 * np.pi))

    @property
    def squeal_frequency(self) -> float:
        """Damped frequency of the squeal mode [Hz]."""
        return float(self.squeal.imag / (2.0 * np.pi))

    def root(self, mode: str) -> complex:
        """The root of ``mode`` (``"chatter"`` or ``"squeal"``)."""
        if mode not in MODES:
            raise ParameterError("mode", f"expected one of {', '.join(MODES)}, got {mode!r}")
        return self.chatter if mode == "chatter" else self.squeal


def brake_modes(system: LinearSystem, model: BlockModel,
                parts: BrakeParts = BrakeParts()) -> BrakeModes:
    """The chatter and squeal roots of ``system``, a linearisation of ``model``.

    Each oscillatory root (positive imaginary part) is weighed by the kinetic
    energy of its eigenvector in the strut's two coordinates,
    ``m |x'|^2`` against ``I_s |beta'|^2`` with ``beta = kappa x + theta`` the
    stators' absolute rotation: the chatter mode has the largest bending share,
    the squeal mode the largest wind-up share.
    """
    names = system.state_names
    strut = parts.strut
    try:
        bending = names.index(f"{strut}.deflection_rate")
        winding = names.index(f"{strut}.wind_up_rate")
    except ValueError:
        raise ParameterError("parts.strut", f"no brake strut {strut!r} among the states "
                                            f"{', '.join(names)}") from None
    mass = float(model.value(f"{strut}.mass"))
    inertia = float(model.value(f"{strut}.stator_inertia"))
    kappa = float(model.value(f"{strut}.pitch_per_deflection"))
    values, vectors = np.linalg.eig(system.matrix)
    oscillatory = np.flatnonzero(values.imag > 1e-9 * np.abs(values))
    if oscillatory.size < 2:
        raise ParameterError("model", f"needs two vibration modes, found {oscillatory.size} "
                                      "oscillatory roots")
    rate = vectors[bending, oscillatory]
    stator = kappa * rate + vectors[winding, oscillatory]
    bending_energy = mass * np.abs(rate) ** 2
    share = bending_energy / (bending_energy + inertia * np.abs(stator) ** 2)
    return BrakeModes(chatter=complex(values[oscillatory[np.argmax(share)]]),
                      squeal=complex(values[oscillatory[np.argmin(share)]]))


@dataclass(frozen=True)
class TolerableNegativeDamping:
    """Result of :func:`tolerable_negative_damping`.

    Attributes
    ----------
    speeds
        [m/s], shape ``(S,)``.
    slopes
        The scanned lining slopes at each speed [s/m], shape ``(S, K)``, from 0 down.
    growth_rates
        Real part of each mode's root at each speed and scanned slope [1/s],
        shape ``(S, 2, K)`` (modes in :data:`MODES` order).
    frequencies
        Damped frequency of each mode at each speed with the model's own slope
        [Hz], shape ``(S, 2)``.
    critical_slopes
        The slope at which each mode loses stability [s/m], ``(S, 2)``; ``NaN``
        where it does not in the scan.
    tolerable_damping
        ``g = -n N r_b^2 mu'`` at that slope and its operating point's clamp force
        [N m s/rad], ``(S, 2)``; ``NaN`` with the slope.
    status
        ``"found"``, ``"stable"`` (stable over the whole scan) or ``"unstable"``
        (already at ``mu' = 0``), ``(S, 2)``.
    model_slope
        The model's own lining slope [s/m].
    """

    speeds: FloatArray
    slopes: FloatArray
    growth_rates: FloatArray
    frequencies: FloatArray
    critical_slopes: FloatArray
    tolerable_damping: FloatArray
    status: tuple[tuple[str, str], ...]
    model_slope: float

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``speed``, ``mode`` and ``slope``."""
        return describe(xr.Dataset(
            {
                "critical_slope": (("speed", "mode"), self.critical_slopes,
                                   {"units": "s/m", "long_name": "lining friction slope at "
                                                                 "which the mode loses "
                                                                 "stability"}),
                "tolerable_negative_damping": (
                    ("speed", "mode"), self.tolerable_damping,
                    {"units": "N*m*s/rad", "long_name": "negative damping of the lining at "
                                                        "which the mode loses stability"}),
                "frequency": (("speed", "mode"), self.frequencies,
                              {"units": "Hz", "long_name": "damped frequency at the model's "
                                                           "own lining slope"}),
                "growth_rate": (("speed", "mode", "sample"), self.growth_rates,
                                {"units": "1/s", "long_name": "real part of the mode's root"}),
                "slope": (("speed", "sample"), self.slopes,
                          {"units": "s/m", "long_name": "scanned lining friction slope"}),
                "status": (("speed", "mode"), np.array(self.status, dtype=str)),
            },
            coords={"speed": ("speed", self.speeds, {"units": "m/s"}),
                    "mode": ("mode", list(MODES)),
                    "sample": ("sample", np.arange(self.slopes.shape[1]),
                               {"units": "1", "long_name": "scan sample number"})},
            attrs={"model_slope": self.model_slope},
        ), "tolerable negative damping of brake chatter and squeal")


def _modes_at(model: BlockModel, speed: float, slope: float, parts: BrakeParts) -> BrakeModes:
    varied = model.with_values({f"{parts.lining}.friction_slope": slope})
    return brake_modes(varied.linearise(speed), varied, parts)


def _negative_damping(model: BlockModel, speed: float, slope: float,
                      parts: BrakeParts) -> float:
    """``g = -n N r_b^2 mu'`` with the clamp force of the operating point at ``slope``."""
    lining = parts.lining
    varied = model.with_values({f"{lining}.friction_slope": slope})
    point = varied.operating_point(speed)
    clamp = point.parameters.get(f"{lining}.clamp_force", varied.value(f"{lining}.clamp_force"))
    faces = float(model.value(f"{lining}.friction_faces"))
    radius = float(model.value(f"{lining}.friction_radius"))
    return float(-faces * float(clamp) * radius**2 * slope)


def tolerable_negative_damping(model: BlockModel, speeds: FloatArray, *,
                               lowest_slope: float = -1.0, friction_floor: float = 0.5,
                               slope_count: int = 31,
                               parts: BrakeParts = BrakeParts()) -> TolerableNegativeDamping:
    """The lining slope, and its negative damping, at which each mode loses stability.

    The scan at each speed ends at ``lowest_slope`` [s/m] (negative) or where the
    friction coefficient would fall to ``friction_floor * mu_0``, whichever is
    reached first (the module docstring).
    """
    speeds = require_numbers(speeds, "speeds", "m/s")
    if speeds.ndim != 1 or speeds.size == 0 or not np.all(np.isfinite(speeds) & (speeds > 0)):
        raise ParameterError("speeds", "need a one-dimensional array of finite speeds > 0 "
                                       "[m/s]")
    if not (np.isfinite(lowest_slope) and lowest_slope < 0.0):
        raise ParameterError("lowest_slope", "need a finite negative slope [s/m]")
    if slope_count < 3:
        raise ParameterError("slope_count", "need at least 3 slopes")
    if not 0.0 < friction_floor < 1.0:
        raise ParameterError("friction_floor", "need a fraction of mu_0 in (0, 1)")
    slopes = np.empty((speeds.size, slope_count))
    growth = np.empty((speeds.size, len(MODES), slope_count))
    frequencies = np.empty((speeds.size, len(MODES)))
    critical = np.full((speeds.size, len(MODES)), np.nan)
    damping = np.full((speeds.size, len(MODES)), np.nan)
    status: list[tuple[str, str]] = []
    own_slope = float(model.value(f"{parts.lining}.friction_slope"))
    for i, speed in enumerate(speeds):
        own = brake_modes(model.linearise(float(speed)), model, parts)
        frequencies[i] = own.chatter_frequency, own.squeal_frequency
        bottom = max(lowest_slope, _friction_limit(model, float(speed), friction_floor, parts))
        slopes[i] = np.linspace(0.0, bottom, slope_count)
        for k, slope in enumerate(slopes[i]):
            modes = _modes_at(model, float(speed), float(slope), parts)
            growth[i, :, k] = modes.chatter.real, modes.squeal.real
        row = []
        for j, mode in enumerate(MODES):
            rates = growth[i, j]
            if rates[0] >= 0.0:
                row.append(UNSTABLE)
                continue
            crossing = np.flatnonzero(rates >= 0.0)
            if crossing.size == 0:
                row.append(STABLE)
                continue
            k = int(crossing[0])
            margin = _margin(model, float(speed), mode, parts)
            critical[i, j] = bracketed_root(margin, float(slopes[i, k - 1]),
                                            float(slopes[i, k]),
                                            rtol=1e-10)
            damping[i, j] = _negative_damping(model, float(speed), critical[i, j], parts)
            row.append(FOUND)
        status.append((row[0], row[1]))
    return TolerableNegativeDamping(speeds=speeds, slopes=slopes, growth_rates=growth,
                                    frequencies=frequencies, critical_slopes=critical,
                                    tolerable_damping=damping, status=tuple(status),
                                    model_slope=own_slope)


def _friction_limit(model: BlockModel, speed: float, floor: float, parts: BrakeParts) -> float:
    """The slope at which ``mu_0 + mu' v`` falls to ``floor mu_0`` at the operating point's
    sliding velocity ``v = r_b Omega`` (steady: the stators at rest)."""
    point = model.operating_point(speed)
    spin = float(point.states[point.state_names.index(f"{parts.wheel}.spin_rate")])
    sliding = abs(float(model.value(f"{parts.lining}.friction_radius")) * spin)
    mu0 = float(model.value(f"{parts.lining}.friction_coefficient"))
    return -(1.0 - floor) * mu0 / max(sliding, 1e-12)


def _margin(model: BlockModel, speed: float, mode: str,
            parts: BrakeParts) -> Callable[[float], float]:
    """The real part of ``mode``'s root as a function of the lining slope."""
    def margin(slope: float) -> float:
        return _modes_at(model, speed, slope, parts).root(mode).real
    return margin

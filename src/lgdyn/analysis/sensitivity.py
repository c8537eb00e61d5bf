"""Parameter sensitivities of critical speeds and critical damping.

Exact derivatives come from the linearisation by the implicit function
theorem.  For a simple eigenvalue ``lambda`` with right and left
eigenvectors ``v``, ``w``, ``d lambda/d theta = w^H (dA/d theta) v / (w^H v)``,
with ``dA/d theta`` exact (:meth:`lgdyn.system.GearModel.matrix_derivative`).

* A critical speed satisfies ``Re lambda(V, theta) = 0``, so
  ``dV*/d theta = -Re(lambda_theta) / Re(lambda_V)``.
* A critical damper coefficient satisfies ``zeta(lambda(c, theta)) = zeta*``
  with ``zeta = -sigma/|lambda|``, whose differential is
  ``d zeta = -(omega^2 d sigma - sigma omega d omega) / |lambda|^3``, so
  ``dc*/d theta = -zeta_theta / zeta_c``.

Seed 001's Tables 4 and 5 (critical coefficient at +/-10 % and +/-20 % of a
parameter, over nominal) are :func:`sensitivity_table`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg
import xarray as xr

from lgdyn.analysis.critical_damping import critical_damping
from lgdyn.analysis.provenance import describe
from lgdyn.core import modal
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.system import GearModel
from lgdyn.system.assembly import SPEED_PATHS


@dataclass(frozen=True)
class Derivatives:
    """Derivatives of one critical quantity with respect to parameters.

    Attributes
    ----------
    quantity
        ``"critical_speed"`` or ``"critical <damper path>"``.
    value
        The critical value [SI].
    derivatives
        ``d value / d parameter`` [SI per SI], by parameter path.
    elasticities
        ``(parameter / value) d value / d parameter`` [-]: the percentage change
        per percent, 0 where the parameter is 0.
    """

    quantity: str
    value: float
    derivatives: dict[str, float]
    elasticities: dict[str, float]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready projection."""
        return {"quantity": self.quantity, "value": self.value,
                "derivatives": self.derivatives, "elasticities": self.elasticities}


def _scalar_parameters(model: GearModel) -> list[str]:
    paths = []
    blocks = getattr(model, "blocks", None)
    if blocks is not None:  # the general form: every block but the one driving the speed
        sections = [(name, block) for name, block in blocks.items()
                    if name != model.speed_block]  # type: ignore[attr-defined]
    else:
        sections = [("gear", model.gear), ("tire", model.tire)]
        if model.dual is not None:
            sections.append(("dual_wheels", model.dual))
        if model.fuselage is not None:
            sections.append(("fuselage", model.fuselage))
    for section, component in sections:
        for name in component.parameter_specs():
            value = getattr(component, name)
            if value is not None and np.ndim(value) == 0:
                paths.append(f"{section}.{name}")
    return paths


def _acting(model: GearModel, paths: list[str], speed: float) -> list[str]:
    """The paths whose parameter enters the linear model at all (``dA/d theta != 0``)."""
    return [p for p in paths if np.any(model.matrix_derivative(p, speed) != 0.0)]


def _eigen(model: GearModel, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    system = model.linearise(speed)
    values, left, right = scipy.linalg.eig(system.matrix, left=True, right=True)
    if system.constraint_count:
        keep = np.argsort(np.abs(values + system.deflation_rate))[system.constraint_count:]
        values, left, right = values[keep], left[:, keep], right[:, keep]
    return values, left, right


def _derivative(model: GearModel, path: str, speed: float, w: np.ndarray,
                v: np.ndarray) -> complex:
    da = model.matrix_derivative(path, speed)
    return complex(w.conj() @ da @ v / (w.conj() @ v))


def _elasticity(model: GearModel, path: str, speed: float, value: float,
                derivative: float) -> float:
    theta = speed if path in SPEED_PATHS else float(model.value(path))
    return float(theta / value * derivative) if value != 0.0 else 0.0


def critical_speed_derivatives(
    model: GearModel, critical_speed: float, parameters: Sequence[str] | None = None
) -> Derivatives:
    """Exact derivatives of a critical speed [m/s] with respect to parameters.

    Parameters
    ----------
    model
        The gear and tire.
    critical_speed
        A crossing speed, from :func:`lgdyn.analysis.critical_speeds`.
    parameters
        Paths; default every scalar parameter of the gear and the tire that
        enters the linear model.
    """
    values, left, right = _eigen(model, critical_speed)
    k = int(np.argmin(np.abs(values.real) + 1e-12 * np.where(values.imag < 0, 1.0, 0.0)))
    scale = max(1.0, float(np.abs(values).max()))
    if abs(values[k].real) > 1e-6 * scale:
        raise ParameterError("critical_speed", f"no root on the imaginary axis at "
                                               f"{critical_speed:g} m/s")
    d_speed = _derivative(model, "speed", critical_speed, left[:, k], right[:, k]).real
    if d_speed == 0.0:
        raise ParameterError("critical_speed", "the root touches the axis without crossing")
    out, elastic = {}, {}
    for path in parameters or _acting(model, _scalar_parameters(model), critical_speed):
        d = -_derivative(model, path, critical_speed, left[:, k], right[:, k]).real / d_speed
        out[path] = d
        elastic[path] = _elasticity(model, path, critical_speed, critical_speed, d)
    return Derivatives(quantity="critical_speed", value=float(critical_speed), derivatives=out,
                       elasticities=elastic)


def _zeta_derivative(s: complex, ds: complex) -> float:
    sigma, omega = s.real, s.imag
    return float(-(omega**2 * ds.real - sigma * omega * ds.imag) / abs(s) ** 3)


def critical_damping_derivatives(
    model: GearModel, damper: str, speed: float, critical_value: float,
    parameters: Sequence[str] | None = None,
) -> Derivatives:
    """Exact derivatives of a critical damper coefficient (eigen criterion).

    Parameters
    ----------
    model
        The gear and tire.
    damper
        The damper's path, such as ``gear.torsional_damping``.
    speed
        Speed [m/s].
    critical_value
        The critical coefficient there, from :func:`lgdyn.analysis.critical_damping`.
    parameters
        Paths; default every other scalar parameter that enters the linear
        model, and the speed.
    """
    tuned = model.with_values({damper: critical_value})
    values, left, right = _eigen(tuned, speed)
    k = int(np.argmin(modal.damping_ratio(values) + 1e-12 * (values.imag < 0)))
    s = complex(values[k])
    d_c = _zeta_derivative(s, _derivative(tuned, damper, speed, left[:, k], right[:, k]))
    if d_c == 0.0:
        raise ParameterError(damper, "the damper does not act on the least-damped mode")
    others = [p for p in _scalar_parameters(tuned) if p != damper]
    paths = list(parameters) if parameters else [*_acting(tuned, others, speed), "speed"]
    out, elastic = {}, {}
    for path in paths:
        d = -_zeta_derivative(s, _derivative(tuned, path, speed, left[:, k], right[:, k])) / d_c
        out[path] = d
        elastic[path] = _elasticity(tuned, path, speed, critical_value, d)
    return Derivatives(quantity=f"critical {damper}", value=float(critical_value),
                       derivatives=out, elasticities=elastic)


@dataclass(frozen=True)
class SensitivityTable:
    """Critical coefficient over nominal, ``(parameter, factor, speed)`` (seed 001 Tables 4-5)."""

    damper: str
    parameters: tuple[str, ...]
    factors: FloatArray = field(repr=False)
    speeds: FloatArray = field(repr=False)
    nominal: FloatArray = field(repr=False)
    ratios: FloatArray = field(repr=False)

    def to_xarray(self) -> xr.Dataset:
        """Dataset of ratios and the nominal critical values."""
        return describe(xr.Dataset(
            {"ratio": (("parameter", "factor", "speed"), self.ratios, {"units": "1"}),
             "nominal": ("speed", self.nominal)},
            coords={"parameter": list(self.parameters), "factor": self.factors,
                    "speed": ("speed", self.speeds, {"units": "m/s"})},
            attrs={"damper": self.damper},
        ), "sensitivity table")

    def to_text(self) -> str:
        """The table as seed 001 prints it: one block per parameter."""
        lines = []
        for i, path in enumerate(self.parameters):
            lines.append(f"{path}: critical {self.damper} over nominal")
            lines.append("speed [m/s] " + " ".join(f"{f:>8.0%}" for f in self.factors - 1.0))
            for j, speed in enumerate(self.speeds):
                row = " ".join(f"{r:8.3f}" for r in self.ratios[i, :, j])
                lines.append(f"{speed:11.4g} {row}")
            lines.append("")
        return "\n".join(lines)


def sensitivity_table(
    model: GearModel, damper: str, speeds: FloatArray, parameters: Sequence[str],
    factors: Sequence[float] = (0.8, 0.9, 1.1, 1.2),
) -> SensitivityTable:
    """Ratios of the critical coefficient to nominal with parameters scaled by ``factors``."""
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    scale = np.asarray(factors, dtype=float)
    if scale.ndim != 1 or scale.size == 0 or not np.all(scale > 0):
        raise ParameterError("factors", "give one or more factors > 0")
    nominal = critical_damping(model, damper, speeds).values
    ratios = np.empty((len(parameters), scale.size, speeds.size))
    for i, path in enumerate(parameters):
        base = model.value(path)
        if base is None or np.ndim(base) != 0:
            raise ParameterError(path, "a sensitivity table needs a scalar value that is set")
        for j, factor in enumerate(scale):
            varied = model.with_values({path: float(base) * factor})
            ratios[i, j] = critical_damping(varied, damper, speeds).values / nominal
    return SensitivityTable(damper=damper, parameters=tuple(parameters), factors=scale,
                            speeds=speeds, nominal=nominal, ratios=ratios)


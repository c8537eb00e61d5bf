"""Provenance and CF metadata for the datasets of every analysis.

:func:`describe` is what each ``to_xarray()`` returns through: it adds the
global attributes of the CF conventions (``Conventions``, ``title``,
``source``, ``history``) with the creation time and the lgdyn version, and
gives every coordinate and variable a ``long_name`` and (for numbers) a
``units`` attribute, from :data:`METADATA` where the analysis did not set
them.  The command line adds the command and the input file
(:func:`lgdyn.io.files.save_dataset`).
"""

from __future__ import annotations

import datetime
import shlex
import sys
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from lgdyn._version import __version__

if TYPE_CHECKING:
    import xarray as xr

#: The CF conventions the files follow.
CONVENTIONS = "CF-1.8"

#: ``long_name`` and ``units`` (``None`` for text) of each named variable or coordinate.
METADATA: dict[str, tuple[str, str | None]] = {
    "speed": ("forward speed", "m/s"),
    "scan_speed": ("forward speed of the scan", "m/s"),
    "time": ("time", "s"),
    "mode": ("mode number", "1"),
    "root": ("root number", "1"),
    "order": ("order of the delay approximation", "1"),
    "run": ("run number", "1"),
    "crossing": ("crossing number", "1"),
    "state": ("state name", None),
    "theory": ("tire theory", None),
    "factor": ("factor on the nominal parameter value", "1"),
    "parameter": ("parameter path", None),
    "status": ("outcome", None),
    "direction": ("direction of the crossing as speed rises", None),
    "reduced_frequency": ("reduced frequency omega L / V", "1"),
    "initial_amplitude": ("initial yaw amplitude", "rad"),
    "clearance_angle": ("steering clearance angle", "rad"),
    "stable_amplitude": ("quasi-stable torsion amplitude", "rad"),
    "critical_speed": ("critical speed", "m/s"),
    "frequency": ("frequency", "Hz"),
    "max_growth_rate": ("largest real part of the eigenvalues", "1/s"),
    "min_damping_ratio": ("smallest damping ratio", "1"),
    "least_damped_frequency": ("frequency of the least-damped mode", "Hz"),
    "eigenvalue_real": ("real part of the eigenvalue (growth rate)", "1/s"),
    "eigenvalue_imag": ("imaginary part of the eigenvalue (angular frequency)", "rad/s"),
    "damping_ratio": ("damping ratio", "1"),
    "root_error": ("relative error of the exact root", "1"),
    "shape_real": ("real part of the mode shape, normalised to unit length", "1"),
    "shape_imag": ("imaginary part of the mode shape, normalised to unit length", "1"),
    "critical_value": ("critical coefficient", None),
    "coefficient": ("damper coefficient", None),
    "torsion_amplitude": ("torsion amplitude", "rad"),
    "side_force_amplitude": ("side-force amplitude of the quasi-stable oscillation", "N"),
    "side_force_peak": ("largest side force", "N"),
    "vertical_force_max": ("largest vertical tire force", "N"),
    "vertical_force_min": ("smallest vertical tire force", "N"),
    "side_force": ("tire side force", "N"),
    "aligning_moment": ("tire aligning moment", "N*m"),
    "vertical_force_right": ("vertical force of the right tire", "N"),
    "vertical_force_left": ("vertical force of the left tire", "N"),
    "state_value": ("value of each state, in its SI unit (see the state_units attribute)",
                    None),
    "spurious_series_roots": ("roots of the truncated series the exact model lacks", "1"),
    "unstable_spurious_series_roots": ("unstable spurious roots of the truncated series", "1"),
    "pade_relative_error": ("largest relative root error of the Pade approximation", "1"),
    "pade_critical_root_error": ("relative error of the Pade approximation's critical root",
                                 "1"),
    "side_force_magnitude": ("magnitude of the side force per yaw angle", "N/rad"),
    "side_force_phase": ("phase of the side force against the yaw angle", "rad"),
    "aligning_moment_magnitude": ("magnitude of the aligning moment per yaw angle", "N*m/rad"),
    "aligning_moment_phase": ("phase of the aligning moment against the yaw angle", "rad"),
    "ratio": ("critical coefficient over its nominal value", "1"),
    "nominal": ("nominal critical coefficient", None),
    "growth_rate": ("largest dimensionless growth rate", "1"),
    "caster_ratio": ("caster over relaxation length a_R / L", "1"),
    "stiffness_ratio": ("yaw stiffness over string stiffness c_gamma / (c_y L^2)", "1"),
    "frequency_ratio": ("squared frequency ratio (omega_Y / omega_y)^2", "1"),
    "speed_ratio": ("reduced speed V / (omega_y L)", "1"),
    "stable": ("stable (1) or not (0)", "1"),
}


#: Variables and coordinates that hold text (labels), never numbers.
TEXT = frozenset({"state", "theory", "parameter", "status", "direction"})


def command_line() -> str:
    """This process's command line, quoted as a shell would need it."""
    program = sys.argv[0].rsplit("/", 1)[-1] if sys.argv and sys.argv[0] else "python"
    return shlex.join([program, *sys.argv[1:]])


def now() -> str:
    """The current UTC time in ISO 8601, to the second."""
    return datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def provenance(analysis: str, history: str | None = None) -> dict[str, str]:
    """The global attributes of a dataset made by ``analysis`` now.

    ``history`` is the command that made it (by default this process's command
    line); CF's ``history`` is that command after its time stamp.
    """
    created = now()
    return {
        "Conventions": CONVENTIONS,
        "title": f"lgdyn {analysis}",
        "source": f"lgdyn {__version__} {analysis}",
        "history": f"{created}: {history or command_line()}",
        "date_created": created,
        "lgdyn_version": __version__,
    }


def describe(dataset: xr.Dataset, analysis: str,
             units: Mapping[str, str] | None = None) -> xr.Dataset:
    """``dataset`` with provenance and a ``long_name`` and ``units`` on every variable.

    Attributes the analysis set are kept; the missing ones come from
    :data:`METADATA`, ``units`` (by variable name) and, for a parameter path
    such as ``gear.caster``, the path itself.  Text variables get no units.
    """
    out = dataset.copy()
    out.attrs = {**provenance(analysis), **out.attrs}
    for name in [*out.coords, *out.data_vars]:
        if name in TEXT and out[name].size == 0 and out[name].dtype.kind not in "OUS":
            out[name] = out[name].astype(str)  # an empty list of labels is still text
        variable = out[name]
        long_name, unit = METADATA.get(str(name), (str(name), None))
        attrs: dict[str, Any] = dict(variable.attrs)
        attrs.setdefault("long_name", long_name)
        if variable.dtype.kind not in "OUS":
            unit = (units or {}).get(str(name), unit)
            if unit is not None:
                attrs.setdefault("units", unit)
        out[name].attrs = attrs
    return out

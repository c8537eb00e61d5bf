"""Root locus: the eigenvalues against speed, each column one root branch.

The roots at neighbouring speeds are paired as in the speed search
(:func:`lgdyn.analysis.tracking.follow`), so that a column follows one root
as the speed changes; columns are ordered least stable first at the first speed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import spectrum
from lgdyn.analysis.tracking import follow
from lgdyn.analysis.validation import require_memory, require_model, require_numbers
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import ComplexArray, FloatArray
from lgdyn.system import GearModel


@dataclass(frozen=True)
class RootLocus:
    """Eigenvalues [1/s] at each speed [m/s], ``(speed, root)``: each column one branch,
    least stable first at the first speed."""

    speeds: FloatArray = field(repr=False)
    eigenvalues: ComplexArray = field(repr=False)

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``speed`` and ``root``; complex values split."""
        return describe(xr.Dataset(
            {
                "eigenvalue_real": (("speed", "root"), self.eigenvalues.real, {"units": "1/s"}),
                "eigenvalue_imag": (("speed", "root"), self.eigenvalues.imag,
                                    {"units": "rad/s"}),
            },
            coords={"speed": ("speed", self.speeds, {"units": "m/s"}),
                    "root": np.arange(self.eigenvalues.shape[1])},
        ), "root locus")


def root_locus(model: GearModel, speeds: FloatArray) -> RootLocus:
    """Eigenvalues at each of ``speeds`` [m/s], in one batched solve."""
    speeds = require_numbers(speeds, "speeds", "m/s")
    require_memory(speeds.size, len(require_model(model).state_names), "speeds")
    if speeds.ndim != 1 or speeds.size == 0:
        raise ParameterError("speeds", "need a one-dimensional array of speeds")
    if not np.all(np.isfinite(speeds) & (speeds > 0.0)):
        raise ParameterError("speeds", "need finite speeds > 0 [m/s]")
    order = np.argsort(speeds, kind="stable")
    values = spectrum(model.linearise(speeds[order]))
    first = np.lexsort((-values[0].imag, -values[0].real))
    values = follow(speeds[order], values[:, first])
    out = np.empty_like(values)
    out[order] = values
    return RootLocus(speeds=speeds, eigenvalues=out)

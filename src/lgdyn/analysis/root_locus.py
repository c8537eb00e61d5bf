"""Root locus: the eigenvalues against speed."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import spectrum
from lgdyn.analysis.validation import require_memory, require_model, require_numbers
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import ComplexArray, FloatArray
from lgdyn.system import GearModel


@dataclass(frozen=True)
class RootLocus:
    """Eigenvalues [1/s] at each speed [m/s], ``(speed, root)``, least stable first."""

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
    if speeds.ndim != 1 or speeds.size == 0:
        raise ParameterError("speeds", "need a one-dimensional array of speeds")
    require_memory(speeds.size, len(require_model(model).state_names), "speeds")
    values = spectrum(model.linearise(speeds))
    index = np.lexsort((-values.imag, -values.real), axis=-1)
    return RootLocus(speeds=speeds, eigenvalues=np.take_along_axis(values, index, axis=-1))

"""Type aliases shared by the numerical layers."""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
import numpy.typing as npt

FloatArray: TypeAlias = npt.NDArray[np.float64]
ComplexArray: TypeAlias = npt.NDArray[np.complex128]
#: A parameter value: a float, or an array of floats for a batched sweep.
Value: TypeAlias = float | FloatArray

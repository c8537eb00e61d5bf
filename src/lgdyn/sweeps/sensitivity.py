"""Which swept key drives a sweep's outputs: the Sobol indices of a ``[sobol]`` sweep's
records (:mod:`lgdyn.analysis.sobol`).

Each output is a scalar record of the analysis (``max_growth_rate``,
``min_damping_ratio``, ``first_destabilising_speed``, ...) and, where the analysis
classifies stability, the **indicator of shimmy** ``unstable`` (1 where the point is
unstable, else 0): the output whose mean is the probability of shimmy, so that its
indices say which key drives that probability.  An output that cannot be estimated
(a point failed or has no value, as a gear with no destabilising speed in the range;
or the output does not vary) is listed with its reason, not given numbers.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from lgdyn.analysis.sobol import sobol_indices
from lgdyn.core.errors import ParameterError
from lgdyn.sweeps.analyses import STATUS_CODES, Field
from lgdyn.sweeps.spec import SOBOL_INDICES

#: The name of the shimmy indicator among the outputs.
UNSTABLE = "unstable"


def outputs(fields: tuple[Field, ...], records: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The scalar outputs of a sweep's records, the shimmy indicator first where there is
    a stability class."""
    found: dict[str, np.ndarray] = {}
    if "stability" in records:
        stability = np.asarray(records["stability"])
        indicator = (stability == STATUS_CODES["unstable"]).astype(float)
        # failed, or no verdict (brake: the walk not resolved): no value
        indicator[~np.isin(stability, tuple(STATUS_CODES.values()))] = np.nan
        found[UNSTABLE] = indicator
    for f in fields:
        if f.dim is None and f.dtype.startswith("float"):
            found[f.name] = np.asarray(records[f.name], dtype=float)
    return found


def sweep_sensitivity(design_kind: str, paths: tuple[str, ...], fields: tuple[Field, ...],
                      records: dict[str, np.ndarray], seed: int = 0) -> dict[str, Any]:
    """``{output: indices as JSON, or {"not_estimated": reason}}`` of a ``[sobol]``
    sweep's complete records."""
    if design_kind != SOBOL_INDICES:
        raise ParameterError("design", "Sobol indices need a [sobol] sweep (a Saltelli "
                                       f"sample), not a {design_kind} design")
    result: dict[str, Any] = {}
    for name, values in outputs(fields, records).items():
        try:
            result[name] = sobol_indices(values, paths, seed=seed).to_dict()
        except ParameterError as error:
            result[name] = {"not_estimated": error.problem}
    return result

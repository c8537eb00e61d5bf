"""The figure of a finished sweep store: the probability of shimmy's convergence (a
``[monte_carlo]`` sweep whose analysis classifies stability) or the Sobol indices (a
``[sobol]`` sweep: of the shimmy indicator where it could be estimated, else of the first
output that could)."""

from __future__ import annotations

from typing import Any

import numpy as np

from lgdyn.analysis.sobol import sobol_indices
from lgdyn.analysis.spectrum import STATUS_CODES
from lgdyn.core.errors import ParameterError
from lgdyn.sweeps.spec import SOBOL_INDICES
from lgdyn.sweeps.store import ResultStore, array

MONTE_CARLO = "monte_carlo"


def check_figure(design_kind: str, fields: tuple[str, ...], key: str = "--plot") -> None:
    """Refuse, before any work, a figure the sweep cannot have."""
    if design_kind == MONTE_CARLO and "stability" not in fields:
        raise ParameterError(key, "the convergence plot needs an analysis that classifies "
                                  "stability (eig, map, brake)")
    if design_kind not in (MONTE_CARLO, SOBOL_INDICES):
        raise ParameterError(key, "a sweep's figure is the probability's convergence "
                                  "([monte_carlo]) or the Sobol indices ([sobol]); this "
                                  f"sweep is a {design_kind}")


def outcomes(store: ResultStore) -> np.ndarray:
    """The shimmy (or gear-walk) indicator of each point in the order drawn: 1 unstable,
    0 stable or marginal, NaN refused, undetermined or not yet computed."""
    import zarr

    group = zarr.open_group(store=str(store.path), mode="r", use_consolidated=False)
    stability = np.asarray(array(group, "stability")[:]).astype(float)
    indicator = (stability == STATUS_CODES["unstable"]).astype(float)
    # refused, not computed, or no verdict (brake: the walk not resolved): no draw
    indicator[~np.isin(stability, tuple(STATUS_CODES.values()))] = np.nan
    return indicator


def sweep_figure(store: ResultStore, case_label: str | None = None) -> Any:
    """The axes of the store's figure (see the module's description)."""
    import zarr

    from lgdyn.plotting.sweeps import probability_convergence_plot, sobol_indices_plot
    from lgdyn.sweeps.probability import convergence
    from lgdyn.sweeps.sensitivity import outputs

    group = zarr.open_group(store=str(store.path), mode="r", use_consolidated=False)
    kind = str(group.attrs.get("design"))
    layout = store.layout
    check_figure(kind, tuple(f.name for f in layout.fields))
    if kind == MONTE_CARLO:
        from lgdyn.sweeps.analyses import ANALYSES

        result = convergence(outcomes(store))
        analysis = ANALYSES.get(str(group.attrs.get("analysis")))
        return probability_convergence_plot(result.trials, result.estimate,
                                            result.clopper_pearson, result.wilson,
                                            confidence=result.confidence,
                                            outcome=(analysis.outcome if analysis else
                                                     "an unstable point"),
                                            case_label=case_label)
    records = {f.name: np.asarray(array(group, f.name)[:]) for f in layout.fields}
    reasons = []
    for name, values in outputs(layout.fields, records).items():
        try:
            indices = sobol_indices(values, layout.paths)
        except ParameterError as error:
            reasons.append(f"{name}: {error.problem}")
            continue
        return sobol_indices_plot(indices, output=name, case_label=case_label)
    raise ParameterError("--plot", "no output has Sobol indices: " + "; ".join(reasons))

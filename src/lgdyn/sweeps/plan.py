"""A sweep from its files to its store: everything checked before the first task.

:func:`plan_sweep` reads the configuration and the spec, prepares the
analysis (its options read, its record's shape fixed by one linearisation
at a nominal point) and checks the output, raising a
:class:`~lgdyn.core.errors.ParameterError` that names the key on any bad
input.  :func:`open_result` then makes the store (or opens it to resume),
and :func:`summarise` reads a finished store's headline numbers.
"""

from __future__ import annotations

import json
import platform
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lgdyn._version import __version__
from lgdyn.analysis.provenance import provenance
from lgdyn.analysis.spectrum import STATUS_CODES
from lgdyn.core.errors import ParameterError
from lgdyn.sweeps.analyses import ANALYSES, FAILED, Prepared
from lgdyn.sweeps.engine import Job
from lgdyn.sweeps.probability import proportion
from lgdyn.sweeps.sensitivity import sweep_sensitivity
from lgdyn.sweeps.spec import (
    SOBOL_INDICES,
    SweepSpec,
    parse_spec,
    read_spec_text,
    spec_analysis,
)
from lgdyn.sweeps.store import (
    Layout,
    ResultStore,
    array,
    check_new_store,
    create_store,
    open_store,
)
from lgdyn.sweeps.target import SweepTarget


@dataclass(frozen=True)
class Plan:
    """A checked sweep: its configuration, spec, prepared analysis, layout and output."""

    config_path: Path
    target: SweepTarget
    spec: SweepSpec
    prepared: Prepared
    layout: Layout
    out: Path
    resume: bool

    @property
    def job(self) -> Job:
        """What every task shares."""
        return Job(prepared=self.prepared, target=self.target, paths=self.spec.design.paths)

    def signature(self) -> dict[str, Any]:
        """What a resumed run must share with the run that made the store."""
        return {"config": self.target.text, "overrides": list(self.target.overrides),
                "spec": self.spec.text, "points": self.layout.points,
                "points_per_task": self.layout.points_per_task,
                "fields": [f.name for f in self.layout.fields],
                "lgdyn_version": __version__}


def plan_sweep(config_path: str | Path, overrides: tuple[str, ...], spec_path: str | Path,
               out: str | Path, resume: bool) -> Plan:
    """Read and check everything a sweep needs, before any work."""
    config_path, out = Path(config_path), Path(out)
    check_new_store(out, resume)
    try:
        text = config_path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise ParameterError(str(config_path), f"cannot read the configuration: "
                                               f"{reason}") from None
    spec_text = read_spec_text(spec_path)
    # the analysis says what kind of file the configuration is (a model, a drop file)
    target = ANALYSES[spec_analysis(spec_text, tuple(ANALYSES))].target(text, tuple(overrides))
    target.config  # noqa: B018 -- read now: a bad configuration is named before the spec
    spec = parse_spec(spec_text, target, tuple(ANALYSES))
    analysis = ANALYSES[spec.analysis]
    prepared = analysis.prepare(spec.options, target, spec.design)
    per_task = spec.points_per_task or analysis.points_per_task
    layout = Layout(points=spec.design.points, points_per_task=min(per_task,
                                                                   spec.design.points),
                    fields=prepared.fields, paths=spec.design.paths)
    return Plan(config_path=config_path, target=target, spec=spec, prepared=prepared,
                layout=layout, out=out, resume=resume)


def open_result(plan: Plan, command: str) -> tuple[ResultStore, list[int]]:
    """The store (made, or opened to resume) and the tasks still to compute."""
    signature = plan.signature()
    if plan.out.exists():
        store = open_store(plan.out, plan.layout, signature)
    else:
        store = create_store(plan.out, plan.layout, plan.spec.design,
                             _attributes(plan, command), signature)
    done = store.done()
    return store, [task for task in range(plan.layout.tasks) if not done[task]]


def _attributes(plan: Plan, command: str) -> dict[str, Any]:
    design = plan.spec.design
    config = plan.target.config
    attrs: dict[str, Any] = {
        **provenance(f"sweep {plan.spec.analysis}", command),
        "analysis": plan.spec.analysis,
        "design": design.kind,
        "design_description": json.dumps(design.description, sort_keys=True),
        "swept_keys": list(design.paths),
        "swept_units": list(design.units),
        "points": design.points,
        "points_per_task": plan.layout.points_per_task,
        "command": command,
        "input_file": str(plan.config_path.resolve()),
        "config": config.as_json(),
        "config_toml": plan.target.text,
        "overrides": list(plan.target.overrides),
        "sweep_spec": plan.spec.text,
        "analysis_options": json.dumps(dict(plan.prepared.options), sort_keys=True),
        "python_version": platform.python_version(),
    }
    if design.axes:
        attrs["grid_shape"] = list(design.shape)
    if config.title:
        attrs["case"] = config.title
    return attrs


def summarise(store: ResultStore) -> dict[str, Any]:
    """Headline numbers of a store: points done and failed, and the stability shares where
    the analysis classifies stability."""
    import zarr

    group = zarr.open_group(store=str(store.path), mode="r", use_consolidated=False)
    done = store.done()
    layout = store.layout
    written = np.zeros(layout.points, dtype=bool)
    for task in np.flatnonzero(done):
        written[layout.rows(int(task))] = True
    failed = np.asarray(array(group, "failed")[:]) == 1
    data: dict[str, Any] = {"points": layout.points, "tasks": layout.tasks,
                            "tasks_done": int(done.sum()),
                            "points_done": int(written.sum()),
                            "points_failed": int(np.sum(failed & written))}
    if "stability" in group:
        stability = np.asarray(array(group, "stability")[:])[written]
        # a verdict the analysis could not reach (brake: walk not resolved) is no draw
        classified = np.isin(stability, tuple(STATUS_CODES.values()))
        computed = max(1, int(np.sum(classified)))
        for name, code in STATUS_CODES.items():
            data[f"{name}_fraction"] = float(np.sum(stability == code) / computed)
        undetermined = int(np.sum((stability != FAILED) & ~classified))
        if undetermined:
            data["points_undetermined"] = undetermined
        if group.attrs.get("design") == "monte_carlo" and np.any(classified):
            unstable = int(np.sum(stability == STATUS_CODES["unstable"]))
            data["probability_unstable"] = proportion(unstable, int(np.sum(
                classified))).to_dict()
    if group.attrs.get("design") == SOBOL_INDICES and written.all():
        records = {f.name: np.asarray(array(group, f.name)[:]) for f in layout.fields}
        data["sobol_indices"] = sweep_sensitivity(SOBOL_INDICES, layout.paths,
                                                  layout.fields, records)
    return data

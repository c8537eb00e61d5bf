"""What the report holds: the analyses at the configuration's speed and over a speed
range, their figures, the pedigree, the evidence, the credibility factors and a sweep's
results; each section computed here, or its reason for being absent recorded."""

from __future__ import annotations

import base64
import io
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lgdyn._version import __version__
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import Config, apply_override, parse_config
from lgdyn.report.evidence import Credibility, Evidence, block_evidence, credibility
from lgdyn.report.pedigree import Row, components, estimates, pedigree

#: The parameter whose critical value the report tabulates, where the model has it.
DAMPING_PARAMETER = "gear.torsional_damping"
#: Speeds of the critical-damping table.
DAMPING_SPEEDS = 12


@dataclass(frozen=True)
class Figure:
    """One figure: its caption and its PNG."""

    caption: str
    png: bytes

    @property
    def data_uri(self) -> str:
        """The PNG as a ``data:`` URI (the report needs no other file)."""
        return "data:image/png;base64," + base64.b64encode(self.png).decode("ascii")


@dataclass(frozen=True)
class Table:
    """A table: caption, column heads, rows of text."""

    caption: str
    head: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass
class Report:
    """The report's content, section by section; ``missing`` says why a section is empty."""

    title: str
    config_path: str
    command: str
    speed: float | None
    figures: list[Figure] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    pedigree: list[Row] = field(default_factory=list)
    estimates: dict[str, str] = field(default_factory=dict)
    evidence: dict[str, tuple[Evidence, ...]] = field(default_factory=dict)
    credibility: tuple[Credibility, ...] = ()
    sweep: dict[str, Any] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    version: str = __version__


def _png(ax: Any) -> bytes:
    import matplotlib.pyplot as plt

    figure = ax.get_figure(root=True)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110)
    plt.close(figure)
    return buffer.getvalue()


def _attempt(report: Report, section: str, work: Callable[[], None]) -> None:
    """Run one section; a model that cannot give it is recorded, not hidden."""
    try:
        work()
    except ParameterError as error:
        report.missing.append(f"{section}: not computed ({error})")


def load(config_path: str | Path, overrides: tuple[str, ...] = ()
         ) -> tuple[Config, dict[str, Any]]:
    """The configuration and its raw TOML (for the pedigree's given/default)."""
    from lgdyn.io.config import read_toml

    raw = read_toml(config_path)
    for item in overrides:
        apply_override(raw, item)
    return parse_config(raw), raw


def _speed_range(speed: float, speeds: tuple[float, float] | None) -> tuple[float, float]:
    return speeds if speeds is not None else (0.05 * speed, 1.5 * speed)


def _modes(report: Report, model: Any, speed: float, label: str) -> None:
    from lgdyn.analysis.eigen import eigen_analysis
    from lgdyn.plotting.locus import eigen_plot

    result = eigen_analysis(model, speed)
    rows = tuple((f"{m.frequency_hz:.5g}", f"{m.damping_ratio:.4g}",
                  f"{m.eigenvalue.real:.5g}", f"{m.eigenvalue.imag:.5g}",
                  "UNSTABLE" if m.eigenvalue.real > 0 else "stable")
                 for m in result.modes)
    report.tables.append(Table(f"Modes at {speed:g} m/s ({result.status})",
                               ("frequency [Hz]", "damping ratio [-]", "real part [1/s]",
                                "imaginary part [rad/s]", "stability"), rows))
    report.figures.append(Figure(f"Roots at {speed:g} m/s", _png(eigen_plot(
        result, case_label=label))))


def _locus(report: Report, model: Any, low: float, high: float, label: str) -> None:
    from lgdyn.analysis.root_locus import root_locus
    from lgdyn.plotting.locus import root_locus_plot

    result = root_locus(model, np.linspace(low, high, 120))
    report.figures.append(Figure(f"Root locus from {low:g} to {high:g} m/s",
                                 _png(root_locus_plot(result, case_label=label))))


def _critical_speeds(report: Report, model: Any, low: float, high: float) -> None:
    from lgdyn.analysis.critical_speed import critical_speeds

    result = critical_speeds(model, low, high)
    rows = tuple((f"{c.speed:.6g}", f"{c.frequency_hz:.5g}", c.direction,
                  "flutter (pair)" if c.multiplicity == 2 else "divergence (real root)")
                 for c in result.crossings)
    caption = f"Critical speeds between {low:g} and {high:g} m/s"
    if not rows:
        caption += ": no root crosses the imaginary axis in this range"
    report.tables.append(Table(caption, ("speed [m/s]", "frequency [Hz]", "direction",
                                         "kind"), rows))


def _critical_damping(report: Report, model: Any, low: float, high: float,
                      label: str) -> None:
    from lgdyn.analysis.critical_damping import critical_damping
    from lgdyn.plotting.figures import critical_damping_plot

    unit = model.spec(DAMPING_PARAMETER).unit
    result = critical_damping(model, DAMPING_PARAMETER, np.linspace(low, high, DAMPING_SPEEDS))
    rows = tuple((f"{p.speed:.5g}", "none up to the limit" if p.critical_value is None
                  else f"{p.critical_value:.5g}", p.status) for p in result.points)
    report.tables.append(Table(f"Critical {DAMPING_PARAMETER} [{unit}] against speed",
                               ("speed [m/s]", f"critical value [{unit}]", "status"), rows))
    report.figures.append(Figure(f"Critical {DAMPING_PARAMETER} against speed",
                                 _png(critical_damping_plot(result, case_label=label))))


def build_report(config_path: str | Path, *, overrides: tuple[str, ...] = (),
                 speed: float | None = None, speeds: tuple[float, float] | None = None,
                 sweep: Path | None = None, command: str = "lgdyn report") -> Report:
    """Everything the report shows for ``config_path`` (and the sweep store ``sweep``)."""
    from lgdyn.plotting import format_case_label

    config, raw = load(config_path, overrides)
    label = format_case_label(config.title, overrides)
    at = speed if speed is not None else config.speed
    report = Report(title=config.title or Path(config_path).stem,
                    config_path=str(config_path), command=command, speed=at)
    model = config.model
    if at is None:
        report.missing.append("modes, critical speeds, critical damping: no speed (set "
                              "[run] speed or give --speed)")
    else:
        low, high = _speed_range(at, speeds)
        _attempt(report, "modes", lambda: _modes(report, model, at, label))
        _attempt(report, "root locus", lambda: _locus(report, model, low, high, label))
        _attempt(report, "critical speeds", lambda: _critical_speeds(report, model, low, high))
        if _has(model, DAMPING_PARAMETER):
            _attempt(report, "critical damping",
                     lambda: _critical_damping(report, model, low, high, label))
        else:
            report.missing.append(f"critical damping: the model has no {DAMPING_PARAMETER}")
    report.pedigree = pedigree(config, raw)
    report.estimates = estimates(config)
    types = {type(block).type_name: type(block).__name__
             for block in components(config).values()}
    report.evidence = {name: block_evidence(name, types[name]) for name in sorted(types)}
    report.credibility = credibility()
    if sweep is not None:
        _sweep(report, sweep, label)
    return report


def _has(model: Any, path: str) -> bool:
    try:
        model.spec(path)
    except ParameterError:
        return False
    return True


def _sweep(report: Report, path: Path, label: str) -> None:
    from lgdyn.sweeps.figures import check_figure, sweep_figure
    from lgdyn.sweeps.plan import summarise
    from lgdyn.sweeps.store import read_store

    store = read_store(path)
    summary = summarise(store)
    report.sweep = summary
    try:
        check_figure(str(store.attributes.get("design")),
                     tuple(f.name for f in store.layout.fields))
        if summary["points_done"] == summary["points"]:
            report.figures.append(Figure(f"Sweep {path.name}", _png(sweep_figure(store, label))))
        else:
            report.missing.append(f"sweep figure: the store is incomplete "
                                  f"({summary['points_done']} of {summary['points']} points)")
    except ParameterError as error:
        report.missing.append(f"sweep figure: {error.problem}")

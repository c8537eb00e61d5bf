"""A sweep specification (``SWEEP.toml``) and the points it places.

Layout (docs/sweeps.md)::

    analysis = "eig"               # an analysis by its command name (lgdyn.sweeps.analyses)
    points_per_task = 16           # optional: points per task (default: the analysis's)
    [options]                      # the analysis's options, e.g. speed = "80 m/s"
    [grid]                         # a full grid: every combination of the axes
    "gear.caster" = "2 cm:20 cm:10"
    "speed" = "10:100:19"
    # or: [design] kind = "latin_hypercube" | "sobol", points = N, seed = S,
    #     with [design.ranges] "PATH" = "START:STOP"
    # or: [monte_carlo] samples = N, seed = S, with one table per uncertain key:
    #     [monte_carlo.parameters."tire.relaxation_length"]
    #     distribution = "normal", std = "5 mm"   (or relative_std = 0.05; nominal = ...)

Exactly one of ``[grid]``, ``[design]`` and ``[monte_carlo]``.  Every key is
checked before any work and a bad one named (a path that is no key of the
configuration, a malformed range, an unknown distribution).  The points
are a pure function of the spec and the configuration: the same spec
places the same points, bit for bit, which a resumed sweep relies on.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lgdyn.analysis.sobol import saltelli_matrices
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.io.quantities import parse_option, parse_quantity, parse_range
from lgdyn.sweeps.target import SweepTarget

#: Most points of one sweep (the design's values are held in memory: 8 bytes a value).
MAX_POINTS = 10_000_000
#: Most points along one grid axis.
MAX_AXIS = 1_000_000
_TOP_KEYS = ("analysis", "points_per_task", "options", "grid", "design", "monte_carlo",
             "sobol")
#: The design kind of a ``[sobol]`` table (a Saltelli sample for Sobol indices).
SOBOL_INDICES = "sobol_indices"
DESIGN_KINDS = ("latin_hypercube", "sobol")


@dataclass(frozen=True)
class Design:
    """The points of a sweep: ``values[point, parameter]`` [SI] of the keys ``paths``.

    ``axes`` holds a full grid's axes (``values`` is then their product, the
    last axis fastest); it is empty for a sampled design.
    """

    kind: str
    paths: tuple[str, ...]
    units: tuple[str, ...]
    values: FloatArray = field(repr=False)
    axes: tuple[FloatArray, ...] = field(default=(), repr=False)
    description: dict[str, Any] = field(default_factory=dict)

    @property
    def points(self) -> int:
        """Number of points."""
        return int(self.values.shape[0])

    @property
    def shape(self) -> tuple[int, ...]:
        """The grid's shape, or ``(points,)``."""
        return tuple(axis.size for axis in self.axes) if self.axes else (self.points,)


@dataclass(frozen=True)
class SweepSpec:
    """A read specification: the analysis, its raw options, the design, the task size."""

    analysis: str
    options: dict[str, Any]
    design: Design
    points_per_task: int | None
    text: str


def read_spec_text(path: str | Path, key: str = "--spec") -> str:
    """The text of a spec file, or a :class:`ParameterError` naming ``key``."""
    try:
        return Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise ParameterError(key, f"cannot read {str(path)!r}: {reason}") from None


def _read_text(text: str, analyses: tuple[str, ...]) -> tuple[dict[str, Any], str]:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ParameterError("--spec", f"not valid TOML: {error}") from None
    for key in data:
        if key not in _TOP_KEYS:
            raise ParameterError(key, f"unknown key of the sweep spec; valid: "
                                      f"{', '.join(_TOP_KEYS)}")
    analysis = data.get("analysis")
    if not isinstance(analysis, str):
        raise ParameterError("analysis", "missing: name the analysis, one of "
                                         + ", ".join(analyses))
    if analysis not in analyses:
        raise ParameterError("analysis", f"unknown analysis {analysis!r}; choose one of "
                                         + ", ".join(analyses))
    return data, analysis


def spec_analysis(text: str, analyses: tuple[str, ...]) -> str:
    """The analysis a spec's text names (checked against the known ``analyses``)."""
    return _read_text(text, analyses)[1]


def parse_spec(text: str, target: SweepTarget, analyses: tuple[str, ...]) -> SweepSpec:
    """Read a spec's text against its configuration; ``analyses`` are the known names."""
    data, analysis = _read_text(text, analyses)
    options = _table(data, "options")
    per_task = data.get("points_per_task")
    if per_task is not None and (isinstance(per_task, bool) or not isinstance(per_task, int)
                                 or not 1 <= per_task <= 1_000_000):
        raise ParameterError("points_per_task", f"a whole number from 1 to 1000000 "
                                                f"(got {per_task!r})")
    kinds = [key for key in READERS if key in data]
    if len(kinds) != 1:
        raise ParameterError("grid", "give exactly one of [grid], [design], [monte_carlo] "
                                     "and [sobol] "
                                     f"(got {', '.join(kinds) or 'none'})")
    design = READERS[kinds[0]](_table(data, kinds[0]), target)
    return SweepSpec(analysis=analysis, options=options, design=design,
                     points_per_task=per_task, text=text)


def _table(data: dict[str, Any], key: str) -> dict[str, Any]:
    table = data.get(key, {})
    if not isinstance(table, dict):
        raise ParameterError(key, f"must be a table [{key}]")
    return table


def _whole(value: Any, key: str, minimum: int, maximum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not minimum <= value <= maximum:
        raise ParameterError(key, f"a whole number from {minimum} to {maximum} (got {value!r})")
    return int(value)


def _seed(table: dict[str, Any], key: str) -> int:
    return _whole(table.get("seed", 0), f"{key}.seed", 0, 2**63 - 1)


def _paths(table: dict[str, Any], key: str, target: SweepTarget) -> list[tuple[str, str, Any]]:
    """``(path, unit, entry)`` of each key of a table of swept keys, each checked."""
    if not table:
        raise ParameterError(key, "lists no parameter: give at least one \"PATH\" = ...")
    entries = []
    speeds = [path for path in table if target.is_speed(path)]
    if len(speeds) > 1:
        raise ParameterError(speeds[1], f"the speed is given twice ({', '.join(speeds)})")
    for path, entry in table.items():
        entries.append((path, target.unit(path), entry))
    return entries


def read_grid(table: dict[str, Any], target: SweepTarget) -> Design:
    """``[grid]``: ``"PATH" = "START:STOP:N"`` axes, their full product."""
    axes, paths, units = [], [], []
    for path, unit, entry in _paths(table, "grid", target):
        if not isinstance(entry, str):
            raise ParameterError(path, f"expected \"START:STOP:N\" (got {entry!r})")
        start, stop, count = parse_range(entry, unit, path, with_count=True, max_count=MAX_AXIS)
        axes.append(np.linspace(start, stop, count))
        paths.append(path)
        units.append(unit)
    total = math.prod(axis.size for axis in axes)
    if total > MAX_POINTS:
        raise ParameterError("grid", f"{total} points; at most {MAX_POINTS} in one sweep")
    mesh = np.meshgrid(*axes, indexing="ij")
    values = np.stack([m.reshape(-1) for m in mesh], axis=1)
    return Design(kind="grid", paths=tuple(paths), units=tuple(units), values=values,
                  axes=tuple(axes))


def read_design(table: dict[str, Any], target: SweepTarget) -> Design:
    """``[design]``: a Latin hypercube or a scrambled Sobol sequence over ``[design.ranges]``."""
    from scipy.stats import qmc

    for key in table:
        if key not in ("kind", "points", "seed", "ranges"):
            raise ParameterError(f"design.{key}", "unknown key; valid: kind, points, seed, "
                                                  "ranges")
    kind = table.get("kind")
    if kind not in DESIGN_KINDS:
        raise ParameterError("design.kind", f"choose one of {', '.join(DESIGN_KINDS)} "
                                            f"(got {kind!r})")
    points = _whole(table.get("points"), "design.points", 2, MAX_POINTS)
    if kind == "sobol" and points & (points - 1):
        raise ParameterError("design.points", f"a Sobol design takes a power of 2 points, "
                                              f"which keeps its balance (got {points})")
    seed = _seed(table, "design")
    ranges = table.get("ranges", {})
    if not isinstance(ranges, dict):
        raise ParameterError("design.ranges", "must be a table of \"PATH\" = \"START:STOP\"")
    paths, units, lows, highs = [], [], [], []
    for path, unit, entry in _paths(ranges, "design.ranges", target):
        if not isinstance(entry, str):
            raise ParameterError(path, f"expected \"START:STOP\" (got {entry!r})")
        low, high, _ = parse_range(entry, unit, path, with_count=False,
                                   no_count_reason="the design places its own points")
        paths.append(path)
        units.append(unit)
        lows.append(low)
        highs.append(high)
    rng = np.random.default_rng(seed)
    sampler = (qmc.LatinHypercube(d=len(paths), rng=rng) if kind == "latin_hypercube"
               else qmc.Sobol(d=len(paths), scramble=True, rng=rng))
    values = qmc.scale(sampler.random(points), lows, highs)
    return Design(kind=kind, paths=tuple(paths), units=tuple(units),
                  values=np.ascontiguousarray(values, dtype=float),
                  description={"seed": seed, "lower": lows, "upper": highs})


def _normal_quantile(u: FloatArray, nominal: float, scale: float) -> FloatArray:
    from scipy.special import ndtri

    return nominal + scale * ndtri(u)


def _uniform_quantile(u: FloatArray, nominal: float, scale: float) -> FloatArray:
    return nominal + scale * (2.0 * u - 1.0)


def _lognormal_quantile(u: FloatArray, nominal: float, scale: float) -> FloatArray:
    from scipy.special import ndtri

    return nominal * np.exp(scale * ndtri(u))


def _normal(rng: np.random.Generator, size: int, nominal: float, scale: float) -> FloatArray:
    return nominal + scale * rng.standard_normal(size)


def _uniform(rng: np.random.Generator, size: int, nominal: float, scale: float) -> FloatArray:
    return nominal + scale * rng.uniform(-1.0, 1.0, size)


def _lognormal(rng: np.random.Generator, size: int, nominal: float, scale: float) -> FloatArray:
    return nominal * np.exp(scale * rng.standard_normal(size))


@dataclass(frozen=True)
class Distribution:
    """A distribution of an uncertain key about its nominal value.

    ``absolute`` and ``relative`` are the keys that give its spread: an absolute one in
    the key's unit and a relative one (a fraction of the nominal value).  ``draw`` makes
    random draws, ``quantile`` maps points of the unit interval (a quasi-random design).
    """

    name: str
    absolute: str
    relative: str
    draw: Callable[[np.random.Generator, int, float, float], FloatArray]
    quantile: Callable[[FloatArray, float, float], FloatArray]
    meaning: str


#: The distributions by name.
DISTRIBUTIONS = {d.name: d for d in (
    Distribution("normal", "std", "relative_std", _normal, _normal_quantile,
                 "nominal + std * N(0, 1)"),
    Distribution("uniform", "tolerance", "relative_tolerance", _uniform, _uniform_quantile,
                 "nominal + tolerance * U(-1, 1): the band nominal +- tolerance"),
    Distribution("lognormal", "", "relative_std", _lognormal, _lognormal_quantile,
                 "nominal * exp(relative_std * N(0, 1)): median the nominal value, the same "
                 "sign throughout"),
)}


def _uncertain_keys(parameters: Any, table_key: str, target: SweepTarget
                    ) -> list[tuple[str, str, Distribution, float, float]]:
    """``(path, unit, distribution, nominal, scale)`` of each declared uncertain key."""
    if not isinstance(parameters, dict):
        raise ParameterError(f"{table_key}.parameters", "one table per uncertain key: "
                                                        f"[{table_key}.parameters.\"PATH\"]")
    keys = []
    for path, unit, entry in _paths(parameters, f"{table_key}.parameters", target):
        key = f"{table_key}.parameters.{path}"
        if not isinstance(entry, dict):
            raise ParameterError(key, "must be a table with distribution and its spread")
        name = entry.get("distribution")
        if name not in DISTRIBUTIONS:
            raise ParameterError(f"{key}.distribution", f"choose one of "
                                 f"{', '.join(DISTRIBUTIONS)} (got {name!r})")
        distribution = DISTRIBUTIONS[name]
        valid = {"distribution", "nominal", distribution.relative} | (
            {distribution.absolute} if distribution.absolute else set())
        for item in entry:
            if item not in valid:
                raise ParameterError(f"{key}.{item}", f"unknown key for a {name} "
                                     f"distribution; valid: {', '.join(sorted(valid))}")
        nominal = (parse_quantity(entry["nominal"], unit, f"{key}.nominal")
                   if "nominal" in entry else target.nominal(path))
        spreads = [k for k in (distribution.absolute, distribution.relative) if k in entry]
        if len(spreads) != 1:
            raise ParameterError(key, "give one spread: "
                                 + " or ".join(k for k in (distribution.absolute,
                                                           distribution.relative) if k))
        if spreads[0] == distribution.absolute:
            scale = _quantity(entry[spreads[0]], unit, f"{key}.{spreads[0]}")
        else:
            relative = _quantity(entry[spreads[0]], "1", f"{key}.{spreads[0]}")
            scale = relative if name == "lognormal" else relative * abs(nominal)
        if not (math.isfinite(scale) and scale > 0.0):
            raise ParameterError(f"{key}.{spreads[0]}", f"the spread must be > 0 (got {scale:g})")
        keys.append((path, unit, distribution, nominal, scale))
    return keys


def _described(distribution: Distribution, nominal: float, scale: float) -> dict[str, Any]:
    return {"distribution": distribution.name, "nominal": nominal, "scale": scale,
            "meaning": distribution.meaning}


def read_monte_carlo(table: dict[str, Any], target: SweepTarget) -> Design:
    """``[monte_carlo]``: independent draws of each declared uncertain key."""
    for key in table:
        if key not in ("samples", "seed", "parameters"):
            raise ParameterError(f"monte_carlo.{key}", "unknown key; valid: samples, seed, "
                                                       "parameters")
    samples = _whole(table.get("samples"), "monte_carlo.samples", 2, MAX_POINTS)
    seed = _seed(table, "monte_carlo")
    rng = np.random.default_rng(seed)
    paths, units, columns, described = [], [], [], {}
    for path, unit, distribution, nominal, scale in _uncertain_keys(
            table.get("parameters", {}), "monte_carlo", target):
        columns.append(distribution.draw(rng, samples, nominal, scale))
        paths.append(path)
        units.append(unit)
        described[path] = _described(distribution, nominal, scale)
    return Design(kind="monte_carlo", paths=tuple(paths), units=tuple(units),
                  values=np.stack(columns, axis=1),
                  description={"seed": seed, "parameters": described})


def read_sobol_indices(table: dict[str, Any], target: SweepTarget) -> Design:
    """``[sobol]``: the Saltelli sample of the declared uncertain keys, for their Sobol
    indices (:mod:`lgdyn.analysis.sobol`): ``samples`` (``N``, a power of 2) rows of a
    scrambled ``2d``-dimensional Sobol sequence split into ``A`` and ``B``, mapped onto each
    key's distribution by its quantile function; ``N (d + 2)`` points in the order
    ``A, B, A_B^(1), ..., A_B^(d)``."""
    from scipy.stats import qmc

    for key in table:
        if key not in ("samples", "seed", "parameters"):
            raise ParameterError(f"sobol.{key}", "unknown key; valid: samples, seed, "
                                                 "parameters")
    keys = _uncertain_keys(table.get("parameters", {}), "sobol", target)
    limit = MAX_POINTS // (len(keys) + 2)
    samples = _whole(table.get("samples"), "sobol.samples", 2, limit)
    if samples & (samples - 1):
        raise ParameterError("sobol.samples", f"a power of 2 (the Sobol sequence's balance; "
                                              f"got {samples})")
    seed = _seed(table, "sobol")
    sampler = qmc.Sobol(d=2 * len(keys), scramble=True, rng=np.random.default_rng(seed))
    # a scrambled point is never 0 or 1 in exact arithmetic; keep the quantiles finite
    unit = np.clip(saltelli_matrices(sampler.random(samples)), 1e-12, 1.0 - 1e-12)
    columns = [distribution.quantile(unit[:, j], nominal, scale)
               for j, (_, _, distribution, nominal, scale) in enumerate(keys)]
    return Design(kind=SOBOL_INDICES, paths=tuple(k[0] for k in keys),
                  units=tuple(k[1] for k in keys), values=np.stack(columns, axis=1),
                  description={"seed": seed, "base_samples": samples,
                               "scheme": "Saltelli (2010): A, B, then A_B^(i) for each key",
                               "parameters": {path: _described(distribution, nominal, scale)
                                              for path, _, distribution, nominal, scale
                                              in keys}})


def _quantity(value: Any, unit: str, key: str) -> float:
    return parse_option(value, unit, key) if isinstance(value, str) else \
        parse_quantity(value, unit, key)


#: The readers of the three kinds of design, by their table.
READERS: dict[str, Callable[[dict[str, Any], SweepTarget], Design]] = {
    "grid": read_grid, "design": read_design, "monte_carlo": read_monte_carlo,
    "sobol": read_sobol_indices,
}

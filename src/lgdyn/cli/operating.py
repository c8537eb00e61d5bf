"""Operating points on the command line: a model whose speed is a state (``forward_motion``).

Such a model is linearised about its operating point at each speed
(:meth:`lgdyn.system.model.BlockModel.operating_point`).  The commands print
the point and store it: in the JSON (``"operating_point"``, or
``"operating_points"`` over speeds) and in NetCDF (:func:`dataset_variables`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from lgdyn.io.config import Config
    from lgdyn.system.equilibrium import OperatingPoint


def point_at(config: Config, speed: float) -> OperatingPoint | None:
    """The operating point the linearisation is about, for a model whose speed is a state."""
    from lgdyn.system.model import BlockModel

    model = config.model
    if not isinstance(model, BlockModel) or not model.speed_is_state:
        return None
    return model.operating_point(speed)


def settled(config: Config, speed: float) -> Config:
    """``config``, or, where Newton from its guess finds no operating point at ``speed``
    under ``--set`` overrides, ``config`` with its guess moved to the point carried over
    from the configuration as its file gives it (a homotopy in the overridden parameters,
    as the maps do: :func:`lgdyn.analysis.loop.changed_operating_points`).  A high
    proportional gain or a wide filter leaves the braking point where it was, but Newton
    from the guess can meet the single-acting brake clamped on the way ("the Jacobian is
    singular").  If the homotopy fails too, or the model is no braking model, Newton's
    failure is reported."""
    from dataclasses import replace

    from lgdyn.core.errors import ParameterError
    from lgdyn.system.equilibrium import EquilibriumError
    from lgdyn.system.model import BlockModel

    model = config.model
    if not isinstance(model, BlockModel) or not model.speed_is_state:
        return config
    try:
        model.operating_point(speed)
        return config
    except EquilibriumError as failure:
        if config.unmodified is None:
            raise
        from lgdyn.analysis.loop import changed_operating_points

        try:
            base = config.unmodified().model
            if not isinstance(base, BlockModel):
                raise failure from None
            point = changed_operating_points(base, model, [float(speed)])[0]
        except ParameterError:  # an EquilibriumError too, or no braking model
            raise failure from None
    moved = model.with_values(point.parameters) if point.parameters else model
    guess = dict(zip(point.state_names, (float(v) for v in point.states), strict=True))
    return replace(config, model=replace(moved, operating=replace(model.operating,
                                                                  guess=guess)))


def describe(point: OperatingPoint, config: Config) -> list[str]:
    """The operating point as text: states, adjusted parameters, targeted signals, residual."""
    from lgdyn.system.model import BlockModel

    model = config.model
    assert isinstance(model, BlockModel)  # point_at gave the point
    units = model.state_units
    held = {f"{model.speed_block}.speed", *model.operating.hold}
    diagram = model.diagram()
    lines = [f"operating point (Newton, {point.iterations} iterations, scaled residual "
             f"{point.residual:.1e}): held states kept, the others steady"]
    width = max(len(name) for name in point.state_names)
    for name, value, rate in zip(point.state_names, point.states, point.derivatives,
                                 strict=True):
        note = f"  held (its rate {rate:.6g} [SI])" if name in held else ""
        lines.append(f"  {name:<{width}} {value:14.6g} {units[name]}{note}")
    for path, value in point.parameters.items():
        lines.append(f"  adjusted {path} = {value:.6g} {model.spec(path).unit}")
    for path, value in point.signals.items():
        block, _, signal = path.partition(".")
        lines.append(f"  target {path} = {value:.6g} {diagram.signal(block, signal).unit}")
    return lines


def points_at(config: Config, speeds: Any) -> list[OperatingPoint] | None:
    """The operating point at each of ``speeds`` [m/s], for a model whose speed is a state."""
    if point_at(config, float(speeds[0])) is None:
        return None
    return [point_at(config, float(speed)) for speed in speeds]  # type: ignore[misc]


def dataset_variables(points: list[OperatingPoint], config: Config
                      ) -> dict[str, tuple[tuple[str], Any, dict[str, str]]]:
    """NetCDF variables over ``speed`` of the points: each state, each adjusted parameter
    and each targeted signal (``operating_point.<name>``), and the residual."""
    import numpy as np

    from lgdyn.system.model import BlockModel

    model = config.model
    assert isinstance(model, BlockModel)  # points_at gave the points
    units = model.state_units
    first = points[0]
    variables: dict[str, tuple[tuple[str], Any, dict[str, str]]] = {}
    for i, name in enumerate(first.state_names):
        variables[f"operating_point.{name}"] = (
            ("speed",), np.array([p.states[i] for p in points]),
            {"units": units[name], "long_name": f"state {name} at the operating point"})
    for path in first.parameters:
        variables[f"operating_point.{path}"] = (
            ("speed",), np.array([p.parameters[path] for p in points]),
            {"units": model.spec(path).unit,
             "long_name": f"parameter {path} adjusted at the operating point"})
    diagram = model.diagram()
    for path in first.signals:
        block, _, signal = path.partition(".")
        variables[f"operating_point.{path}"] = (
            ("speed",), np.array([p.signals[path] for p in points]),
            {"units": diagram.signal(block, signal).unit,
             "long_name": f"signal {path} targeted at the operating point"})
    variables["operating_point_residual"] = (
        ("speed",), np.array([p.residual for p in points]),
        {"units": "1", "long_name": "scaled residual of the operating point's equations"})
    return variables

"""The block form of Moreland's tire, Sperling's family and the slip tire, against the legacy code.

The hand-derived port models (``ports()``) and the slip tire's hand-written
compiled kernel were the only definitions of these tires before the block
model (issue 9); they are kept as oracles here:

* the exact (complex-step) linearisation of each block, on the torsion gear
  and on the swivel, for random parameters and speeds, equals the legacy
  hand-derived assembly;
* the compiled block kernel of the slip tire equals its legacy compiled
  right-hand side at random states, with each slip angle and side-force law,
  in small and large angles;
* the NumPy evaluation of the block equations equals their compiled kernel
  (one source, two paths);
* with large-angle kinematics a wheel's equations depend only on its
  wheel-frame velocities (a heading is a rotation of the frame).

Tolerances.  Both sides evaluate the same formulas in double precision, in
a different order (an inverse against a solve, products regrouped), so they
differ by rounding, a few units of 1e-16 of the terms that make up a value.
Where terms cancel, that is large against the value itself, so each value is
compared against the size of its terms: a row of a system matrix against its
largest entry (the entries of one row are the terms of one state's rate), an
acceleration against the generalised forces it is made of
(:func:`term_scales`).  1e-12 and 1e-13 leave a factor 100 to 1000
over the differences measured (below 1e-14 and 1e-15) and are far below any
error of a formula: a wrong sign, factor or term shows at order one.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from lgdyn.components.block import Block
from lgdyn.components.motion import ConstantSpeed
from lgdyn.components.structures.swivel import Swivel
from lgdyn.components.structures.torsion import Torsion
from lgdyn.components.tires.moreland import Moreland
from lgdyn.components.tires.moreland_family import (
    Curvature,
    CurvatureRigid,
    DeCarbon,
    ImprovedMoreland,
    Kalker,
    ModifiedMoreland,
)
from lgdyn.components.tires.slip import Slip
from lgdyn.system.diagram import Diagram, interconnect
from lgdyn.system.evaluation import Evaluation, Evaluator
from lgdyn.system.records import record
from lgdyn.system.templates import gear_diagram, with_kinematics
from tests.oracles.assembly import assemble

Size = int | None
KINEMATICS = ("small_angle", "large_angle")
SLIP_ANGLES = ("linear", "atan", "seed001")
LAWS = ("linear", "cubic", "magic_formula")


def spread(rng: np.random.Generator, low: float, high: float, size: Size) -> Any:
    """Log-uniform in ``[low, high]`` (both > 0)."""
    return 10.0 ** rng.uniform(np.log10(low), np.log10(high), size)


def signed(rng: np.random.Generator, low: float, high: float, size: Size) -> Any:
    """Magnitude log-uniform in ``[low, high]``, random sign."""
    return spread(rng, low, high, size) * rng.choice((-1.0, 1.0), size)


def torsion(rng: np.random.Generator, size: Size) -> Torsion:
    return Torsion(yaw_inertia=spread(rng, 0.2, 20.0, size),
                   torsional_stiffness=rng.uniform(0.0, 2e5, size),
                   torsional_damping=rng.uniform(0.0, 100.0, size),
                   caster=signed(rng, 0.01, 0.5, size))


def swivel(rng: np.random.Generator, size: Size) -> Swivel:
    return Swivel(mass=spread(rng, 5.0, 500.0, size),
                  radius_of_gyration=spread(rng, 0.03, 0.5, size),
                  cg_offset=rng.uniform(-0.2, 0.4, size), caster=signed(rng, 0.01, 0.5, size),
                  lateral_stiffness=spread(rng, 1e3, 1e7, size),
                  yaw_stiffness=spread(rng, 1e2, 1e6, size),
                  lateral_damping=rng.uniform(0.0, 500.0, size),
                  yaw_damping=rng.uniform(0.0, 100.0, size))


def moreland(rng: np.random.Generator, size: Size, mass: bool = True) -> Moreland:
    return Moreland(lateral_stiffness=spread(rng, 1e4, 1e7, size),
                    lateral_damping=rng.uniform(0.0, 1e3, size),
                    yaw_coefficient=spread(rng, 1e-7, 1e-3, size),
                    yaw_time_constant=spread(rng, 1e-4, 1.0, size),
                    torsional_stiffness=rng.uniform(0.0, 3e4, size),
                    torsional_damping=rng.uniform(0.0, 30.0, size),
                    tire_mass=rng.uniform(0.0, 50.0, size) * mass,
                    tire_yaw_inertia=rng.uniform(0.0, 2.0, size) * mass)


def modified(rng: np.random.Generator, size: Size, mass: bool = True) -> ModifiedMoreland:
    return ModifiedMoreland(lateral_stiffness=spread(rng, 1e4, 1e7, size),
                            yaw_coefficient=spread(rng, 1e-7, 1e-3, size),
                            lag_length=spread(rng, 0.01, 3.0, size),
                            aligning_stiffness=rng.uniform(0.0, 3e4, size))


def improved(rng: np.random.Generator, size: Size, mass: bool = True) -> ImprovedMoreland:
    return ImprovedMoreland(lateral_stiffness=spread(rng, 1e4, 1e7, size),
                            yaw_coefficient=spread(rng, 1e-7, 1e-3, size),
                            lag_length=spread(rng, 0.01, 3.0, size),
                            aligning_stiffness=rng.uniform(0.0, 3e4, size))


def curvature(rng: np.random.Generator, size: Size, mass: bool = True) -> Curvature:
    return Curvature(lateral_stiffness=spread(rng, 1e4, 1e7, size),
                     aligning_stiffness=spread(rng, 1e1, 1e5, size),
                     curvature_per_force=spread(rng, 1e-7, 1e-3, size),
                     curvature_per_moment=spread(rng, 1e-5, 1e-1, size))


def de_carbon(rng: np.random.Generator, size: Size, mass: bool = True) -> DeCarbon:
    return DeCarbon(lateral_stiffness=spread(rng, 1e4, 1e7, size),
                    side_slip_stiffness=spread(rng, 1e3, 1e7, size),
                    aligning_stiffness=rng.uniform(0.0, 3e4, size))


def curvature_rigid(rng: np.random.Generator, size: Size, mass: bool = True) -> CurvatureRigid:
    return CurvatureRigid(aligning_stiffness=spread(rng, 1e1, 1e5, size),
                          curvature_per_force=spread(rng, 1e-7, 1e-3, size),
                          curvature_per_moment=spread(rng, 1e-5, 1e-1, size))


def kalker(rng: np.random.Generator, size: Size, mass: bool = True) -> Kalker:
    return Kalker(cornering_stiffness=spread(rng, 1e3, 1e7, size),
                  aligning_stiffness=rng.uniform(0.0, 3e4, size),
                  pneumatic_caster=rng.uniform(-0.2, 0.2, size),
                  spin_moment=rng.uniform(0.0, 3e3, size))


def slip(rng: np.random.Generator, size: Size, mass: bool = True, angle: str = "linear",
         law: str = "linear") -> Slip:
    return Slip(cornering_stiffness=spread(rng, 1e3, 1e7, size),
                aligning_stiffness=rng.uniform(0.0, 3e4, size), slip_kinematics=angle,
                side_force_law=law, normal_force=spread(rng, 1e2, 1e6, size),
                friction_coefficient=rng.uniform(0.2, 1.2, size),
                shape_factor=rng.uniform(1.0, 2.0, size),
                curvature_factor=rng.uniform(-2.0, 1.0, size),
                tire_mass=rng.uniform(0.0, 50.0, size) * mass,
                tire_yaw_inertia=rng.uniform(0.0, 2.0, size) * mass)


TIRES: dict[str, Callable[..., Block]] = {
    "moreland": moreland, "modified_moreland": modified, "improved_moreland": improved,
    "curvature": curvature, "de_carbon": de_carbon, "curvature_rigid": curvature_rigid,
    "kalker": kalker, "slip": slip,
}
GEARS: dict[str, Callable[..., Any]] = {"torsion": torsion, "swivel": swivel}
BATCH = 64


def row_relative(a: np.ndarray, b: np.ndarray, terms: np.ndarray | None = None) -> float:
    """Largest ``|a - b|`` in each row over the row's largest term (default ``|b|``)."""
    scale = np.abs(b if terms is None else terms).max(axis=-1, keepdims=True)
    return float((np.abs(a - b) / np.where(scale > 0.0, scale, 1.0)).max())


def projector(system: Any) -> np.ndarray:
    """``P = L^T (L L^T)^-1 L`` of the constraint rows ``L``: the deflation is ``-beta P``."""
    rows = system.constraint_rows
    return np.swapaxes(rows, -1, -2) @ np.linalg.solve(rows @ np.swapaxes(rows, -1, -2), rows)


def reaction_terms(diagram: Diagram, system: Any) -> np.ndarray:
    """``|B Lambda|`` by entry: the reaction's part of ``A0 + B Lambda``, with
    ``B = df/dlambda`` by the complex step."""
    evaluator = Evaluator(diagram)
    n, k = evaluator.size, evaluator.constraint_count
    reactions = []
    for j in range(k):
        step = np.zeros((k, 1), dtype=complex)
        step[j] = 1e-20j
        result = evaluator.evaluate(0.0, np.zeros((n, 1), dtype=complex), multipliers=step)
        reactions.append(np.moveaxis(result.derivatives.imag / 1e-20, 0, -1))
    return np.abs(np.stack(reactions, axis=-1) @ system.multipliers)


@pytest.mark.parametrize("gear_name", list(GEARS))
@pytest.mark.parametrize("tire_name", list(TIRES))
def test_block_linearisation_is_the_legacy_assembly(tire_name: str, gear_name: str) -> None:
    rng = np.random.default_rng([7, list(TIRES).index(tire_name), list(GEARS).index(gear_name)])
    gear, tire = GEARS[gear_name](rng, BATCH), TIRES[tire_name](rng, BATCH)
    speed = spread(rng, 0.5, 400.0, BATCH)
    reference = assemble(gear, tire, speed)
    for kinematics in KINEMATICS:  # large-angle equations linearise to the same at rest
        diagram = gear_diagram(gear, tire, speed, kinematics)
        system = Evaluator(diagram).linearise()
        assert system.state_names == reference.state_names
        assert system.constraint_count == reference.constraint_count
        if not reference.constraint_count:
            assert row_relative(system.matrix, reference.matrix) < 1e-12
            continue
        # The constraint, its reaction, the constrained matrix A0 + B Lambda (the deflated
        # A plus beta P), the deflation rate and the spectrum.  A0 + B Lambda is compared
        # against its terms: where the reaction nearly cancels the free dynamics (a slow
        # rigid wheel stiffens the gear by orders of magnitude), its rounding is of their
        # size, not of the sum's; beta = 1 + 2 max row sum of it inherits that rounding.
        assert row_relative(system.constraint_rows, reference.constraint_rows) < 1e-12
        assert row_relative(system.multipliers, reference.multipliers) < 1e-12
        rate, theirs_rate = system.deflation_rate, reference.deflation_rate
        deflation = rate[..., None, None] * projector(system)
        constrained = system.matrix + deflation
        theirs = reference.matrix + theirs_rate[..., None, None] * projector(reference)
        terms = (np.abs(constrained) + 2.0 * reaction_terms(diagram, system)
                 + 2.0 * np.abs(deflation))
        assert row_relative(constrained, theirs, terms) < 1e-12
        assert np.all(np.abs(rate - theirs_rate)
                      < 1e-12 * (1.0 + 2.0 * terms.sum(axis=-1).max(axis=-1)))
        mine = np.sort_complex(np.linalg.eigvals(system.matrix))
        spectrum = np.sort_complex(np.linalg.eigvals(reference.matrix))
        radius = np.abs(spectrum).max(axis=-1)
        assert (np.abs(mine - spectrum).max(axis=-1) / radius).max() < 1e-10


@pytest.mark.parametrize("angle", SLIP_ANGLES)
def test_slip_linearisation_with_every_law(angle: str) -> None:
    # The laws differ away from zero slip only; seed 001's slip angle has no slope at rest.
    rng = np.random.default_rng([11, SLIP_ANGLES.index(angle)])
    for law in LAWS:
        for gear in (torsion(rng, BATCH), swivel(rng, BATCH)):
            tire = slip(rng, BATCH, angle=angle, law=law)
            speed = spread(rng, 0.5, 400.0, BATCH)
            reference = assemble(gear, tire, speed)
            for kinematics in KINEMATICS:
                system = Evaluator(gear_diagram(gear, tire, speed, kinematics)).linearise()
                assert row_relative(system.matrix, reference.matrix) < 1e-12


# --- Large angles: the wheel's equations in its own frame ----------------------------------

def tire_records(tire: Block, heading: float, forward: float, lateral: float, rate: float,
                 states: np.ndarray, reaction: float) -> tuple[Any, Any, Any]:
    """``x``, ``u`` and ``p`` of a tire whose contact moves at ``(forward, lateral)`` in the
    wheel frame, the wheel heading ``heading``."""
    cos, sin = np.cos(heading), np.sin(heading)
    inputs = {"contact_vx": forward * cos - lateral * sin, "contact_vy": forward * sin
              + lateral * cos, "contact_yaw": heading, "contact_yaw_rate": rate,
              "speed": forward}
    fields = [s.field for s in tire.input_signals()]
    values = [inputs[f] for f in fields]
    if type(tire).multiplier_outputs:
        fields.append("contact_fy")
        values.append(reaction)
    u = record(tuple(fields), values)
    x = record(tuple(s.field for s in tire.state_signals()), list(states))
    p_values = tire.parameter_values()
    p = record(tuple(p_values), list(p_values.values()))
    return x, u, p


def evaluate_tire(tire: Block, *args: Any) -> np.ndarray:
    x, u, p = tire_records(tire, *args)
    equations = tire.equation_set()
    values: list[Any] = []
    if equations.derivatives is not None and tire.state_signals():
        values.extend(equations.derivatives(0.0, x, u, p))
    values.extend(equations.outputs(0.0, x, u if tire.feedthrough else None, p))
    if equations.constraints is not None:
        values.extend(equations.constraints(0.0, x, u, p))
    return np.array(values, dtype=float)


@pytest.mark.parametrize("tire_name", list(TIRES))
def test_large_angles_depend_on_the_wheel_frame_only(tire_name: str) -> None:
    # A heading is a rotation of the ground frame: at any heading, the same wheel-frame
    # velocities give the same equations, and at heading 0, rolling at the run's speed,
    # they are the small-angle ones (which read dy_c/dt - V psi = v_lat and V there).
    rng = np.random.default_rng([13, list(TIRES).index(tire_name)])
    for _ in range(20):
        tire = TIRES[tire_name](rng, None)
        large = with_kinematics(tire, "large_angle")
        small = with_kinematics(tire, "small_angle")
        n = len(tire.state_signals())
        args = (rng.uniform(2.0, 80.0), rng.normal() * 3.0, rng.normal() * 5.0,
                rng.normal(size=n) * 0.01, rng.normal() * 1e4)
        straight = evaluate_tire(large, 0.0, *args)
        assert np.array_equal(straight, evaluate_tire(small, 0.0, *args))
        for heading in rng.uniform(-1.4, 1.4, 4):
            # Rotating the velocities rounds them by ~1e-16 of the speed.
            assert evaluate_tire(large, heading, *args) == pytest.approx(straight, rel=1e-12)


@pytest.mark.parametrize("tire_name", list(TIRES))
def test_large_angles_rolling_along_the_heading_is_free(tire_name: str) -> None:
    # A wheel that rolls straight along its own heading, at any angle, does not slip:
    # relaxed tire states stay relaxed and carry no load (to rounding, against the response
    # to a slip of 1 m/s), where the small-angle equations, which see the slip source
    # V psi - dy_c/dt = V (sin psi - psi), do not.
    rng = np.random.default_rng([17, list(TIRES).index(tire_name)])
    tire = TIRES[tire_name](rng, None)
    n = len(tire.state_signals())
    large, small = with_kinematics(tire, "large_angle"), with_kinematics(tire, "small_angle")
    for heading in (0.3, -0.8, 1.2):
        free = evaluate_tire(large, heading, 40.0, 0.0, 0.0, np.zeros(n), 0.0)
        slipping = evaluate_tire(large, heading, 40.0, 1.0, 0.0, np.zeros(n), 0.0)
        assert np.abs(free).max() <= 1e-13 * np.abs(slipping).max()
        linear = evaluate_tire(small, heading, 40.0, 0.0, 0.0, np.zeros(n), 0.0)
        assert np.abs(linear).max() > 1e-3 * np.abs(slipping).max()


# --- Compiled: one diagram of every compiled tire, and the legacy slip kernel ---------------

#: The tires with a time-domain kernel, each on its own torsion gear, and the slip tire on a
#: swivel too: one diagram, compiled once.
COMPILED = ("moreland", "modified_moreland", "improved_moreland", "curvature", "de_carbon",
            "kalker", "slip")


def compiled_diagram(rng: np.random.Generator, speed: float, kinematics: str,
                     angle: str = "linear", law: str = "linear", mass: bool = True) -> Diagram:
    """Every compiled tire on a torsion gear, and a slip tire on a swivel.  A slip tire's
    side-force law is chosen when it is built (its equations evaluate that law only), so a
    kernel serves one law: beside the linear law's diagram of every tire, another law's
    holds the slip tires only (a compile each, kept small)."""
    blocks: dict[str, Block] = {"run": ConstantSpeed(speed=speed)}
    connections = []
    for name in (COMPILED if law == "linear" else ("slip",)):
        options = {"angle": angle, "law": law} if name == "slip" else {}
        blocks[f"gear_{name}"] = with_kinematics(torsion(rng, None), kinematics)
        blocks[f"tire_{name}"] = with_kinematics(TIRES[name](rng, None, mass, **options),
                                                 kinematics)
        connections.append((f"gear_{name}.contact", f"tire_{name}.contact"))
    blocks["swivel"] = with_kinematics(swivel(rng, None), kinematics)
    blocks["swivel_slip"] = with_kinematics(slip(rng, None, False, angle, law), kinematics)
    connections.append(("swivel.contact", "swivel_slip.contact"))
    return interconnect(blocks, connections)


def random_state(rng: np.random.Generator, names: tuple[str, ...]) -> np.ndarray:
    """States over many scales: yaw to 0.8 rad, rates to tens per second, down to 1e-5 of
    that (seed 001's slip angle switches at 2.5 cm/s)."""
    scales = {"yaw": 0.8, "yaw_rate": 20.0, "lateral": 0.1, "lateral_rate": 5.0,
              "deflection": 0.05, "slip_angle": 0.2, "contact_angle": 0.2}
    size = np.array([scales[n.split(".")[1]] for n in names])
    return rng.uniform(-1.0, 1.0, len(names)) * size * 10.0 ** rng.uniform(-5.0, 0.0)


def term_scales(diagram: Diagram, x: np.ndarray, evaluation: Evaluation) -> np.ndarray:
    """The size of the terms each rate is made of, for the comparison of two evaluations.

    Two evaluations of one formula in a different order differ by rounding of its terms,
    not of its value.  A coordinate's rate is a copy (its own size).  An acceleration
    ``M^-1 Q`` takes ``|M^-1| G + |M^-1| |M| |q''|``, with ``G`` the sum of the magnitudes
    of the generalised forces' terms (springs, dampers, the tire's force and moment on
    their lever arms): the forward-error bound of a sum and of a solve.  A tire state's
    rate takes its own size and the largest term ``|J_ij x_j|`` of its Jacobian at ``x``
    (each of these equations is a sum of terms linear in one state or input).
    """
    scale = np.abs(x).copy()
    signals = evaluation.signals
    dx = evaluation.derivatives[:, 0]
    jacobian = Evaluator(diagram).linearise(x).matrix
    offset = 0
    for name, block in diagram.blocks.items():
        size = len(block.state_signals())
        rows = slice(offset, offset + size)
        if isinstance(block, Torsion):
            psi, rate = x[offset], x[offset + 1]
            tire = _tire_of(diagram, name)
            carried = diagram.blocks[tire]
            inertia = (block.yaw_inertia + getattr(carried, "tire_mass", 0.0) * block.caster**2
                       + getattr(carried, "tire_yaw_inertia", 0.0))
            terms = (abs(block.torsional_stiffness * psi) + abs(block.torsional_damping * rate)
                     + abs(block.caster * _load(signals, tire, "fy"))
                     + abs(_load(signals, tire, "mz")))
            scale[offset + 1] = terms / inertia + abs(dx[offset + 1])
        elif isinstance(block, Swivel):
            y, psi, dy, rate = x[rows]
            tire = _tire_of(diagram, name)
            force, moment = _load(signals, tire, "fy"), _load(signals, tire, "mz")
            cos = np.cos(psi) if block.kinematics == "large_angle" else 1.0
            m, a_m, i_m = block.mass, block.cg_offset, block.radius_of_gyration
            mass = np.array([[m, -m * a_m * cos], [-m * a_m * cos, m * (a_m**2 + i_m**2)]])
            gross = np.array([
                abs(force) + abs(m * a_m * rate**2) + abs(block.lateral_stiffness * y)
                + abs(block.lateral_damping * dy),
                abs(block.caster * force) + abs(moment) + abs(block.yaw_stiffness * psi)
                + abs(block.yaw_damping * rate)])
            inverse = np.abs(np.linalg.inv(mass))
            accelerations = np.abs(dx[offset + 2:offset + 4])
            scale[offset + 2:offset + 4] = inverse @ gross + inverse @ np.abs(mass) @ accelerations
        elif size:
            scale[rows] = np.abs(dx[rows]) + np.abs(jacobian[rows] * x).max(axis=-1)
        offset += size
    return scale


def _load(signals: dict[Any, Any], tire: str, load: str) -> float:
    """A tire's load [N or N m] in an evaluation of one state."""
    return float(np.ravel(np.real(signals[(tire, f"contact.{load}")]))[0])


def _tire_of(diagram: Diagram, gear: str) -> str:
    return next(w.target[0] for w in diagram.wires if w.source[0] == gear
                and w.source[1].startswith("contact."))


@pytest.fixture(scope="module")
def compiled() -> Callable[[str], Any]:
    """The compiled kernel of :func:`compiled_diagram`'s diagrams of each side-force law
    (compiled when first asked for; the values travel in the parameter vectors)."""
    from lgdyn.system.codegen import compile_diagram

    kernels: dict[str, Any] = {}

    def kernel(law: str) -> Any:
        if law not in kernels:
            rng = np.random.default_rng(19)
            kernels[law] = compile_diagram(compiled_diagram(rng, 30.0, "small_angle", law=law))
        return kernels[law]

    return kernel


def evaluate_compiled(compiled: Callable[[str], Any], diagram: Diagram,
                      x: np.ndarray) -> np.ndarray:
    """The compiled right-hand side of ``diagram`` (its slip tires' law's kernel) at ``x``."""
    law = diagram.blocks["swivel_slip"].side_force_law  # type: ignore[attr-defined]
    system = compiled(law)
    dx = np.empty_like(x)
    system.evaluate(0.0, x, system.layout.vectors(diagram.blocks), dx)
    return dx


def test_numpy_and_compiled_evaluations_agree(compiled: Callable[[str], Any]) -> None:
    rng = np.random.default_rng(23)
    worst = 0.0
    for case in range(60):
        kinematics = KINEMATICS[case % 2]
        angle, law = SLIP_ANGLES[case % 3], LAWS[(case // 3) % 3]
        diagram = compiled_diagram(rng, spread(rng, 0.5, 400.0, None), kinematics, angle, law)
        x = random_state(rng, diagram.state_names)
        evaluation = Evaluator(diagram).evaluate(0.0, x[:, None])
        mine = evaluation.derivatives[:, 0]
        theirs = evaluate_compiled(compiled, diagram, x)
        difference = np.abs(mine - theirs) / term_scales(diagram, x, evaluation)
        worst = max(worst, float(difference.max()))
    assert worst < 1e-13


def test_slip_block_kernel_is_the_legacy_kernel(compiled: Callable[[str], Any]) -> None:
    from tests.oracles.dynamics import array_right_hand_side, parameter_vectors

    rng = np.random.default_rng(29)
    worst = 0.0
    for case in range(90):
        kinematics = KINEMATICS[case % 2]
        angle, law = SLIP_ANGLES[(case // 2) % 3], LAWS[(case // 6) % 3]
        speed = spread(rng, 0.5, 400.0, None)
        # The legacy compiled path carries no tire inertia (simulate() falls back without it).
        diagram = compiled_diagram(rng, speed, kinematics, angle, law, mass=False)
        names = diagram.state_names
        x = random_state(rng, names)
        dx = evaluate_compiled(compiled, diagram, x)
        evaluation = Evaluator(diagram).evaluate(0.0, x[:, None])
        scale = term_scales(diagram, x, evaluation)
        for gear_name, tire_name in (("gear_slip", "tire_slip"), ("swivel", "swivel_slip")):
            gear, tire = diagram.blocks[gear_name], diagram.blocks[tire_name]
            rows = [i for i, n in enumerate(names) if n.startswith(f"{gear_name}.")]
            legacy = array_right_hand_side(gear, tire)  # type: ignore[arg-type]
            p = parameter_vectors(gear, tire, speed,  # type: ignore[arg-type]
                                  kinematics == "large_angle", (0.0, 0.0, 0.0))
            reference = np.empty(len(rows))
            legacy(0.0, np.ascontiguousarray(x[rows]), p, reference)
            worst = max(worst, float((np.abs(dx[rows] - reference) / scale[rows]).max()))
            assert np.all(np.isfinite(reference))
    assert worst < 1e-13


def test_small_angle_kernels_are_the_legacy_linear_models(
        compiled: Callable[[str], Any]) -> None:
    # With small angles and the linear laws these tires' equations are linear: the compiled
    # right-hand side at any state (not only its slope at rest) is the legacy x' = A x,
    # to the rounding of the terms of A x.
    rng = np.random.default_rng(31)
    for _ in range(10):
        speed = spread(rng, 0.5, 400.0, None)
        diagram = compiled_diagram(rng, speed, "small_angle")
        names = diagram.state_names
        x = random_state(rng, names)
        dx = evaluate_compiled(compiled, diagram, x)
        for name in COMPILED:
            gear, tire = diagram.blocks[f"gear_{name}"], diagram.blocks[f"tire_{name}"]
            rows = [i for i, n in enumerate(names) if n.split(".")[0] in (f"gear_{name}",
                                                                         f"tire_{name}")]
            matrix = assemble(gear, tire, speed).matrix  # type: ignore[arg-type]
            terms = np.abs(matrix) @ np.abs(x[rows])
            assert np.all(np.abs(dx[rows] - matrix @ x[rows]) <= 1e-13 * terms)

"""Seed 000's truck gear (``examples/bogie_chatter.toml``) against hand derivations.

* **The hand reduction to the 3-DOF chatter model.**  With the strut's bending
  planes uncoupled (``bending_coupling = 0``) and the two axles alike, the truck is
  symmetric about its x-z plane: at the straight braking point its lateral, roll
  and yaw motions decouple exactly from the fore-aft ones, and what remains is
  seed 000's 3-DOF chatter model (``docs/brake_chatter.md``: the strut's fore-aft
  bending, the brakes' wind-up, the forward motion, the wheels' spin) with the
  axle's pitch ``kappa x`` replaced by the strut's end bending ``theta``, a
  coordinate of its own on the spring ``k_b (theta - kappa x)^2/2``, and two braked
  axles.  Its equations, written here by hand in NumPy from that page and not from
  the blocks, give a Jacobian whose roots equal the blocks' fore-aft roots to 1e-9
  (relative; both are exact derivatives of the same equations, so the difference
  is the eigensolver's rounding, 3e-12 here).  The same hand model with the end
  bending's coupling of the wrong sign fails by far more.
* **The 3-DOF limit itself.**  With the end bending stiffened 1e4-fold (``theta``
  slaved to ``kappa x``) and the tire, brake and wheel values of one axle's pair
  lumped into one, the chatter and in-phase squeal roots approach those of the
  existing 3-DOF blocks (``brake_strut`` + ``longitudinal_tire`` + ``wheel`` +
  ``brake_lining``) as ``1/k_b``.
* **The tire pair** against its closed forms: side force slope ``2/C``, roll moment
  ``-K_z t^2/2`` of the vertical springs, the tread's yaw damping ``C_w t^2/(2V)``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from lgdyn.analysis.bogie import CHATTER_BAND, SQUEAL_BAND, bogie_modes, least_stable
from lgdyn.components.tires.moreland_braking import moreland_braking_outputs
from lgdyn.io.blocks import parse_general
from lgdyn.system.records import record

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "bogie_chatter.toml"
#: Roots of two exact Jacobians of the same equations (module docstring).
ROOT_TOLERANCE = 1e-9
FORE_AFT = ("aircraft.speed", "gear.fore_aft", "gear.end_bending", "gear.forward_wind_up",
            "gear.aft_wind_up", "gear.fore_aft_rate", "gear.end_bending_rate",
            "gear.forward_wind_up_rate", "gear.aft_wind_up_rate", "forward_wheel.spin_rate",
            "aft_wheel.spin_rate")


def _load(**changes: Any) -> tuple[Any, float]:
    data = tomllib.loads(EXAMPLE.read_text())
    for table in data["block"]:
        for path, value in changes.items():
            block, _, key = path.partition(".")
            if table["name"] == block:
                table[key] = value
    model, speed, _ = parse_general(data)
    assert speed is not None
    return model, speed


@pytest.fixture(scope="module")
def symmetric() -> tuple[Any, float, Any, Any]:
    """The example with its bending planes uncoupled, at its braking point."""
    model, speed = _load(**{"gear.bending_coupling": 0.0})
    point = model.operating_point(speed)
    adjusted = model.with_values(point.parameters)
    return adjusted, speed, point, adjusted.linearise(speed)


def _q(model: Any) -> dict[str, float]:
    values = {}
    for name, block in model.blocks.items():
        for key in block.parameter_specs():
            value = getattr(block, key)
            if value is not None:
                values[f"{name}.{key}"] = float(value)
    return values


def _hand_rhs(z: np.ndarray, q: dict[str, float], sign: float = 1.0) -> np.ndarray:
    """The degenerate truck by hand: states in :data:`FORE_AFT` order.

    Kinetic energy ``(M_x x'^2 + I_R theta'^2 + I_s (theta' + s_1')^2
    + I_s (theta' + s_3')^2)/2`` with ``M_x`` the strut's, the truck's and the four
    tires' mass; potential ``k_x x^2/2 + k_b (theta - kappa x)^2/2 + k_s (s_1^2 + s_3^2)/2``;
    dampers on ``x'``, ``theta' - kappa x'``, ``s_i'``.  Each axle's tire pair drags
    ``D_i = 2 mu F_z tanh(C_w s_i/(mu F_z))`` at the slip ``s_i = (V + x' - R_r Omega_i)/(V + x')``
    and turns its wheel by ``2 (R_g + F_z c/K_x) d_i``; each brake's torque
    ``T_i = n r_b N_i (mu_0 + mu' r_b (Omega_i - theta' - s_i'))`` acts on its stators
    (and through the rods on ``theta``) and against its wheel; ``m_a V' = -D_1 - D_2``,
    and the frame's deceleration loads ``x`` with ``M_x (D_1 + D_2)/m_a``.
    ``sign = -1`` reverses the end bending's coupling to the bending mode.
    """
    (speed, x, theta, s1, s3, x_rate, theta_rate, s1_rate, s3_rate, spin1, spin3) = z
    g = {k.partition(".")[2]: v for k, v in q.items() if k.startswith("gear.")}
    tire = {k.partition(".")[2]: v for k, v in q.items() if k.startswith("forward_tire.")}
    kappa = sign * g["pitch_per_deflection"]
    mass = g["strut_mass"] + g["truck_mass"] + 4.0 * tire["mass"]
    hub = speed + x_rate
    cap = tire["friction_limit"] * tire["vertical_load"]
    drags, torques, spins = [], [], []
    for spin, wind_rate, brake in ((spin1, s1_rate, "forward_brake"),
                                   (spin3, s3_rate, "aft_brake")):
        slip = (hub - tire["rolling_radius"] * spin) / hub
        drag = cap * np.tanh(tire["slip_stiffness"] * slip / cap)
        drags.append(2.0 * drag)
        spins.append(2.0 * drag * (tire["loaded_radius"] + tire["vertical_load"]
                                   * tire["pressure_centre_ratio"]
                                   / tire["fore_aft_stiffness"]))
        sliding = q[f"{brake}.friction_radius"] * (spin - theta_rate - wind_rate)
        torques.append(q[f"{brake}.friction_faces"] * q[f"{brake}.friction_radius"]
                       * q[f"{brake}.clamp_force"] * (q[f"{brake}.friction_coefficient"]
                                                      + q[f"{brake}.friction_slope"] * sliding))
    total = drags[0] + drags[1]
    bend = theta - kappa * x
    bend_rate = theta_rate - kappa * x_rate
    generalised = np.array([
        -g["fore_aft_stiffness"] * x + kappa * g["end_bending_stiffness"] * bend
        - g["fore_aft_damping"] * x_rate + kappa * g["end_bending_damping"] * bend_rate
        - total + mass * total / q["aircraft.mass"],
        -g["end_bending_stiffness"] * bend - g["end_bending_damping"] * bend_rate
        + torques[0] + torques[1],
        -g["take_out_stiffness"] * s1 - g["take_out_damping"] * s1_rate + torques[0],
        -g["take_out_stiffness"] * s3 - g["take_out_damping"] * s3_rate + torques[1]])
    i_s = g["stator_inertia"]
    matrix = np.array([[mass, 0, 0, 0], [0, g["end_inertia"] + 2 * i_s, i_s, i_s],
                       [0, i_s, i_s, 0], [0, i_s, 0, i_s]], dtype=complex)
    accelerations = np.linalg.solve(matrix, generalised)
    inertia = q["forward_wheel.tire_polar_inertia"] + q["forward_wheel.wheel_polar_inertia"]
    return np.array([-total / q["aircraft.mass"], x_rate, theta_rate, s1_rate, s3_rate,
                     *accelerations, (spins[0] - torques[0]) / inertia,
                     (spins[1] - torques[1]) / inertia])


def _jacobian(function: Any, z: np.ndarray) -> np.ndarray:
    step = 1e-30
    columns = []
    for k in range(z.size):
        dz = np.zeros(z.size, complex)
        dz[k] = 1j * step
        columns.append(function(z + dz).imag / step)
    return np.array(columns).T


def _matched(ours: np.ndarray, theirs: np.ndarray) -> float:
    """Largest relative distance from each root of ``ours`` to its nearest in ``theirs``."""
    return max(float(np.min(np.abs(theirs - r)) / abs(r)) for r in ours)


def test_lateral_motion_decouples_when_symmetric(symmetric: Any) -> None:
    """With no bending coupling the straight braking point is symmetric (y = phi = psi =
    0) and the fore-aft and lateral blocks of the Jacobian do not see each other."""
    _, _, point, system = symmetric
    states = dict(zip(point.state_names, point.states, strict=True))
    for name in ("gear.lateral", "gear.roll", "gear.yaw"):
        assert abs(states[name]) < 1e-14, name
    names = system.state_names
    fore = [names.index(n) for n in FORE_AFT]
    side = [k for k in range(len(names)) if k not in fore]
    matrix = system.matrix
    scale = np.max(np.abs(matrix), axis=1)
    assert np.max(np.abs(matrix[np.ix_(fore, side)]) / scale[fore, None]) < 1e-12
    assert np.max(np.abs(matrix[np.ix_(side, fore)]) / scale[side, None]) < 1e-12


def test_roots_equal_the_hand_reduction(symmetric: Any) -> None:
    """The blocks' fore-aft roots against the hand model's (module docstring), 1e-9."""
    model, _, point, system = symmetric
    names = system.state_names
    fore = [names.index(n) for n in FORE_AFT]
    q = _q(model)
    z = np.array([point.states[names.index(n)] for n in FORE_AFT], dtype=complex)
    hand = _jacobian(lambda v: _hand_rhs(v, q), z)
    ours = np.linalg.eigvals(system.matrix[np.ix_(fore, fore)])
    theirs = np.linalg.eigvals(hand)
    assert _matched(ours, theirs) < ROOT_TOLERANCE
    assert _matched(theirs, ours) < ROOT_TOLERANCE
    wrong = np.linalg.eigvals(_jacobian(lambda v: _hand_rhs(v, q, sign=-1.0), z))
    assert _matched(ours, wrong) > 1e3 * ROOT_TOLERANCE


def _three_dof(bogie: Any) -> tuple[Any, float]:
    """The 3-DOF model with one axle's values of the truck: its strut carries half the
    truck's fore-aft mass (with the end's rotary inertia seen through the slaved slope,
    ``I_R kappa^2``), stiffness and damping (one of two axles), the pitch coupling, one
    axle's stators, tire pair (lumped: ``C_w``, ``F_z``, ``K_x``, ``M_t`` doubled), wheel
    and lining, and half the aircraft."""
    from lgdyn.components import block_types
    from lgdyn.system.model import BlockModel, Operating

    q = _q(bogie)
    g = {k.partition(".")[2]: v for k, v in q.items() if k.startswith("gear.")}
    tire = {k.partition(".")[2]: v for k, v in q.items() if k.startswith("forward_tire.")}
    types = block_types()
    blocks = {
        "aircraft": types["forward_motion"](mass=q["aircraft.mass"] / 2.0),
        "strut": types["brake_strut"](
            mass=(g["strut_mass"] + g["truck_mass"]
                  + g["end_inertia"] * g["pitch_per_deflection"] ** 2) / 2.0,
            bending_stiffness=g["fore_aft_stiffness"] / 2.0,
            bending_damping=g["fore_aft_damping"] / 2.0,
            pitch_per_deflection=g["pitch_per_deflection"],
            stator_inertia=g["stator_inertia"], take_out_stiffness=g["take_out_stiffness"],
            take_out_damping=g["take_out_damping"]),
        "wheel": types["wheel"](tire_polar_inertia=q["forward_wheel.tire_polar_inertia"],
                                wheel_polar_inertia=q["forward_wheel.wheel_polar_inertia"]),
        "tire": types["longitudinal_tire"](
            rolling_radius=tire["rolling_radius"], loaded_radius=tire["loaded_radius"],
            slip_stiffness=2 * tire["slip_stiffness"], mass=2 * tire["mass"],
            vertical_load=2 * tire["vertical_load"],
            pressure_centre_ratio=tire["pressure_centre_ratio"],
            fore_aft_stiffness=2 * tire["fore_aft_stiffness"],
            friction_limit=tire["friction_limit"]),
        "brake": types["brake_lining"](**{k: q[f"forward_brake.{k}"] for k in (
            "clamp_force", "friction_faces", "friction_radius", "friction_coefficient",
            "friction_slope")}),
    }
    connections = (("strut.contact", "tire.contact"), ("strut.stator", "brake.stator"),
                   ("strut.contact", "brake.axle"), ("tire.spin_moment", "wheel.spin_moment"),
                   ("brake.rotor_moment", "wheel.spin_moment"),
                   ("aircraft.acceleration", "strut.frame_acceleration"))
    model = BlockModel(blocks=blocks, connections=connections,
                       operating=Operating(adjust=("brake.clamp_force",),
                                           targets={"tire.slip_ratio": 0.04}))
    return model, 0.0


def test_stiff_end_bending_tends_to_the_three_dof_blocks(symmetric: Any) -> None:
    """``k_b`` 1e3 and 1e4 times the example's: the truck's chatter (fore-aft) and in-phase
    squeal roots approach the 3-DOF blocks' chatter and squeal, the gap shrinking about
    tenfold per tenfold ``k_b`` (an O(1/k_b) limit, the end bending's own mode leaving)."""
    model, speed, _, _ = symmetric
    # The aircraft made 1e6 times heavier in both: the frame's deceleration, which loads the
    # 3-DOF strut's modal mass (here including I_R kappa^2, not a mass that translates) and
    # the truck's translating masses differently, leaves the comparison.
    model = model.with_values({"aircraft.mass": 1e6 * float(model.value("aircraft.mass"))})
    three, _ = _three_dof(model)
    point = three.operating_point(speed)
    reference = three.with_values(point.parameters).linearise(speed)
    values = np.linalg.eigvals(reference.matrix)
    oscillatory = sorted((v for v in values if v.imag > 0), key=lambda v: v.imag)
    chatter, squeal = oscillatory[0], oscillatory[-1]
    gaps = []
    for factor in (1e3, 1e4):
        stiff = model.with_values({"gear.end_bending_stiffness": factor * float(
            model.value("gear.end_bending_stiffness"))})
        stiff_point = stiff.operating_point(speed)
        adjusted = stiff.with_values(stiff_point.parameters)
        modes = bogie_modes(adjusted.linearise(speed), adjusted)
        fore = next(m for m in modes if m.name == "fore-aft").eigenvalue
        phase = next(m for m in modes if m.name == "squeal in phase").eigenvalue
        gaps.append((abs(fore - chatter) / abs(chatter), abs(phase - squeal) / abs(squeal)))
    (chatter_1, squeal_1), (chatter_2, squeal_2) = gaps
    assert chatter_2 < 1e-4 and squeal_2 < 1e-4, gaps
    assert chatter_2 < 0.2 * chatter_1 and squeal_2 < 0.2 * squeal_1, gaps


def _tire_inputs(**values: float) -> Any:
    base = {"contact_vx": 50.0, "contact_vy": 0.0, "contact_yaw": 0.0, "contact_yaw_rate": 0.0,
            "contact_camber": 0.0, "contact_camber_rate": 0.0, "spin_rate": 50.0 / 0.59}
    base.update(values)
    return record(tuple(base), tuple(np.asarray(v, dtype=complex) for v in base.values()))


def _tire_parameters(model: Any) -> Any:
    values = model.blocks["forward_tire"].parameter_values()
    return record(tuple(values), tuple(values.values()))


def test_tire_pair_closed_forms(symmetric: Any) -> None:
    """Rolling free at 50 m/s: ``dF_y/dv_y = -2/(C V)`` (the sideslip ``-v_y/V`` over the
    coefficient of yaw, two tires), ``dM_x/dgamma = -K_z t^2/2 + 2 F_z R_g`` (the vertical
    springs' and the loads' lever), ``dM_z/dpsi' = -C_w t^2/(2V)`` (the tread), exact by
    the complex step to 1e-12."""
    model = symmetric[0]
    p = _tire_parameters(model)
    q = {k: float(getattr(p, k)) for k in ("yaw_coefficient", "vertical_stiffness",
                                            "tire_spacing", "vertical_load", "loaded_radius",
                                            "slip_stiffness")}
    h = 1e-30

    def derivative(name: str, index: int) -> float:
        out = moreland_braking_outputs(0.0, None, _tire_inputs(**{name: 1j * h}), p)
        return float(np.imag(out[index]) / h)

    assert derivative("contact_vy", 1) == pytest.approx(-2.0 / (q["yaw_coefficient"] * 50.0),
                                                        rel=1e-12)
    assert derivative("contact_camber", 3) == pytest.approx(
        -q["vertical_stiffness"] * q["tire_spacing"] ** 2 / 2
        + 2 * q["vertical_load"] * q["loaded_radius"], rel=1e-12)
    assert derivative("contact_yaw_rate", 4) == pytest.approx(
        -q["slip_stiffness"] * q["tire_spacing"] ** 2 / (2 * 50.0), rel=1e-12)


def test_example_bands(symmetric: Any) -> None:
    """The example's fore-aft chatter lies in seed 000's 5-15 Hz and its squeal in
    150-500 Hz; every mode decays at the example's lining slope."""
    model, speed = _load()
    point = model.operating_point(speed)
    adjusted = model.with_values(point.parameters)
    modes = bogie_modes(adjusted.linearise(speed), adjusted)
    chatter = next(m for m in modes if m.name == "fore-aft")
    assert 5.0 < chatter.frequency_hz < 15.0
    squeal = least_stable(modes, SQUEAL_BAND)
    assert 150.0 < squeal.frequency_hz < 500.0
    assert least_stable(modes, CHATTER_BAND).eigenvalue.real < 0.0


def test_eig_names_the_truck_modes(symmetric: Any) -> None:
    """``lgdyn eig``'s names (:func:`lgdyn.analysis.bogie.name_modes`): every oscillatory
    root named, the real ones not, and the fore-aft chatter and both squeals present."""
    from lgdyn.analysis.bogie import name_modes

    model, speed, _, system = symmetric
    values = [complex(v) for v in np.linalg.eigvals(system.matrix) if v.imag >= 0.0]
    names = name_modes(model, speed, values)
    for value, name in zip(values, names, strict=True):
        assert (name is None) == (value.imag == 0.0), (value, name)
    assert {"fore-aft", "squeal in phase", "squeal anti-phase"} <= set(names)


def test_the_fig_11_helpers_halve_the_dampers_and_add_the_pulse() -> None:
    """``halved_damping`` halves the five structural dampers and keeps the take-out
    damping; ``with_torque_pulse`` changes, inside the pulse only, the wheel's spin
    acceleration by ``-M / (I_pt + I_w)`` (the rotor's share) and nothing else, evaluated
    at one state by the NumPy evaluator (exact: the pulse is additive)."""
    from lgdyn.analysis.bogie import STRUCTURAL_DAMPERS, halved_damping, with_torque_pulse
    from lgdyn.system.evaluation import Evaluator

    model, _, _ = parse_general(tomllib.loads(EXAMPLE.read_text()))
    halved = halved_damping(model, -0.007)
    for name in STRUCTURAL_DAMPERS:
        assert float(halved.value(f"gear.{name}")) == 0.5 * float(model.value(f"gear.{name}"))
    assert float(halved.value("gear.take_out_damping")) == float(
        model.value("gear.take_out_damping"))
    assert float(halved.value("aft_brake.friction_slope")) == -0.007
    moment, start, duration = 3000.0, 0.5, 0.02
    evaluator = Evaluator(with_torque_pulse(model, moment, start, duration).diagram())
    names = evaluator.state_names
    rng = np.random.default_rng(3)
    x = rng.normal(scale=1e-3, size=len(names))
    x[names.index("aircraft.speed")] = 20.0
    for wheel in ("forward_wheel", "aft_wheel"):
        x[names.index(f"{wheel}.spin_rate")] = 20.0 / 0.59
    inside = np.asarray(evaluator.evaluate(start + 0.5 * duration, x).derivatives)
    outside = np.asarray(evaluator.evaluate(start + 2.0 * duration, x).derivatives)
    change = inside - outside
    inertia = float(model.value("forward_wheel.tire_polar_inertia")) + float(
        model.value("forward_wheel.wheel_polar_inertia"))
    for wheel in ("forward_wheel", "aft_wheel"):
        k = names.index(f"{wheel}.spin_rate")
        assert change[k] == pytest.approx(-moment / inertia, rel=1e-12)
    moved = {names[k] for k in np.flatnonzero(np.abs(change) > 0.0)}
    assert {"forward_wheel.spin_rate", "aft_wheel.spin_rate"} <= moved
    assert all(n.startswith(("gear.", "forward_wheel.", "aft_wheel.")) for n in moved)

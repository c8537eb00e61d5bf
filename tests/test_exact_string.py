"""The exact string (seed 003, section 3.4e): closed form, realisations, exact roots."""

from __future__ import annotations

import dataclasses
import itertools
import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import expm

from lgdyn.analysis.critical_speed import critical_speeds
from lgdyn.analysis.delay import delay_study
from lgdyn.analysis.eigen import eigen_analysis
from lgdyn.analysis.exact import refine_roots, residual
from lgdyn.analysis.spectrum import spectrum
from lgdyn.cli.main import main
from lgdyn.components.tires import ExactString, Relaxation, string_transfer
from lgdyn.components.tires.conversion import string_stiffnesses
from lgdyn.core.errors import ParameterError
from lgdyn.io import load_config
from lgdyn.simulation import simulate
from lgdyn.system import GearModel
from lgdyn.system.transfer import port_transfer, tire_ports

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
C_B, L, H, V = 4e5, 0.25, 0.1, 60.0


def string(**values: object) -> ExactString:
    base: dict[str, object] = {"foundation_stiffness": C_B, "relaxation_length": L,
                               "half_contact_length": H}
    return ExactString(**{**base, **values})  # type: ignore[arg-type]


def model(**values: object) -> GearModel:
    base = load_config(EXAMPLES / "string_exact.toml").model
    return dataclasses.replace(base, tire=string(**values))


def shimmy(roots: np.ndarray) -> complex:
    """The root of largest real part with a positive imaginary part."""
    upper = roots[roots.imag > 1.0]
    return complex(upper[np.argmax(upper.real)])


def test_closed_form_matches_quadrature_of_the_contact_line() -> None:
    # The module docstring's v(x) and eqs 3.5-3.6 integrated by adaptive quadrature
    # (scipy quad, absolute 1e-13): agreement to 1e-10 of the entry.
    for s in (3.0 + 40.0j, -50.0 + 900.0j, 200.0 + 0.0j):
        exact = string_transfer(V, np.array([s]), C_B, L, H)[0]
        for column, (y_c, psi) in enumerate(((1.0, 0.0), (0.0, 1.0))):
            lead = (V * psi - s * y_c - s * H * psi) / (s + V / L)
            trace = y_c + H * psi + lead

            def v(x: float, trace: complex = trace, y_c: float = y_c, s: complex = s,
                  psi: float = psi) -> complex:
                return complex(trace * np.exp(-s * (H - x) / V) - y_c - x * psi)

            def integral(f: object) -> complex:
                re = quad(lambda x: f(x).real, -H, H, epsabs=1e-13)[0]  # type: ignore[operator]
                im = quad(lambda x: f(x).imag, -H, H, epsabs=1e-13)[0]  # type: ignore[operator]
                return complex(re, im)

            trail = v(-H)
            force = C_B * (integral(v) + L * (lead + trail))
            moment = C_B * (integral(lambda x: x * v(x)) + L * (H + L) * (lead - trail))
            assert abs(exact[0, column] - force) <= 1e-10 * abs(force)
            assert abs(exact[1, column] - moment) <= 1e-10 * abs(moment)


def test_steady_limit_is_the_strings_cornering_and_aligning_stiffness() -> None:
    steady = string_transfer(V, np.array([0j]), C_B, L, H)[0]
    stiff = string_stiffnesses(C_B, L, H)
    np.testing.assert_allclose(steady.real, [[0.0, stiff["cornering_stiffness"]],
                                             [0.0, -stiff["aligning_stiffness"]]],
                               rtol=1e-13, atol=1e-9)
    # Across the series radius of phi_1, phi_2 the closed form is continuous.
    near = string_transfer(V, np.array([0.2499 * V / (2 * H), 0.2501 * V / (2 * H)]) + 0j,
                           C_B, L, H)
    assert np.abs(near[0] - near[1]).max() < 1e-3 * np.abs(near[0]).max()


def test_short_contact_line_tends_to_the_relaxation_tire() -> None:
    # As h -> 0 the string is the first-order relaxation tire with sigma = L and
    # C_Falpha = 2 c_B L^2 (C_Malpha = O(h)): the gap falls like h.
    s = np.array([5.0 + 300.0j, 1.0 + 30.0j])
    gaps = []
    for h in (1e-3, 1e-4):
        stiff = string_stiffnesses(C_B, L, h)
        relax = Relaxation(cornering_stiffness=stiff["cornering_stiffness"],
                           aligning_stiffness=stiff["aligning_stiffness"],
                           relaxation_length=L, half_contact_length=h)
        exact = string_transfer(V, s, C_B, L, h)
        gaps.append(np.abs(exact - port_transfer(tire_ports(relax, V), s))[..., 0, :].max()
                    / np.abs(exact[..., 0, :]).max())
    assert gaps[1] < 0.2 * gaps[0]


def test_pade_memory_converges_spectrally_and_grid_memory_at_first_order() -> None:
    # Reduced frequencies 2 h omega / V up to 2.1 (1 to 100 Hz at 60 m/s).
    s = 2j * np.pi * np.array([1.0, 10.0, 50.0, 100.0])
    exact = string_transfer(V, s, C_B, L, H)

    def error(tire: ExactString) -> float:
        realised = port_transfer(tire_ports(tire, V), s)
        return float(np.abs(realised - exact).max() / np.abs(exact).max())

    pade = [error(string(pade_order=n)) for n in (2, 4, 6, 8)]
    # O(z^(2n+1)): at least 500x per two orders, to rounding (1e-13) at n = 8.
    assert all(b < 2e-3 * a for a, b in itertools.pairwise(pade))
    assert pade[-1] < 1e-13
    grid = [error(string(memory="grid", grid_points=n)) for n in (100, 1000)]
    order = np.log10(grid[0] / grid[1])
    assert 0.9 < order < 1.1


def test_exact_roots_solve_the_characteristic_equation_and_realisations_converge() -> None:
    gear = model()
    result = eigen_analysis(gear, V)
    assert result.exact and result.root_errors is not None
    assert result.root_errors.max() < 1e-10
    assert residual(gear, V, result.eigenvalues).max() < 1e-12
    target = shimmy(result.eigenvalues)
    # Pade realisations converge to it spectrally ...
    pade = [abs(shimmy(spectrum(model(pade_order=n).linearise(V))) - target) / abs(target)
            for n in (1, 2, 3, 4, 6)]
    assert all(b < 0.025 * a for a, b in itertools.pairwise(pade))  # >= 40x per order
    assert pade[-1] < 1e-12
    # ... and the upwind contact line at first order, to the same root.
    grid = [abs(shimmy(spectrum(model(memory="grid", grid_points=n).linearise(V))) - target)
            for n in (100, 400)]
    assert 1.8 < np.log2(grid[0] / grid[1]) < 2.2  # a factor 4 in N: order 1
    # The refined roots do not depend on the realisation that seeded them.
    seeded = eigen_analysis(model(memory="grid", grid_points=300), V)
    assert abs(shimmy(seeded.eigenvalues) - target) < 1e-11 * abs(target)


def test_exact_critical_speeds_agree_with_a_fine_realisation() -> None:
    exact = critical_speeds(model(), 20.0, 250.0)
    assert exact.exact and len(exact.crossings) == 2
    fine = critical_speeds(model(pade_order=14), 20.0, 250.0, realisation_only=True)
    assert not fine.exact
    for a, b in zip(exact.crossings, fine.crossings, strict=True):
        assert a.direction == b.direction
        assert abs(a.speed - b.speed) < 1e-7 * a.speed


def test_time_history_converges_with_the_memory_resolution() -> None:
    # A yaw-rate kick from rest: the trace is continuous, its slope jumps, so
    # the Pade memory converges algebraically, not spectrally.  The model is linear, so
    # each realisation's history is exp(A t) x0, stepped exactly by expm(A dt); the
    # compiled time domain is checked against that once (each memory order would be its
    # own compiled kernel, tens of seconds each on a fresh machine).
    times = np.linspace(0.0, 0.2, 401)

    def exact(**values: object) -> np.ndarray:
        system = model(**values).linearise(V)
        assert system.constraint_count == 0
        state = np.zeros(len(system.state_names))
        state[list(system.state_names).index("gear.yaw_rate")] = 0.5
        step = expm(system.matrix * (times[1] - times[0]))
        trace = [state[0]]
        for _ in times[1:]:
            state = step @ state
            trace.append(state[0])
        return np.asarray(trace)

    # The compiled kernel (order 6) follows its realisation's exact history: tolerances
    # 1e-11 keep the integrator's error well below the memory differences measured below.
    run = simulate(model(pade_order=6), V, 0.2, {"gear.yaw_rate": 0.5}, samples=401,
                   rtol=1e-11, atol=1e-14)
    assert run.status[()] == "ok"
    assert run.state_names[0] == model(pade_order=6).linearise(V).state_names[0]
    compiled = np.asarray(run.states[..., 0])
    reference = exact(pade_order=10)  # itself 2.9e-8 from order 16, measured
    scale = np.abs(reference).max()
    assert np.abs(compiled - exact(pade_order=6)).max() / scale < 1e-8  # measured 1.6e-10
    pade = [np.abs(exact(pade_order=n) - reference).max() / scale for n in (2, 4, 6)]
    assert all(b < 0.3 * a for a, b in itertools.pairwise(pade))
    assert pade[-1] < 1e-6  # measured 2.6e-3, 5.0e-6, 6.7e-7
    # The upwind contact line converges to the same history at first order.
    grid = [np.abs(exact(memory="grid", grid_points=n) - reference).max() / scale
            for n in (50, 100)]
    assert 0.9 < np.log2(grid[0] / grid[1]) < 1.1  # measured 1.3e-2, 6.7e-3


def test_schlippe_exact_delay_option_gives_the_delay_studys_exact_roots() -> None:
    config = load_config(EXAMPLES / "schlippe_nlg.toml")
    speed = float(config.speed)  # type: ignore[arg-type]
    exact_model = dataclasses.replace(config.model,
                                      tire=dataclasses.replace(config.model.tire, delay="exact"))
    result = eigen_analysis(exact_model, speed)
    assert result.exact
    study = delay_study(config.model, speed, [2])
    top = shimmy(result.eigenvalues)
    assert np.min(np.abs(study.exact - top)) < 1e-10 * abs(top)


def test_cli_eig_on_the_string_reports_exact_roots(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eig", str(EXAMPLES / "string_exact.toml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["exact"] is True and max(out["root_errors"]) < 1e-10
    roots = np.array([complex(*pair) for pair in out["eigenvalues"]])
    again = refine_roots(model(), V, roots).roots
    np.testing.assert_allclose(np.sort_complex(again), np.sort_complex(roots), rtol=1e-12)


@pytest.mark.parametrize(("key", "value"), [("pade_order", 0.0), ("pade_order", 2.5),
                                            ("grid_points", 1e6), ("half_contact_length", 0.0),
                                            ("relaxation_length", -1.0)])
def test_bad_string_parameters_name_the_key(key: str, value: float) -> None:
    with pytest.raises(ParameterError, match=key):
        string(**{key: value})


def test_argument_principle_counts_the_growing_roots() -> None:
    # Against the eigenvalues of a plain state-space gear (Somieski undamped at 50 m/s:
    # one growing pair), then on the exact string inside and outside its unstable band.
    from lgdyn.analysis.exact import growing_root_count

    plain = load_config(EXAMPLES / "somieski_nlg.toml").model.with_values(
        {"gear.torsional_damping": 0.0})
    roots = spectrum(plain.linearise(50.0))
    assert growing_root_count(plain, 50.0, 1e5) == int(np.sum(roots.real > 0)) == 2
    for speed, growing in ((60.0, 0), (100.0, 2)):
        result = eigen_analysis(model(), speed)
        assert result.missed_growing_roots == 0
        assert int(np.sum(result.eigenvalues.real > 0)) == growing
        assert result.stable == (growing == 0)

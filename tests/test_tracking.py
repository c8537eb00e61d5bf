"""The speed search against dense independent scans: no crossing missed, none invented.

The reference is a dense geometric scan (tens of thousands of speeds, one
batched eigen-solve) that counts the roots with a positive growth rate at
each speed: a criterion independent of the search's neutral tolerances,
which agrees with them on these gears, none of which has a root resting on
the axis.  Each change of that count between two neighbours
must be matched by the search's crossings in that cell (net direction times
multiplicity), and each crossing must change the count across it.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from lgdyn import GearModel, Torsion
from lgdyn.analysis import critical_speed as critical_speed_module
from lgdyn.analysis.compare import compare_theories, theory_tires
from lgdyn.analysis.critical_speed import CriticalSpeeds, critical_speeds
from lgdyn.analysis.spectrum import spectrum
from lgdyn.analysis.tracking import RootSet, track
from lgdyn.io.config import load_config
from tests.conftest import somieski

START, STOP = 0.5, 400.0


def growing(model: GearModel, speeds: np.ndarray) -> np.ndarray:
    """Roots with a positive growth rate at each speed (the reference)."""
    return np.sum(spectrum(model.linearise(speeds)).real > 0.0, axis=-1)


def check_against_dense(model: GearModel, result: CriticalSpeeds, points: int) -> None:
    speeds = np.geomspace(result.start, result.stop, points)
    counts = growing(model, speeds)
    reference = {int(i): int(counts[i + 1] - counts[i]) for i in np.flatnonzero(np.diff(counts))}
    found: dict[int, int] = {}
    for c in result.crossings:
        cell = int(np.clip(np.searchsorted(speeds, c.speed) - 1, 0, points - 2))
        step = c.multiplicity * (1 if c.direction == "destabilising" else -1)
        found[cell] = found.get(cell, 0) + step
        # none invented: the count changes across each crossing, by its multiplicity
        either = growing(model, np.array([c.speed * (1 - 1e-7), c.speed * (1 + 1e-7)]))
        assert either[1] - either[0] == step, (c, either)
    found = {k: v for k, v in found.items() if v}
    assert found == reference, (found, reference, [c.speed for c in result.crossings])
    assert (counts[0] == 0) == (result.status_at_start != "unstable")
    assert (counts[-1] == 0) == (result.status_at_stop != "unstable")


def schlippe(scale: float = 1.0, damping: float = 50.0) -> GearModel:
    """The Schlippe example, time-scaled: stiffnesses x k^2, damping x k, roots at k V are
    k times those at V, so a band moves from V to k V."""
    model = load_config("examples/schlippe_nlg.toml").model
    return model.with_values({
        "gear.torsional_stiffness": 1e5 * scale**2, "gear.torsional_damping": damping * scale,
        "tire.lateral_stiffness": 6e5 * scale**2, "tire.torsional_stiffness": 1.8e4 * scale**2})


def test_schlippe_bands_the_coarse_scan_missed() -> None:
    # Issue 8: the 41-point scan said "stable throughout" over 1-1000 m/s.
    model = schlippe()
    result = critical_speeds(model, 1.0, 1000.0)
    speeds = [c.speed for c in result.crossings]
    assert speeds == pytest.approx([1.07436, 1.48808, 6.63516, 7.44699], rel=1e-5)
    assert [c.direction for c in result.crossings] == ["destabilising", "stabilising"] * 2
    assert result.status_at_start == "stable" and result.status_at_stop == "stable"
    check_against_dense(model, result, 100_000)


def test_time_scaling_moves_the_bands() -> None:
    # Independent check of the construction used below: k times the stiffnesses' root
    # and the damping, k times the speed, k times every root.
    a = np.sort_complex(spectrum(schlippe().linearise(7.0)))
    b = np.sort_complex(spectrum(schlippe(3.0).linearise(21.0)))
    assert b == pytest.approx(3.0 * a, rel=1e-12)


# Damping just below the value at which a band closes (found by bisection on a dense
# scan): the band's width goes as the square root of the distance.
LOW_BAND_CLOSES = 51.24770626996467
HIGH_BAND_CLOSES = 51.10979830456693


@pytest.mark.parametrize(("scale", "damping", "band"), [
    (0.4, LOW_BAND_CLOSES - 1e-3, (0.50847, 0.51315)),     # 0.0012 % of the range, at 0.5
    (56.0, HIGH_BAND_CLOSES - 1e-4, (393.073, 393.504)),   # 0.11 % of the range, near 400
])
def test_narrow_bands_at_both_ends(scale: float, damping: float,
                                   band: tuple[float, float]) -> None:
    model = schlippe(scale, damping)
    result = critical_speeds(model, START, STOP)
    inside = [c.speed for c in result.crossings if band[0] * 0.999 < c.speed < band[1] * 1.001]
    assert inside == pytest.approx(list(band), rel=1e-4)
    assert (band[1] - band[0]) / (STOP - START) < 0.01
    check_against_dense(model, result, 120_000)


def random_gear(seed: int) -> GearModel:
    """A torsion gear on one of the state-space theories of :mod:`lgdyn.analysis.compare`."""
    rng = np.random.default_rng(seed)
    names = ["slip", "de_carbon", "relaxation", "pacejka_ii", "modified_moreland",
             "improved_moreland", "curvature", "kalker", "schlippe", "pacejka_i"]
    name = names[seed % len(names)]
    tire = theory_tires(10 ** rng.uniform(5.0, 6.0), rng.uniform(0.1, 0.5),
                        rng.uniform(0.03, 0.15), [name])[name]
    if name == "pacejka_i":
        tire = dataclasses.replace(tire, delay="pade", delay_order=4.0)
    gear = Torsion(yaw_inertia=10 ** rng.uniform(-0.5, 0.5),
                   torsional_stiffness=10 ** rng.uniform(3.0, 5.5),
                   torsional_damping=rng.uniform(0.0, 60.0), caster=rng.uniform(0.02, 0.3))
    return GearModel(gear=gear, tire=tire)


@pytest.mark.parametrize("seed", range(16))
def test_random_gears_against_a_dense_scan(seed: int) -> None:
    model = random_gear(seed)
    result = critical_speeds(model, START, STOP)
    check_against_dense(model, result, 40_000)


def random_swivel(seed: int) -> GearModel:
    """Sperling's swivel (lateral and yaw freedom) on a random theory, the rigid wheel too."""
    from lgdyn import Swivel

    rng = np.random.default_rng(1000 + seed)
    names = ["rigid", "relaxation", "schlippe", "modified_moreland", "curvature_rigid", "slip"]
    name = names[seed % len(names)]
    tire = theory_tires(10 ** rng.uniform(5.0, 6.0), rng.uniform(0.1, 0.5),
                        rng.uniform(0.03, 0.15), [name])[name]
    gear = Swivel(mass=10 ** rng.uniform(1.0, 2.5), radius_of_gyration=rng.uniform(0.05, 0.3),
                  cg_offset=rng.uniform(-0.1, 0.3), caster=rng.uniform(0.02, 0.4),
                  lateral_stiffness=10 ** rng.uniform(4.0, 6.0),
                  yaw_stiffness=10 ** rng.uniform(2.0, 4.5),
                  lateral_damping=rng.uniform(0.0, 500.0), yaw_damping=rng.uniform(0.0, 30.0))
    return GearModel(gear=gear, tire=tire)


@pytest.mark.parametrize("seed", range(6))
def test_random_swivels_against_a_dense_scan(seed: int) -> None:
    model = random_swivel(seed)
    check_against_dense(model, critical_speeds(model, START, STOP), 40_000)


def test_every_example_against_a_dense_scan() -> None:
    for name in ("somieski_nlg", "pacejka_i_nlg", "tire_data_nlg", "main_gear", "sperling_swivel",
                 "dual_wheel_barrier", "dual_wheel_fuselage", "string_nlg"):
        model = load_config(f"examples/{name}.toml").model
        check_against_dense(model, critical_speeds(model, START, STOP), 40_000)


def test_crossing_at_the_end_of_the_range() -> None:
    # Issue 8's surviving mutation: skipping the last interval lost this crossing.
    result = critical_speeds(somieski(torsional_damping=0.0), 1.0, 15.5)
    assert [c.speed for c in result.crossings] == pytest.approx([15.2593], rel=1e-5)


def test_compare_finds_the_pade_band_and_starts_stable() -> None:
    # Issue 8: the Pade tire's band at 2.665-3.035 m/s was missed.
    config = load_config("examples/string_nlg.toml")
    result = compare_theories(config.model.gear, 4e5, 0.25, 0.1, 2.0, 100.0, ["schlippe"])
    pade = result.results[0]
    assert [c.speed for c in pade.crossings] == pytest.approx(
        [2.6651, 3.0347, 6.1561, 7.4707, 82.529], rel=1e-4)
    assert pade.status_at_start == "stable"
    assert result.to_dict()["theories"][0]["status_at_start"] == "stable"


def test_exact_delay_band_by_the_exact_roots() -> None:
    # The same tire with the exact delay: its band lies at 2.839-3.146 m/s.
    config = load_config("examples/string_nlg.toml")
    tire = dataclasses.replace(theory_tires(4e5, 0.25, 0.1, ["schlippe"])["schlippe"],
                               delay="exact")
    model = GearModel(gear=config.model.gear, tire=tire)
    result = critical_speeds(model, 2.0, 8.0)
    assert result.exact
    assert [c.speed for c in result.crossings] == pytest.approx(
        [2.83937, 3.14575, 6.15637, 7.47077], rel=1e-5)
    assert result.missed_growing_roots == (0, 0)
    assert result.unresolved_speeds == ()


def test_each_speed_is_solved_once(monkeypatch: pytest.MonkeyPatch) -> None:
    solved: list[float] = []
    plain = critical_speed_module.eigen_solver

    def counting(model: GearModel):  # type: ignore[no-untyped-def]
        solve = plain(model)

        def wrapped(speeds, seeds):  # type: ignore[no-untyped-def]
            solved.extend(float(v) for v in speeds)
            return solve(speeds, seeds)

        return wrapped

    monkeypatch.setattr(critical_speed_module, "eigen_solver", counting)
    result = critical_speeds(schlippe(), 1.0, 1000.0)
    assert len(solved) == len(set(solved)) == result.eigen_solves
    # The grid (5 % steps over three decades) and, per crossing, Brent's iterations.
    assert result.eigen_solves < 200


def test_resolution_is_the_shared_option() -> None:
    coarse = critical_speeds(somieski(), 1.0, 100.0, resolution=0.5)
    fine = critical_speeds(somieski(), 1.0, 100.0, resolution=0.01)
    assert fine.scan_speeds.size > coarse.scan_speeds.size
    assert np.diff(np.log(fine.scan_speeds)).max() <= np.log1p(0.01) * (1 + 1e-9)
    assert [c.speed for c in fine.crossings] == pytest.approx(
        [c.speed for c in coarse.crossings], rel=1e-8)
    assert fine.to_dict()["resolution"] == 0.01


def test_tracker_finds_a_band_narrower_than_a_grid_step() -> None:
    # A synthetic pair whose real part bends through zero and back, 0.005 - 2 u^2 with
    # u = ln(p / 7.3): a band 10 % wide in p, on a grid whose steps are 41 % (resolution
    # 0.5).  The curvature seen at the samples around it must make the control split.
    centre = 7.3

    def solve(parameters, seeds):  # type: ignore[no-untyped-def]
        u = np.log(parameters / centre)
        real = 0.005 - 2.0 * u * u
        roots = real[:, None] + np.array([1j, -1j]) * 300.0
        return [RootSet(r, np.full(2, 1e-12)) for r in roots]

    result = track(solve, lambda v, t: (v.real, t, np.abs(v)), 1.0, 100.0, resolution=0.5)
    half = np.sqrt(0.0025)
    assert [e.parameter for e in result.events] == pytest.approx(
        [centre * np.exp(-half), centre * np.exp(half)], rel=1e-8)
    assert [(e.direction, e.multiplicity) for e in result.events] == [(1, 2), (-1, 2)]
    assert np.diff(np.log(result.parameters[:3])).max() > 2 * half  # coarser than the band


@pytest.mark.parametrize("seed", [0, 2, 3])
def test_critical_damping_against_a_dense_scan_of_the_damper(seed: int) -> None:
    from lgdyn.analysis.critical_damping import critical_damping
    from lgdyn.core import modal

    model = random_gear(seed)
    speed = 40.0
    point = critical_damping(model, "gear.torsional_damping", np.array([speed])).points[0]
    grid = np.concatenate([[0.0], np.geomspace(1e-6, 1e9, 20_000)])
    roots = spectrum(model.with_values({"gear.torsional_damping": grid}).linearise(speed))
    meets = modal.damping_ratio(roots).min(axis=-1) >= modal.decay_criterion_damping_ratio()
    if not meets.any():
        assert point.status == "unreachable"
    elif meets[0]:
        assert point.status == "not_needed"
    else:
        first = int(np.argmax(meets))
        assert point.status == "found"
        assert grid[first - 1] <= point.critical_value <= grid[first]


def test_root_locus_columns_are_branches() -> None:
    from lgdyn.analysis.root_locus import root_locus

    speeds = np.geomspace(1.0, 1000.0, 3000)
    locus = root_locus(schlippe(), speeds).eigenvalues
    step = np.abs(np.diff(locus, axis=0))
    gap = np.abs(locus[:-1, :, None] - locus[:-1, None, :])
    gap[:, np.arange(gap.shape[1]), np.arange(gap.shape[1])] = np.inf
    # Each column moves less than to a neighbour, except across a meeting of two real
    # roots (an exceptional point, where they become a pair and the gap closes).
    same_kind = (locus[:-1].imag == 0.0) == (locus[1:].imag == 0.0)
    assert np.all((step < 0.5 * gap.min(axis=-1))[same_kind])
    assert same_kind.mean() > 0.99
    # The crossing branch is one column whose real part changes sign at the bands' ends.
    signs = np.diff(np.sign(locus.real), axis=0) != 0
    crossing = [float(speeds[i]) for i in np.flatnonzero(signs.any(axis=1))]
    assert crossing == pytest.approx([1.0743, 1.4880, 6.6345, 7.4446], rel=2e-3)
    shuffled = root_locus(schlippe(), speeds[::-1]).eigenvalues
    assert np.array_equal(shuffled[::-1], locus)

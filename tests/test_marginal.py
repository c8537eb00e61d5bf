"""Neutral tolerances, and marginal gears: neither stable nor unstable."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from lgdyn import eigen_analysis
from lgdyn.analysis.critical_speed import critical_speeds
from lgdyn.analysis.spectrum import (
    STATUS_CODES,
    balance_scaling,
    classify,
    spectrum_with_tolerance,
    tolerances_from_vectors,
)
from lgdyn.analysis.stability_map import stability_map
from lgdyn.analysis.sweep import Sweep
from lgdyn.analysis.tracking import RootSet, track
from lgdyn.system import GearModel
from tests.conftest import somieski

#: Issue 8's free castor: no spring, no damper, no tire forces.
FREE = {"gear.torsional_stiffness": 0.0, "gear.torsional_damping": 0.0,
        "tire.cornering_stiffness": 0.0, "tire.aligning_stiffness": 0.0,
        "tire.tread_width_moment": 0.0}


def free_castor() -> GearModel:
    return somieski().with_values(FREE)


def test_double_zero_root_is_marginal_with_its_mode_named() -> None:
    result = eigen_analysis(free_castor(), 80.0)
    assert result.status == "marginal"
    assert not result.stable
    [mode] = result.neutral_modes
    assert (mode.eigenvalue, mode.multiplicity, mode.states) == (0j, 2, ("gear.yaw",))
    data = result.to_dict()
    assert data["status"] == "marginal" and data["stable"] is False
    assert data["neutral_modes"][0]["states"] == ["gear.yaw"]
    assert data["neutral_modes"][0]["multiplicity"] == 2


def test_rotated_double_zero_is_still_marginal() -> None:
    # An orthogonal similarity makes rounding split the Jordan block into +-1e-7 i:
    # the tolerance (sqrt(n eps) ||B||, the error of a double root) must cover it.
    system = free_castor().linearise(80.0)
    q, _ = np.linalg.qr(np.random.default_rng(3).normal(size=(3, 3)))
    rotated = dataclasses.replace(system, matrix=q @ system.matrix @ q.T)
    values, tolerance = spectrum_with_tolerance(rotated)
    assert np.abs(values).min() > 0.0  # the split is there
    assert classify(values[None], tolerance[None])[0] == STATUS_CODES["marginal"]


def test_undamped_oscillator_is_marginal_and_damping_decides() -> None:
    base = somieski().with_values({**FREE, "gear.torsional_stiffness": 1e5})
    assert eigen_analysis(base, 50.0).status == "marginal"
    [mode] = eigen_analysis(base, 50.0).neutral_modes
    assert mode.eigenvalue.imag == pytest.approx(np.sqrt(1e5))
    assert eigen_analysis(base.with_values({"gear.torsional_damping": 1e-6}), 50.0).status \
        == "stable"
    assert eigen_analysis(somieski(torsional_damping=0.0), 20.0).status == "unstable"


def exact_matrix(seed: int, real_parts: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """``T L T^-1`` with exactly known roots: ``L`` of 2x2 blocks ``[[a, b], [-b, a]]``,
    ``T`` unit lower triangular with small integers (its inverse is integer too), every
    product exact in floating point."""
    rng = np.random.default_rng(seed)
    n = 2 * len(real_parts)
    blocks = np.zeros((n, n))
    roots = []
    for k, a in enumerate(real_parts):
        b = float(rng.integers(1, 64))
        blocks[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = [[a, b], [-b, a]]
        roots += [a + 1j * b, a - 1j * b]
    t = np.eye(n) + np.tril(rng.integers(-2, 3, size=(n, n)), -1)
    inverse = np.round(np.linalg.inv(t))
    assert np.array_equal(t @ inverse, np.eye(n))
    return t @ blocks @ inverse, np.array(roots)


@pytest.mark.parametrize("seed", range(10))
def test_tolerance_bounds_the_actual_error(seed: int) -> None:
    # The neutral tolerance claims to bound the rounding error of each computed root.
    matrix, exact = exact_matrix(seed, [-3.0, -0.5, 0.0, -2.0])
    values, vectors = np.linalg.eig(matrix)
    tolerance = tolerances_from_vectors(matrix, vectors.astype(complex))
    for s, tau in zip(values, tolerance, strict=True):
        error = np.abs(exact - s).min()
        assert error <= tau
    # ... and is of the order of the rounding, not a blanket band: well below 1e-9.
    assert tolerance.max() < 1e-9 * np.abs(exact).max()
    status = classify(values[None], tolerance[None])[0]
    assert status == STATUS_CODES["marginal"]  # the block at a = 0


def test_balancing_never_increases_the_norm() -> None:
    rng = np.random.default_rng(0)
    matrices = rng.normal(size=(50, 6, 6)) * np.geomspace(1e-3, 1e5, 6)[None, None, :]
    d = balance_scaling(matrices)
    balanced = matrices / d[..., :, None] * d[..., None, :]
    assert np.all(np.linalg.norm(balanced, axis=(1, 2))
                  <= np.linalg.norm(matrices, axis=(1, 2)) * (1 + 1e-12))
    for b, a in zip(balanced, matrices, strict=True):  # a similarity: the same roots
        assert np.sort_complex(np.linalg.eigvals(b)) == pytest.approx(
            np.sort_complex(np.linalg.eigvals(a)), rel=1e-6)


def test_marginal_throughout_is_no_crossing() -> None:
    result = critical_speeds(free_castor(), 1.0, 100.0)
    assert result.crossings == ()
    assert (result.status_at_start, result.status_at_stop) == ("marginal", "marginal")
    assert result.stable_at_start is False
    assert np.all(result.scan_max_growth_rate == 0.0)


def test_map_classifies_and_zeroes_neutral_roots() -> None:
    base = somieski().with_values({**FREE, "gear.torsional_stiffness": 1e5})
    result = stability_map(base, Sweep.linspace("speed", 10.0, 100.0, 4),
                           Sweep.linspace("gear.torsional_damping", 0.0, 1.0, 3))
    codes = [STATUS_CODES[name] for name in ("marginal", "stable", "stable")]
    assert np.array_equal(result.status, np.tile(codes, (4, 1)))
    assert np.all(result.max_growth_rate[:, 0] == 0.0)
    assert np.all(result.min_damping_ratio[:, 0] == 0.0)
    assert np.all(result.max_growth_rate[:, 1:] < 0.0)
    assert result.marginal_fraction == pytest.approx(1 / 3)
    assert result.unstable_fraction == 0.0
    unstable = stability_map(somieski(torsional_damping=0.0), Sweep.linspace("speed", 20, 30, 2),
                             Sweep.linspace("gear.caster", 0.1, 0.2, 2))
    assert np.all(unstable.status == STATUS_CODES["unstable"])
    ds = result.to_xarray()
    assert ds["stability"].attrs["flag_meanings"] == "stable marginal unstable"


def test_a_branch_on_the_axis_at_an_end_crosses_there() -> None:
    # Synthetic pair with Re s = (p - 2) / 1000: exactly on the axis at p = 2.
    def solve(parameters, seeds):  # type: ignore[no-untyped-def]
        real = (parameters - 2.0) * 1e-3
        roots = real[:, None] + np.array([50j, -50j])
        return [RootSet(r, np.full(2, 1e-12)) for r in roots]

    def margin(v, t):  # type: ignore[no-untyped-def]
        return v.real, t, np.abs(v)

    starting = track(solve, margin, 2.0, 10.0)
    assert [(e.parameter, e.direction, e.multiplicity) for e in starting.events] == [(2.0, 1, 2)]
    assert starting.neutral(0).size == 2
    ending = track(solve, margin, 1.0, 2.0)
    assert [(e.parameter, e.direction) for e in ending.events] == [(2.0, 1)]


def test_a_range_that_starts_at_a_crossing() -> None:
    model = somieski(torsional_damping=0.0)
    critical = critical_speeds(model, 1.0, 20.0).crossings[0].speed
    result = critical_speeds(model, critical, 20.0)
    assert result.status_at_stop == "unstable"
    assert [c.speed for c in result.crossings] == pytest.approx([critical], rel=1e-9)

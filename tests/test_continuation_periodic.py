"""Cycle continuation (issue 12 items 2, 7): closed forms, Van der Pol, Floquet cases.

The fields here implement the continuation contract's VectorField directly
(lgdyn.analysis.continuation.field adapts lgdyn's models to it).

Tolerances: on ``NTST = 40`` intervals of degree 4 the collocation's node values
converge as ``h^8`` (superconvergence at mesh points); the Hopf normal form's
circle and period come out to ~1e-11, so 1e-9 leaves room.  Van der Pol's
period at mu = 1 agrees with the reference value to 1e-8 (measured 1.3e-9).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lgdyn.analysis.continuation.periodic import (
    COLLAPSED,
    REACHED_END,
    CycleOptions,
    SimulatedCycle,
    continue_cycles,
)
from lgdyn.core.errors import ParameterError


@dataclass(frozen=True)
class HopfPoint:
    """What continue_cycles reads of a located Hopf point (branch.Bifurcation)."""

    parameter: float
    state: np.ndarray
    frequency_hz: float | None


class RadialNormalForm:
    """``r' = r h(r^2)``, ``theta' = omega`` in Cartesian form, ``h = mu + a1 r^2 + a2 r^4``.

    Cycles: ``h(r^2) = 0``, period ``2 pi/omega``; the radial multiplier is
    ``exp(T 2 r^2 h'(r^2))``.  ``a1 < 0``: supercritical Hopf at mu = 0
    (``r = sqrt(mu/-a1)``, the first Lyapunov coefficient ``l1 = a1``);
    ``a1 = b > 0, a2 = -1``: subcritical, cycle fold at ``mu = -b^2/4``.
    """

    state_names = ("x", "y")
    parameter_names = ("mu",)

    def __init__(self, omega: float, a1: float, a2: float = 0.0) -> None:
        self.omega, self.a1, self.a2 = omega, a1, a2

    def _h(self, x: np.ndarray, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r2 = x[0] ** 2 + x[1] ** 2
        return lam[0] + self.a1 * r2 + self.a2 * r2**2, self.a1 + 2.0 * self.a2 * r2

    def rhs(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        h, _ = self._h(x, lam)
        return np.array([x[0] * h - self.omega * x[1], self.omega * x[0] + x[1] * h])

    def jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        h, dh = self._h(x, lam)
        X, Y = x
        return np.array([[h + 2 * X * X * dh, -self.omega + 2 * X * Y * dh],
                         [self.omega + 2 * X * Y * dh, h + 2 * Y * Y * dh]])

    def parameter_jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        return x[:, None, :].copy()


class VanDerPol:
    """``x'' - mu (1 - x^2) x' + x = 0`` as ``(x, v)``."""

    state_names = ("x", "v")
    parameter_names = ("mu",)

    def rhs(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        return np.array([x[1], lam[0] * (1.0 - x[0] ** 2) * x[1] - x[0]])

    def jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        zero = np.zeros_like(x[0])
        return np.array([[zero, zero + 1.0],
                         [-2.0 * lam[0] * x[0] * x[1] - 1.0, lam[0] * (1.0 - x[0] ** 2)]])

    def parameter_jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        return np.array([[np.zeros_like(x[0])], [(1.0 - x[0] ** 2) * x[1]]])


class TransverseFloquet:
    """The unit cycle ``r' = r(1 - r^2)``, ``theta' = omega`` with a transverse pair
    ``w = (u, v)`` whose multipliers are known in closed form.

    ``twist = True``: ``w' = [(a+b)/2 I + (a-b)/2 S(x, y) + (omega/2) J] w`` with
    ``S = [[x, y], [y, -x]]``, ``a = mu``, ``b = -1``: on the cycle this is
    ``w = R(theta/2) z``, ``z' = diag(a, b) z``, so the transverse multipliers are
    ``-exp(a T)`` and ``-exp(b T)``: period doubling at mu = 0.
    ``twist = False``: ``w' = (mu I + nu J) w``: the pair ``exp((mu +- i nu) T)``,
    a torus bifurcation at mu = 0.  The cycle itself does not change with mu.
    """

    state_names = ("x", "y", "u", "v")
    parameter_names = ("mu",)

    def __init__(self, omega: float, twist: bool, nu: float = 0.0) -> None:
        self.omega, self.twist, self.nu = omega, twist, nu

    def _transverse(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        mu, m = lam[0], x.shape[1]
        j = np.array([[0.0, -1.0], [1.0, 0.0]])[:, :, None]
        if self.twist:
            s = np.array([[x[0], x[1]], [x[1], -x[0]]])
            return (0.5 * (mu - 1.0) * np.eye(2)[:, :, None] + 0.5 * (mu + 1.0) * s
                    + 0.5 * self.omega * j)
        return mu * np.eye(2)[:, :, None] + self.nu * j + 0.0 * np.ones(m)

    def rhs(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        h = 1.0 - x[0] ** 2 - x[1] ** 2
        w = np.einsum("ijm,jm->im", self._transverse(x, lam), x[2:])
        return np.array([x[0] * h - self.omega * x[1], self.omega * x[0] + x[1] * h, *w])

    def jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        X, Y = x[0], x[1]
        h = 1.0 - X**2 - Y**2
        out = np.zeros((4, 4, x.shape[1]))
        out[0, 0], out[0, 1] = h - 2 * X * X, -self.omega - 2 * X * Y
        out[1, 0], out[1, 1] = self.omega - 2 * X * Y, h - 2 * Y * Y
        out[2:, 2:] = self._transverse(x, lam)
        if self.twist:
            c = 0.5 * (lam[0] + 1.0)
            u, v = x[2], x[3]
            out[2, 0], out[2, 1] = c * u, c * v          # d(S w)/dx, d(S w)/dy
            out[3, 0], out[3, 1] = -c * v, c * u
        return out

    def parameter_jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        out = np.zeros((4, 1, x.shape[1]))
        if self.twist:
            X, Y, u, v = x
            out[2, 0] = 0.5 * u + 0.5 * (X * u + Y * v)
            out[3, 0] = 0.5 * v + 0.5 * (Y * u - X * v)
        else:
            out[2:, 0] = x[2:]
        return out


def settled_cycle(field: VanDerPol | RadialNormalForm | TransverseFloquet, mu: float,
                  x0: list[float], t_end: float, window: float) -> SimulatedCycle:
    """A scipy-simulated (independent) history over its last ``window`` seconds."""
    lam = np.array([[mu]])
    solution = solve_ivp(lambda t, y: field.rhs(y[:, None], lam)[:, 0], (0.0, t_end), x0,
                         rtol=1e-9, atol=1e-11, dense_output=True)
    times = np.linspace(t_end - window, t_end, 2001)
    return SimulatedCycle(times, solution.sol(times), np.array([mu]))


@pytest.fixture(scope="module")
def van_der_pol_branch():
    cycle = settled_cycle(VanDerPol(), 1.0, [2.0, 0.0], 60.0, 20.0)
    return continue_cycles(VanDerPol(), cycle, 5.0,
                           CycleOptions(ntst=40, step=0.05, max_step=0.5))


def test_hopf_normal_form_amplitude_period_and_multiplier():
    """r = sqrt(mu/-l1), T = 2 pi/omega, radial multiplier exp(-2 mu T) (closed forms)."""
    omega, l1 = 2.0, -0.5
    branch = continue_cycles(RadialNormalForm(omega, l1), HopfPoint(0.0, np.zeros(2), None),
                             1.0, CycleOptions(ntst=20, step=1e-2, max_step=0.1))
    assert branch.end_reason == REACHED_END
    mu = branch.parameters
    assert mu.size > 10 and np.all(np.diff(mu) > 0)
    np.testing.assert_allclose(branch.amplitudes("x"), np.sqrt(mu / -l1), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(branch.periods, 2 * np.pi / omega, rtol=1e-10)
    for point in branch.points:
        assert point.stable
        assert point.floquet.trivial_error < 1e-9
        np.testing.assert_allclose(point.floquet.multipliers[0].real,
                                   np.exp(-2.0 * point.parameter * 2 * np.pi / omega),
                                   rtol=1e-7)


def test_van_der_pol_period_from_a_simulated_cycle(van_der_pol_branch):
    """T(mu = 1) = 6.6632868593231; T(mu = 5) against scipy's DOP853 at rtol 1e-12."""
    branch = van_der_pol_branch
    assert branch.end_reason == REACHED_END
    first = branch.points[0]
    assert first.parameter == 1.0
    assert abs(first.orbit.period - 6.6632868593231) < 1e-8
    assert all(p.stable for p in branch.points)
    # an independent period at the branch's last point, from upward zero crossings of x
    last = branch.points[-1]
    lam = np.array([[last.parameter]])

    def crossing(t, y):
        return y[0]
    crossing.direction = 1.0
    reference = solve_ivp(lambda t, y: VanDerPol().rhs(y[:, None], lam)[:, 0],
                          (0.0, 2.5 * last.orbit.period), last.orbit.nodes[:, 0], method="DOP853",
                          rtol=1e-12, atol=1e-12, events=crossing)
    period = np.diff(reference.t_events[0])[-1]
    assert abs(last.orbit.period - period) < 1e-6 * period


def test_subcritical_cycle_fold_is_located():
    """r' = r(mu + b r^2 - r^4): a cycle fold at mu = -b^2/4, r^2 = b/2; the inner cycles
    unstable, the outer stable."""
    b = 0.8
    branch = continue_cycles(RadialNormalForm(1.5, b, -1.0), HopfPoint(0.0, np.zeros(2), None),
                             0.2, CycleOptions(ntst=20, step=1e-2, max_step=0.05))
    assert branch.end_reason == REACHED_END
    folds = [f for f in branch.bifurcations if f.type == "cycle_fold"]
    assert len(folds) == 1
    assert abs(folds[0].parameter - (-b * b / 4)) < 1e-9
    np.testing.assert_allclose(folds[0].point.orbit.amplitude[0], np.sqrt(b / 2), rtol=1e-4)
    r = branch.amplitudes("x")
    stable = np.array([p.stable for p in branch.points])
    result, located = branch.to_branch(0)
    assert result.kind == "periodic" and len(result.points) == len(branch.points)
    assert [f.type for f in located] == ["cycle_fold"] and located[0].branch == 0
    assert result.points[-1].amplitude["x"] == branch.points[-1].orbit.amplitude[0]
    knee = np.sqrt(b / 2)
    assert np.all(stable[r > knee * 1.01]) and not np.any(stable[r < knee * 0.99])


def test_period_doubling_and_torus_multipliers_are_located():
    """Transverse multipliers -exp(mu T) (period doubling at mu = 0) and
    exp((mu +- i nu) T) (torus at mu = 0), against their closed forms."""
    omega = 2.0
    period = 2 * np.pi / omega
    for twist, kind in ((True, "period_doubling"), (False, "torus")):
        field = TransverseFloquet(omega, twist, nu=0.7)
        times = np.linspace(0.0, 2.2 * period, 400)     # the known cycle, as a history
        cycle = SimulatedCycle(times, np.array([np.cos(omega * times), np.sin(omega * times),
                                                0 * times, 0 * times]), np.array([-0.3]))
        branch = continue_cycles(field, cycle, 0.3, CycleOptions(ntst=16, step=0.1,
                                                                 max_step=0.2))
        assert branch.end_reason == REACHED_END
        located = [f for f in branch.bifurcations if f.type == kind]
        assert len(located) == 1, branch.bifurcations
        assert abs(located[0].parameter) < 1e-8
        assert len(branch.bifurcations) == 1
        point = branch.points[0]
        mu = point.parameter
        if twist:
            expected = sorted([-np.exp(mu * period), -np.exp(-period), np.exp(-2 * period)],
                              key=abs, reverse=True)
            np.testing.assert_allclose(point.floquet.multipliers, expected, rtol=1e-7)
        else:
            pair = np.exp((mu + 0.7j) * period)
            got = point.floquet.multipliers[:2]
            np.testing.assert_allclose(np.sort_complex(got), np.sort_complex([pair, pair.conj()]),
                                       rtol=1e-7)
        assert [p.stable for p in branch.points] == [p.parameter < 0 for p in branch.points]


def test_a_cycle_collapsing_onto_the_equilibrium_ends_the_branch():
    """From mu = 1 toward mu = -1 the cycles of r' = r(mu - r^2) shrink to the Hopf point at
    mu = 0: the branch ends there with that reason, never past it."""
    field = RadialNormalForm(1.0, -1.0)
    cycle = settled_cycle(field, 1.0, [1.0, 0.0], 30.0, 10.0)
    branch = continue_cycles(field, cycle, -1.0,
                             CycleOptions(ntst=20, step=0.05, max_step=0.1,
                                          amplitude_threshold=1e-3))
    assert branch.end_reason == COLLAPSED, branch.message
    assert np.all(np.diff(branch.parameters) < 0) and branch.parameters.min() > 0.0
    assert not branch.bifurcations
    assert "near mu = " in branch.message
    at = float(branch.message.rsplit("= ", 1)[1])
    assert abs(at) < 0.02


def test_a_history_without_a_cycle_is_refused_and_a_bad_start_reported():
    field = RadialNormalForm(1.0, -1.0)
    decayed = settled_cycle(field, -1.0, [0.5, 0.0], 2.0, 0.5)
    decayed = SimulatedCycle(decayed.times, decayed.states * 0 + 1.0, decayed.parameters)
    with pytest.raises(ParameterError, match="start"):
        continue_cycles(field, decayed, 1.0)
    # a Hopf point that is no equilibrium, or whose pair is off the imaginary axis
    with pytest.raises(ParameterError, match="no equilibrium"):
        continue_cycles(field, HopfPoint(0.0, np.array([5.0, 5.0]), None), 1.0)
    with pytest.raises(ParameterError, match="off the imaginary axis"):
        continue_cycles(field, HopfPoint(0.1, np.zeros(2), None), 1.0)


#: The nonlinear Somieski gear with the torsional damping lowered to 20 N m s/rad (its
#: straight running loses stability at a Hopf point near 27.6 m/s; at 50 it never does):
#: the settled yaw amplitude of `lgdyn simulate examples/somieski_nlg_nonlinear.toml
#: --set "gear.torsional_damping=20 N*m*s/rad" --speed 40 --t-end 4 --initial gear.yaw=0.3`,
#: the solver's own located peaks (Dormand-Prince, rtol 1e-8, the saturation knee and the
#: aligning cutoff located as events): 0.31554046562823 rad at 40 m/s.
SOMIESKI_DAMPING = "gear.torsional_damping=20 N*m*s/rad"
SOMIESKI_YAW_AT_40 = 0.31554046562823


def test_somieski_cycle_amplitude_against_a_long_simulation():
    """From the Hopf point of the nonlinear Somieski gear to 40 m/s, through model_field.

    Its tire laws are not smooth (side force saturated beyond 5 deg, aligning moment cut
    off beyond 10 deg): they are continued as written, without smoothing; the
    collocation then converges at a lower order where the cycle crosses a knee, and the
    adapted mesh clusters there.  Measured against the simulation: 1e-6 to 2e-5 relative
    on 40 intervals, as the first step (and so the adapted mesh) varies: where the knees
    fall within intervals decides it; so 5e-5.  The trivial multiplier converges only to
    first order across the knees (the Jacobian jumps there): within 5e-3 of 1 (6e-4 to
    1.5e-3 measured as the mesh varies)."""
    from scipy.optimize import brentq

    from lgdyn.analysis.continuation.branch import Bifurcation
    from lgdyn.analysis.continuation.field import model_field
    from lgdyn.io.config import load_config

    config = load_config("examples/somieski_nlg_nonlinear.toml", [SOMIESKI_DAMPING])
    field = model_field(config.model, ["run.speed"], speed=40.0, values={"run.speed": 40.0})
    zero = np.zeros((3, 1))

    def growth(speed: float) -> float:
        a = field.jacobian(zero, np.array([[speed]]))[:, :, 0]
        return float(np.max(np.linalg.eigvals(a).real))

    hopf = brentq(growth, 20.0, 40.0, xtol=1e-12)
    assert abs(hopf - 27.6) < 0.1
    branch = continue_cycles(field, Bifurcation("hopf", hopf, 0, None, np.zeros(3)), 40.0,
                             CycleOptions(ntst=40, step=0.3, max_step=20.0,
                                          trivial_tolerance=1e-2))
    assert branch.end_reason == REACHED_END, branch.message
    last = branch.points[-1]
    assert last.parameter == 40.0 and last.stable
    assert last.floquet.trivial_error < 5e-3
    yaw = last.orbit.amplitude[field.state_names.index("gear.yaw")]
    assert abs(yaw - SOMIESKI_YAW_AT_40) < 5e-5 * SOMIESKI_YAW_AT_40
    assert not branch.bifurcations


def test_condensed_newton_solve_is_the_sparse_lu_of_the_whole_matrix(van_der_pol_branch):
    """The condensation (each interval's interior and end nodes eliminated, then the
    mesh-point system) is Gaussian elimination in another order: the same solution as
    scipy's splu of the assembled matrix, to rounding, on a Van der Pol cycle at mu ~ 5
    (fast jumps: the blocks differ much between intervals) on its adapted mesh, for the
    Newton matrix and the tangent's; and Floquet's transfers are the end-node rows of
    the same condensation."""
    from lgdyn.analysis.continuation.collocation import Collocation, Direction

    point = van_der_pol_branch.points[-1]
    orbit = point.orbit
    collocation = Collocation(VanDerPol(), orbit.mesh)
    rng = np.random.default_rng(5)
    tangent = Direction(rng.normal(size=orbit.nodes.shape), 0.3, -0.7)
    borders = collocation.borders(orbit.nodes, tangent)
    for rhs in (rng.normal(size=orbit.nodes.size + 2), np.eye(orbit.nodes.size + 2)[-1]):
        condensed = collocation.solve(orbit, borders, rhs)
        sparse = collocation._sparse_solve(orbit, borders, rhs)
        assert np.max(np.abs(condensed - sparse)) < 1e-9 * np.max(np.abs(sparse))
    blocks, _, _ = collocation.interval_blocks(orbit)
    n = orbit.nodes.shape[0]
    transfers = -np.linalg.solve(blocks[:, :, n:], blocks[:, :, :n])[:, -n:, :]
    np.testing.assert_allclose(collocation.transfers(orbit), transfers, rtol=1e-10,
                               atol=1e-12 * np.max(np.abs(transfers)))


def test_one_evaluation_gives_the_field_and_both_jacobians():
    """``ModelField.linearised`` (all complex-step directions in one walk over the
    diagram) against its three separate methods, on the nonlinear Somieski gear at
    states well inside the saturated laws."""
    from lgdyn.analysis.continuation.field import linearised, model_field
    from lgdyn.io.config import load_config

    config = load_config("examples/somieski_nlg_nonlinear.toml", [SOMIESKI_DAMPING])
    field = model_field(config.model, ["run.speed"], speed=40.0, values={"run.speed": 40.0})
    rng = np.random.default_rng(3)
    x = rng.normal(size=(3, 7)) * np.array([[0.3], [30.0], [0.05]])
    lam = rng.uniform(20.0, 150.0, size=(1, 7))
    f, jac, pjac = linearised(field, x, lam)
    np.testing.assert_allclose(f, field.rhs(x, lam), rtol=1e-13, atol=1e-13 * np.abs(f).max())
    np.testing.assert_allclose(jac, field.jacobian(x, lam), rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(pjac, field.parameter_jacobian(x, lam), rtol=1e-13,
                               atol=1e-300)

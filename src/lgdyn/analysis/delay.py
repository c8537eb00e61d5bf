"""The footprint delay of the von Schlippe-Dietrich tire: series, Pade and exact roots.

Seed 000 eq 15 carries the delay ``exp(-s h/V)`` of the footprint as an
infinite series; practice truncates it.  Sperling (seed 003, section 5) lists
the "jumping phenomenon" of the truncated series (Brosinger 1981; Collins
1971) for future research.  This module shows it: on any gear with the
``schlippe`` tire it computes

* the **exact** roots: Newton on ``det(M s^2 + C s + K - J^T H(s) J) = 0``
  with the delay itself (:mod:`lgdyn.analysis.exact`), started from the
  [8/8] Pade roots;
* the roots with the delay replaced by its **Taylor** polynomial of order n,
  from the characteristic polynomial (its degree grows with n);
* the roots with the delay replaced by the **[n/n] Pade** approximant, from
  the state-space model.

A root of an approximation is *spurious* when no exact root lies within its
own error estimate: the Kantorovich radius ``2 |delta_1|`` of Newton on the
exact equation started from it, where the second correction shows the
iteration to contract (:func:`lgdyn.analysis.exact.newton_radius`; a root
where it does not contract has no estimate and is spurious).  A fixed
relative tolerance cannot serve every order: the order-1 series roots of
``examples/schlippe_nlg.toml`` at 60 m/s lie 1.0 % and 2.8 % from the exact
ones, their errors estimated at 3.35 and 9.26 1/s against distances of 3.35
and 10.4, while the spurious roots of higher orders contract by 0.5 to 1 per
step (against at most 0.12 for the genuine ones).  The series adds such
roots, and they can be unstable; the Pade approximants' roots converge to
the exact ones (their extra filter roots stay in the left half-plane).
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from lgdyn.analysis.exact import newton_radius, refine_roots
from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import spectrum
from lgdyn.components.tires.pacejka import PacejkaI
from lgdyn.components.tires.schlippe import (
    Schlippe,
    delay_series,
    schlippe_polynomial_transfer,
)
from lgdyn.core.errors import ParameterError, SpuriousRootWarning
from lgdyn.core.types import ComplexArray, FloatArray
from lgdyn.system import GearModel

__all__ = ["SERIES", "DelayStudy", "SpuriousRootWarning", "delay_study", "exact_roots"]


def _structure(model: GearModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          np.ndarray]:
    sm = model.structure_matrices()
    return (np.asarray(sm.mass, float), np.asarray(sm.damping, float),
            np.asarray(sm.stiffness, float), np.asarray(sm.contact, float),
            np.asarray(sm.yaw, float))


def _series_polynomial(model: GearModel, speed: float, order: int) -> np.ndarray:
    """Characteristic polynomial with the delay truncated at ``s^order``."""
    mass, damping, stiffness, jc, jy = _structure(model)
    tau = float(model.tire.half_contact_length) / speed  # type: ignore[attr-defined]
    num, den = schlippe_polynomial_transfer(model.tire, speed,  # type: ignore[arg-type]
                                            delay_series(order, tau))
    n = mass.shape[0]

    def entry(i: int, j: int) -> np.ndarray:
        """(M s^2 + C s + K) den - P [num] J at (i, j), as a polynomial."""
        structural = np.polymul(np.array([mass[i, j], damping[i, j], stiffness[i, j]]), den)
        tire = np.zeros(1)
        for out, weight in ((0, jc[i]), (1, jy[i])):
            for inp, column in ((0, jc[j]), (1, jy[j])):
                tire = np.polyadd(tire, weight * column * num[out][inp])
        return np.asarray(np.polysub(structural, tire), dtype=float)

    entries = [[entry(i, j) for j in range(n)] for i in range(n)]
    if n == 1:
        return np.trim_zeros(entries[0][0], "f")
    if n == 2:
        determinant: np.ndarray = np.polysub(np.polymul(entries[0][0], entries[1][1]),
                                 np.polymul(entries[0][1], entries[1][0]))
        return np.trim_zeros(np.asarray(determinant, dtype=float), "f")
    raise ParameterError("gear", "the delay study takes gears of one or two coordinates")


def exact_roots(model: GearModel, speed: float, guesses: ComplexArray) -> ComplexArray:
    """Roots of the exact-delay quasi-polynomial near ``guesses`` (Newton; converged ones).

    The tire is taken with ``delay = "exact"``; see :mod:`lgdyn.analysis.exact`.
    """
    return refine_roots(_exact_model(model), speed, guesses).roots


def _exact_model(model: GearModel) -> GearModel:
    """The model with its delay tire's ``delay = "exact"``."""
    tire = dataclasses.replace(model.tire, delay="exact")  # type: ignore[type-var]
    return dataclasses.replace(model, tire=tire)


@dataclass(frozen=True)
class DelayStudy:
    """Roots of the exact model and of its approximations, by order."""

    speed: float
    orders: tuple[int, ...]
    exact: ComplexArray = field(repr=False)
    taylor: tuple[ComplexArray, ...] = field(repr=False)
    pade: tuple[ComplexArray, ...] = field(repr=False)
    #: Error estimate [1/s] of each series root (NaN: none), as ``taylor``.
    taylor_radius: tuple[FloatArray, ...] = field(repr=False)

    def spurious_taylor(self, index: int) -> ComplexArray:
        """Roots of the order-``orders[index]`` series that the exact model lacks.

        Those with no exact root within their own error estimate (module docstring).
        """
        roots, radius = self.taylor[index], self.taylor_radius[index]
        distance = np.array([np.min(np.abs(self.exact - r)) for r in roots])
        return np.asarray(roots[~(distance <= radius)], dtype=complex)

    def pade_error(self, index: int, critical_only: bool = False) -> float:
        """Largest relative distance from an exact root to the nearest Pade root.

        With ``critical_only``, for the exact root of largest real part alone.
        """
        roots = self.pade[index]
        targets = [self.exact[np.argmax(self.exact.real)]] if critical_only else self.exact
        return float(max(np.min(np.abs(roots - r)) / abs(r) for r in targets))

    def to_xarray(self) -> xr.Dataset:
        """Counts of spurious and unstable spurious series roots, and Pade errors, by order."""
        spurious = [self.spurious_taylor(i) for i in range(len(self.orders))]
        return describe(xr.Dataset(
            {"spurious_series_roots": ("order", [s.size for s in spurious]),
             "unstable_spurious_series_roots": ("order", [int(np.sum(s.real > 0))
                                                          for s in spurious]),
             "pade_relative_error": ("order", [self.pade_error(i)
                                               for i in range(len(self.orders))]),
             "pade_critical_root_error": ("order", [self.pade_error(i, critical_only=True)
                                                    for i in range(len(self.orders))])},
            coords={"order": list(self.orders)}, attrs={"speed": self.speed},
        ), "delay study")


def _schlippe_series(model: GearModel, speed: float, order: int) -> ComplexArray:
    """Seed 000 eq 15: the delay's Taylor polynomial in the characteristic polynomial."""
    return np.roots(_series_polynomial(model, speed, order)).astype(complex)


def _advance_series(model: GearModel, speed: float, order: int) -> ComplexArray:
    """Seed 003 Figure 3.5: the truncated advance series, realised with its poles."""
    with warnings.catch_warnings():  # the study reports spurious roots itself
        warnings.simplefilter("ignore", SpuriousRootWarning)
        tire = dataclasses.replace(model.tire, delay="series",  # type: ignore[type-var]
                                   delay_order=float(order))
    return spectrum(dataclasses.replace(model, tire=tire).linearise(speed))


def _pade(model: GearModel, speed: float, order: int) -> ComplexArray:
    """Roots with the delay as its ``[n/n]`` Pade approximant."""
    if isinstance(model.tire, PacejkaI):
        tire = dataclasses.replace(model.tire, delay="pade", delay_order=float(order))
        return spectrum(dataclasses.replace(model, tire=tire).linearise(speed))
    return spectrum(model.with_values({"tire.pade_order": float(order)}).linearise(speed))


#: The truncated series of each delay tire, by class: seed 000's and seed 003's forms.
SERIES = {Schlippe: _schlippe_series, PacejkaI: _advance_series}


def delay_study(model: GearModel, speed: float, orders: Sequence[int]) -> DelayStudy:
    """Roots of the exact, series and Pade forms of a delay tire at ``speed`` [m/s].

    The tire is ``schlippe`` (seed 000 eq 15: the delay's Taylor polynomial)
    or ``pacejka_i`` (seed 003 Figure 3.5: the truncated advance series,
    whose poles are the exponential's Taylor roots).  Warns with
    :class:`SpuriousRootWarning` when a series order gives unstable roots that
    the exact model does not have.
    """
    series = SERIES.get(type(model.tire))
    if series is None:
        raise ParameterError("tire.type", "the delay study needs the 'schlippe' or "
                                          "'pacejka_i' tire")
    if not (np.isfinite(speed) and speed > 0):
        raise ParameterError("speed", "must be > 0 m/s")
    chosen = tuple(int(n) for n in orders)
    if not chosen or min(chosen) < 1 or max(chosen) > 16:
        raise ParameterError("orders", "give series orders from 1 to 16")
    guesses = _pade(model, speed, 8)
    exact = exact_roots(model, speed, guesses)
    if exact.size == 0:
        raise ParameterError("speed", "Newton found no root of the exact-delay model from the "
                                      "Pade roots at this speed; the study has no reference")
    taylor: list[ComplexArray] = []
    radius: list[FloatArray] = []
    pade: list[ComplexArray] = []
    exact_model = _exact_model(model)
    for n in chosen:
        taylor.append(series(model, speed, n))
        radius.append(newton_radius(exact_model, speed, taylor[-1]))
        pade.append(_pade(model, speed, n))
    study = DelayStudy(speed=float(speed), orders=chosen, exact=exact, taylor=tuple(taylor),
                       pade=tuple(pade), taylor_radius=tuple(radius))
    for i, n in enumerate(chosen):
        unstable = study.spurious_taylor(i)
        unstable = unstable[unstable.real > 0] if unstable.size else unstable
        if unstable.size:
            warnings.warn(
                f"the delay series truncated at order {n} has {unstable.size} unstable "
                f"root(s) the exact model lacks (largest growth rate "
                f"{unstable.real.max():.4g} 1/s): use the Pade form",
                SpuriousRootWarning, stacklevel=2)
    return study

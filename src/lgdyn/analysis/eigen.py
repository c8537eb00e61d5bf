"""Eigen-analysis at one speed: frequencies, damping ratios and mode shapes."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from lgdyn.analysis.exact import growing_root_count, refine_roots
from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import (
    STABLE,
    UNSTABLE,
    eigensystem_with_tolerance,
    exact_tolerance,
)
from lgdyn.analysis.spectrum import (
    status as spectrum_status,
)
from lgdyn.analysis.validation import require_model, require_number
from lgdyn.core import modal
from lgdyn.core.types import ComplexArray, FloatArray
from lgdyn.system import GearModel
from lgdyn.system.transfer import has_exact_transfer

if TYPE_CHECKING:
    import xarray as xr


@dataclass(frozen=True)
class Mode:
    """One eigenvalue (one of a conjugate pair) and its mode shape.

    Attributes
    ----------
    eigenvalue
        ``s`` [1/s].
    shape
        Mode shape by state name, scaled so that its largest component is 1.
    """

    eigenvalue: complex
    shape: dict[str, complex]

    @property
    def frequency_hz(self) -> float:
        """Damped frequency [Hz]."""
        return float(modal.frequency_hz(np.array(self.eigenvalue)))

    @property
    def damping_ratio(self) -> float:
        """Damping ratio [-]."""
        return float(modal.damping_ratio(np.array(self.eigenvalue)))

    @property
    def growth_rate(self) -> float:
        """Real part [1/s]."""
        return float(self.eigenvalue.real)

    @property
    def dominant_states(self) -> tuple[str, ...]:
        """States whose shape component is at least half the largest, largest first."""
        size = {name: abs(value) for name, value in self.shape.items()}
        return tuple(sorted((n for n, v in size.items() if v >= DOMINANT * max(size.values())),
                            key=lambda n: -size[n]))


#: A state names a mode where its shape component is at least this share of the largest.
DOMINANT = 0.5


@dataclass(frozen=True)
class NeutralMode:
    """Roots on the imaginary axis within their neutral tolerance, grouped.

    Attributes
    ----------
    eigenvalue
        ``s`` [1/s] (``Im s >= 0``); its real part is within ``tolerance`` of 0.
    multiplicity
        Number of roots at it (2 for a double root, such as a free yaw).
    states
        The states that dominate their mode shapes.
    tolerance
        The largest neutral tolerance of its roots [1/s].
    """

    eigenvalue: complex
    multiplicity: int
    states: tuple[str, ...]
    tolerance: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready projection in SI."""
        return {"eigenvalue": [self.eigenvalue.real, self.eigenvalue.imag],
                "frequency_hz": float(modal.frequency_hz(np.array(self.eigenvalue))),
                "multiplicity": self.multiplicity, "states": list(self.states),
                "tolerance": self.tolerance}


@dataclass(frozen=True)
class Eigen:
    """Eigen-analysis of a gear at one speed.

    Attributes
    ----------
    speed
        Forward speed [m/s].
    eigenvalues
        All physical eigenvalues [1/s], least stable first.
    shapes
        Normalised right eigenvectors, ``(state, eigenvalue)``.
    state_names
        Names of the states.
    root_errors
        For a tire realised only approximately (a delay, the exact string):
        the last relative Newton correction of each exact root [-]; ``None``
        where the eigenvalues are those of the state space itself.
    """

    speed: float
    eigenvalues: ComplexArray
    shapes: ComplexArray
    state_names: tuple[str, ...]
    root_errors: FloatArray | None = None
    missed_growing_roots: int = 0
    neutral_tolerances: FloatArray | None = None

    @property
    def exact(self) -> bool:
        """Whether the eigenvalues solve a tire's exact characteristic equation."""
        return self.root_errors is not None

    @property
    def modes(self) -> list[Mode]:
        """One :class:`Mode` per real root and per conjugate pair (``Im s >= 0``)."""
        return list(self.modes_by_index.values())

    @property
    def tolerances(self) -> FloatArray:
        """Neutral tolerance of each eigenvalue [1/s] (:mod:`lgdyn.analysis.spectrum`)."""
        if self.neutral_tolerances is not None:
            return self.neutral_tolerances
        return np.zeros(self.eigenvalues.shape)

    @property
    def status(self) -> str:
        """``"unstable"`` if a root grows beyond its neutral tolerance (or, for exact
        roots, the argument principle counts a growing root the realisation did not
        seed), else ``"marginal"`` if a root is neutral, else ``"stable"``."""
        if self.missed_growing_roots:
            return UNSTABLE
        return spectrum_status(self.eigenvalues, self.tolerances)

    @property
    def stable(self) -> bool:
        """Whether :attr:`status` is ``"stable"``: a marginal gear is not."""
        return self.status == STABLE

    @property
    def neutral_modes(self) -> list[NeutralMode]:
        """The roots within their neutral tolerance of the axis, coincident ones grouped."""
        s, tau = self.eigenvalues, self.tolerances
        neutral = [j for j in range(s.size) if abs(s[j].real) <= tau[j] and s[j].imag >= 0.0]
        groups: list[list[int]] = []
        for j in neutral:
            for group in groups:
                if abs(s[j] - s[group[0]]) <= max(tau[j], tau[group[0]]):
                    group.append(j)
                    break
            else:
                groups.append([j])
        modes = self.modes_by_index
        out = []
        for group in groups:
            states: list[str] = []
            for j in group:
                states += [n for n in modes[j].dominant_states if n not in states]
            out.append(NeutralMode(eigenvalue=complex(s[group[0]]), multiplicity=len(group),
                                   states=tuple(states),
                                   tolerance=float(max(tau[j] for j in group))))
        return out

    @property
    def modes_by_index(self) -> dict[int, Mode]:
        """:class:`Mode` of each eigenvalue with ``Im s >= 0``, by its index."""
        return {j: Mode(eigenvalue=complex(s),
                        shape=dict(zip(self.state_names, (complex(c) for c in self.shapes[:, j]),
                                       strict=True)))
                for j, s in enumerate(self.eigenvalues) if s.imag >= 0.0}

    @property
    def max_growth_rate(self) -> float:
        """Largest real part [1/s]."""
        return float(self.eigenvalues.real.max())

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready projection, every value in SI (frequencies in Hz)."""
        return {
            "speed": self.speed,
            "eigenvalues": [[float(s.real), float(s.imag)] for s in self.eigenvalues],
            "modes": [
                {
                    "frequency_hz": mode.frequency_hz,
                    "damping_ratio": mode.damping_ratio,
                    "growth_rate": mode.growth_rate,
                    "shape": {k: [v.real, v.imag] for k, v in mode.shape.items()},
                }
                for mode in self.modes
            ],
            "stable": self.stable,
            "status": self.status,
            "neutral_modes": [mode.to_dict() for mode in self.neutral_modes],
            "neutral_tolerances": [float(t) for t in self.tolerances],
            "exact": self.exact,
            **({} if self.root_errors is None
               else {"root_errors": [float(e) for e in self.root_errors],
                     "missed_growing_roots": self.missed_growing_roots}),
        }

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``mode`` and ``state``, complex values split in real and imaginary."""
        s = self.eigenvalues
        errors = ({} if self.root_errors is None
                  else {"root_error": ("mode", self.root_errors, {"units": "1"})})
        import xarray as xr  # here, not at the top: `lgdyn eig` needs no xarray (start-up)

        return describe(xr.Dataset(
            {
                **errors,
                "eigenvalue_real": ("mode", s.real, {"units": "1/s"}),
                "eigenvalue_imag": ("mode", s.imag, {"units": "rad/s"}),
                "frequency": ("mode", modal.frequency_hz(s), {"units": "Hz"}),
                "damping_ratio": ("mode", modal.damping_ratio(s), {"units": "1"}),
                "shape_real": (("state", "mode"), self.shapes.real),
                "shape_imag": (("state", "mode"), self.shapes.imag),
            },
            coords={"mode": np.arange(s.size), "state": list(self.state_names)},
            attrs={"speed": self.speed, "speed_units": "m/s", "exact": int(self.exact)},
        ), "eigen-analysis")


def _normalise(vectors: ComplexArray) -> ComplexArray:
    """Scale each column so that its largest component is exactly 1."""
    index = np.argmax(np.abs(vectors), axis=0)
    pivot = vectors[index, np.arange(vectors.shape[1])]
    return vectors / np.where(pivot == 0, 1.0, pivot)


def order(values: ComplexArray) -> npt.NDArray[np.intp]:
    """Indices that sort eigenvalues least stable first, ``+Im`` before ``-Im``."""
    return np.lexsort((-values.imag, -values.real))


def eigen_analysis(model: GearModel, speed: float) -> Eigen:
    """Eigenvalues, frequencies, damping ratios and mode shapes at one speed.

    Parameters
    ----------
    model
        The gear and tire.
    speed
        Forward speed [m/s], > 0.

    Returns
    -------
    Eigen
        The physical eigenvalues, least stable first, with normalised shapes.
        Where the tire's ports only realise it (:meth:`Tire.exact_transfer`),
        the eigenvalues are the exact roots refined from the realisation's by
        :func:`lgdyn.analysis.exact.refine_roots`, with their errors; roots of
        the realisation that refine to no exact root are left out, and the
        shapes are the realisation's eigenvectors from which each root started.
    """
    speed = require_number(speed, "speed", "m/s")
    system = require_model(model).linearise(speed)
    values, vectors, tolerances = eigensystem_with_tolerance(system)
    errors = None
    missed = 0
    if has_exact_transfer(model, float(speed)):
        refined = refine_roots(model, float(speed), values)
        tolerances = exact_tolerance(refined.roots, refined.errors)
        # Certify the growing roots: the argument principle on a half-disc ten times
        # the realisation's spectral radius counts them all, seeded or not.
        band = float(tolerances.max())
        counted = growing_root_count(model, float(speed), 10.0 * float(np.abs(values).max()),
                                     band)
        missed = max(0, counted - int(np.sum(refined.roots.real > band)))
        if missed:
            warnings.warn(f"{missed} growing root(s) of the exact model at {speed:g} m/s were "
                          "not seeded by the realisation: raise the tire's pade_order",
                          stacklevel=2)
        values, vectors, errors = refined.roots, vectors[:, refined.sources], refined.errors
    index = order(values)
    return Eigen(
        speed=float(speed),
        eigenvalues=values[index],
        shapes=_normalise(vectors[:, index]),
        state_names=system.state_names,
        root_errors=None if errors is None else errors[index],
        missed_growing_roots=missed,
        neutral_tolerances=tolerances[index],
    )

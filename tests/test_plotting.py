"""Figures: properties a wrong figure would violate.

Unstable must be visibly red whatever its margin, zeta* is on every map, the
root locus is in Hz with arrows the way of increasing speed, thirteen theories
are thirteen distinct styles all in view, the phase is unwrapped, each figure
names its case, and a map draws one image (not 10^6 cells) with a legend at a
fixed place.
"""

from __future__ import annotations

import dataclasses
import inspect
import os
from pathlib import Path
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv, to_rgba
from matplotlib.image import AxesImage
from matplotlib.text import Text

from lgdyn import ParameterError, Sweep, eigen_analysis, plotting, root_locus, stability_map
from lgdyn.analysis import CriterionStudy, CriticalSpeeds, RootLocus, StabilityMap
from lgdyn.analysis.compare import THEORIES
from lgdyn.analysis.criterion_study import ForceAmplitudeStudy
from lgdyn.analysis.critical_speed import Crossing
from lgdyn.analysis.delay import DelayStudy
from lgdyn.analysis.frequency_response import YawResponse
from lgdyn.analysis.spectrum import MARGINAL, STABLE, STATUS_CODES, UNSTABLE
from lgdyn.analysis.studies import TheoryMaps
from lgdyn.plotting import style
from tests.conftest import somieski

CASE = "Test gear (2024); gear.torsional_damping=0"
ZETA_STAR = plotting.CRITERION_DAMPING_RATIO


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    matplotlib.pyplot.close("all")


def _red(rgba: tuple[float, ...]) -> bool:
    """A clear red: hue within 25 deg of red, saturated (not near white), not near black."""
    hue, saturation, value = rgb_to_hsv(np.asarray(rgba[:3]))
    return bool(min(hue, 1.0 - hue) < 25.0 / 360.0 and saturation > 0.5 and value > 0.35)


def _blue_or_white(rgba: tuple[float, ...]) -> bool:
    r, g, b = rgba[:3]
    return b >= r and b >= g - 0.05


def _texts(ax) -> str:
    figure = ax.get_figure(root=True)
    figure.canvas.draw()
    return "\n".join(t.get_text() for t in figure.findobj(Text))


def _status(growth: np.ndarray) -> np.ndarray:
    """The map's classification of growth rates with neutral roots at 0."""
    return np.where(growth > 0.0, STATUS_CODES[UNSTABLE], np.where(
        growth == 0.0, STATUS_CODES[MARGINAL], STATUS_CODES[STABLE])).astype(np.int8)


def _map(**values: object) -> StabilityMap:
    """A :class:`StabilityMap` from its arrays and the status codes they imply."""
    values["status"] = _status(np.asarray(values["max_growth_rate"]))
    return StabilityMap(**values)  # type: ignore[arg-type]


def _synthetic_map(zeta: np.ndarray, growth: np.ndarray | None = None) -> StabilityMap:
    nx, ny = zeta.shape
    growth = -zeta if growth is None else growth
    return _map(x=Sweep("speed", np.linspace(2.0, 100.0, nx)),
                y=Sweep("gear.caster", np.linspace(0.02, 0.2, ny)),
                x_unit="m/s", y_unit="m", speed=None, max_growth_rate=growth,
                min_damping_ratio=zeta, least_damped_frequency_hz=np.full_like(zeta, 50.0))


def _readme_like_map() -> StabilityMap:
    """Stable up to +0.3 and a small unstable pocket reaching -0.0008, as the README's map."""
    v, c = np.meshgrid(np.linspace(0.0, 1.0, 60), np.linspace(-1.0, 1.0, 50), indexing="ij")
    zeta = 0.3 * (1.0 - v) ** 4 - 0.0008 * np.clip(1.0 - ((1.0 - v) / 0.15) ** 2 - c**2, 0, None)
    zeta = np.where(zeta < 0.0, zeta, np.maximum(zeta, 1e-5))
    return _synthetic_map(zeta)


# ------------------------------------------------------------------------------ maps


def test_map_colours_are_centred_on_zero_and_every_unstable_point_is_red() -> None:
    result = _readme_like_map()
    zeta = result.min_damping_ratio
    assert zeta.min() == pytest.approx(-0.0008, rel=1e-3) and zeta.max() > 0.29
    ax = plotting.stability_map_plot(result)
    image = next(a for a in ax.get_children() if isinstance(a, AxesImage))
    norm, cmap = image.norm, image.cmap
    assert norm(0.0) == pytest.approx(0.5)
    assert _red(cmap(norm(zeta.min())))
    least_unstable = zeta[zeta < 0.0].max()  # about -1e-7: the palest red there is
    assert -1e-5 < least_unstable < 0.0
    assert _red(cmap(norm(least_unstable)))
    for value in (zeta[zeta > 0.0].min(), 0.05, zeta.max()):
        assert _blue_or_white(cmap(norm(value))), value
    # the colour bar spans the data, so the worst point is at its red end
    assert norm.vmin == pytest.approx(zeta.min()) and norm.vmax == pytest.approx(zeta.max())


def test_growth_rate_map_is_red_where_positive() -> None:
    result = _readme_like_map()
    ax = plotting.stability_map_plot(result, variable="max_growth_rate")
    image = next(a for a in ax.get_children() if isinstance(a, AxesImage))
    growth = result.max_growth_rate
    assert _red(image.cmap(image.norm(growth.max())))
    assert _red(image.cmap(image.norm(growth[growth > 0].min())))
    assert _blue_or_white(image.cmap(image.norm(growth.min())))


def test_real_map_worst_point_is_red_and_criterion_drawn() -> None:
    result = stability_map(somieski(), Sweep.linspace("speed", 60.0, 100.0, 30),
                           Sweep.linspace("gear.caster", 0.02, 0.2, 25))
    assert 0.0 < result.unstable_fraction < 0.5
    ax = plotting.stability_map_plot(result)
    image = next(a for a in ax.get_children() if isinstance(a, AxesImage))
    i, j = np.unravel_index(np.argmin(result.min_damping_ratio), result.min_damping_ratio.shape)
    drawn = image.get_array()[j, i]  # the image is (y, x)
    assert drawn == result.min_damping_ratio[i, j]
    assert _red(image.cmap(image.norm(drawn)))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(f"zeta* = {ZETA_STAR:.4f}" in label for label in labels)
    assert any("stability boundary" in label for label in labels)


def test_criterion_line_is_drawn_where_reached_and_named_where_not() -> None:
    reached = _readme_like_map()
    ax = plotting.stability_map_plot(reached)
    levels = [list(c.levels) for c in ax.collections if hasattr(c, "levels")]
    assert [ZETA_STAR] in levels and [0.0] in levels
    never = _synthetic_map(np.full((5, 4), 0.5))  # all above zeta*, no boundary
    ax = plotting.stability_map_plot(never)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [f"criterion zeta* = {ZETA_STAR:.4f}: all points above"]
    assert "stable throughout" in ax.get_title()


def test_map_is_one_image_with_a_fixed_legend() -> None:
    ax = plotting.stability_map_plot(_readme_like_map())
    images = [a for a in ax.get_children() if isinstance(a, AxesImage)]
    assert len(images) == 1
    assert not [c for c in ax.collections if type(c).__name__ == "QuadMesh"]
    assert ax.get_legend()._loc != 0  # 0 is "best", which tests every cell


def test_uneven_axes_fall_back_to_a_mesh() -> None:
    result = _readme_like_map()
    uneven = _map(x=Sweep("speed", np.geomspace(2.0, 100.0, result.x.values.size)),
                  y=result.y, x_unit="m/s", y_unit="m", speed=None,
                  max_growth_rate=result.max_growth_rate,
                  min_damping_ratio=result.min_damping_ratio,
                  least_damped_frequency_hz=result.least_damped_frequency_hz)
    ax = plotting.stability_map_plot(uneven)
    mesh = [c for c in ax.collections if type(c).__name__ == "QuadMesh"]
    assert len(mesh) == 1 and _red(mesh[0].cmap(mesh[0].norm(uneven.min_damping_ratio.min())))


def test_marginal_cells_get_their_own_colour() -> None:
    base = _readme_like_map()
    growth = base.max_growth_rate.copy()
    growth[3, 4] = 0.0  # a neutral root, as the map reports one
    result = dataclasses.replace(base, max_growth_rate=growth, status=_status(growth))
    ax = plotting.stability_map_plot(result)
    images = [a for a in ax.get_children() if isinstance(a, AxesImage)]
    assert len(images) == 2
    overlay = images[1].get_array()
    assert overlay.count() == 1 and not overlay.mask[4, 3]
    assert to_rgba(images[1].cmap(images[1].norm(1.0))) == to_rgba(style.MARGINAL_COLOUR)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "marginal (neutral mode)" in labels
    ax = plotting.stability_map_plot(base)
    assert len([a for a in ax.get_children() if isinstance(a, AxesImage)]) == 1


def test_theory_maps_count_the_stable_theories() -> None:
    x, y = np.linspace(-1.0, 1.0, 6), np.linspace(0.1, 1.0, 5)
    growth = np.stack([np.broadcast_to(-(x[:, None] - shift), (6, 5)) for shift in
                       np.linspace(-0.5, 0.5, len(THEORIES))])
    result = TheoryMaps(study="kinematic", names=THEORIES, x=x, y=y, growth=growth)
    ax = plotting.theory_maps_plot(result, case_label=CASE)
    mesh = next(c for c in ax.collections if type(c).__name__ == "QuadMesh")
    assert np.array_equal(mesh.get_array().reshape(5, 6), result.stable.sum(axis=0).T)
    handles = ax.get_legend().legend_handles
    pairs = {(h.get_color(), h.get_linestyle()) for h in handles}
    assert len(pairs) == len(THEORIES)


# ------------------------------------------------------------------------------ root locus


def _moving_locus() -> RootLocus:
    """A pair moving right and up with speed, and a real root moving left."""
    speeds = np.linspace(10.0, 50.0, 41)
    pair = 2 * np.pi * ((-5.0 + 0.2 * (speeds - 10.0)) + 1j * (40.0 + 0.1 * speeds))
    real = 2 * np.pi * (-10.0 - 0.5 * speeds) + 0j
    return RootLocus(speeds=speeds, eigenvalues=np.stack([pair, pair.conj(), real], axis=1))


def test_root_locus_is_in_hz_with_arrows_for_increasing_speed_and_zeta_star() -> None:
    result = _moving_locus()
    ax = plotting.root_locus_plot(result, case_label=CASE)
    assert "Hz" in ax.get_xlabel() and "Hz" in ax.get_ylabel()
    points = ax.collections[-1].get_offsets()
    upper = result.eigenvalues[result.eigenvalues.imag >= 0.0]
    assert np.allclose(np.sort(points[:, 0]), np.sort(upper.real / (2 * np.pi)))
    assert np.allclose(np.sort(points[:, 1]), np.sort(upper.imag / (2 * np.pi)))
    arrows = [a for a in ax.texts if getattr(a, "arrow_patch", None) is not None]
    assert len(arrows) >= 6
    for arrow in arrows:
        (x_head, y_head), (x_tail, _) = arrow.xy, arrow.xyann
        assert x_head > x_tail if y_head > 1.0 else x_head < x_tail
    rays = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
    (x0, x1), (y0, y1) = rays[0].get_xdata(), rays[0].get_ydata()
    assert (x1 - x0) / (y1 - y0) == pytest.approx(-ZETA_STAR / np.sqrt(1 - ZETA_STAR**2))
    assert CASE in _texts(ax)


def test_root_locus_of_a_real_gear_has_its_crossing_in_hz() -> None:
    result = root_locus(somieski(0.0), np.linspace(5.0, 40.0, 50))
    ax = plotting.root_locus_plot(result)
    top = ax.get_ylim()[1]
    hz = np.abs(result.eigenvalues.imag).max() / (2 * np.pi)
    assert hz < top < 1.3 * hz  # 50.6 Hz, not 318 rad/s


def test_eigen_plot_is_in_hz_and_labels_each_mode() -> None:
    result = eigen_analysis(somieski(), 80.0)
    ax = plotting.eigen_plot(result, case_label=CASE)
    x, y = ax.get_lines()[-1].get_data()
    upper = result.eigenvalues[result.eigenvalues.imag >= 0]
    assert np.allclose(np.sort(x), np.sort(upper.real) / (2 * np.pi))
    assert np.allclose(np.sort(y), np.sort(upper.imag) / (2 * np.pi))
    assert "53.69 Hz" in _texts(ax)


# ------------------------------------------------------------------------------ theories


def _comparison(names: tuple[str, ...]) -> SimpleNamespace:
    speeds = np.linspace(2.0, 100.0, 60)
    zeta = np.array([0.03 - 0.0004 * k * speeds / 10.0 for k in range(len(names))])
    zeta[0] = 1.0  # the rigid wheel's critically damped roots
    results = tuple(SimpleNamespace(crossings=(Crossing(50.0, 10.0, "destabilising"),)
                                    if k == 5 else ()) for k in range(len(names)))
    return SimpleNamespace(names=names, speeds=speeds, min_damping_ratio=zeta,
                           results=results)


def test_thirteen_theories_are_thirteen_distinct_styles_all_in_view() -> None:
    assert len(THEORIES) >= 13
    result = _comparison(THEORIES)
    ax = plotting.theory_comparison_plot(result, case_label=CASE)
    curves = [line for line in ax.get_lines() if line.get_label() in THEORIES]
    assert len(curves) == len(THEORIES)
    colour_dash = {(to_rgba(c.get_color()), c.get_linestyle()) for c in curves}
    colour_marker = {(to_rgba(c.get_color()), c.get_marker()) for c in curves}
    assert len(colour_dash) == len(THEORIES) and len(colour_marker) == len(THEORIES)
    low, high = ax.get_ylim()
    assert low < result.min_damping_ratio.min() and high > result.min_damping_ratio.max()
    assert CASE in _texts(ax)


def test_a_theory_keeps_its_style_across_figures() -> None:
    subset = ("string", "relaxation", "beam_on_foundation")
    styles = style.theory_styles(subset)
    full = style.theory_styles(THEORIES)
    assert styles["string"] == full["string"] and styles["relaxation"] == full["relaxation"]
    assert styles["beam_on_foundation"] not in full.values()


def test_yaw_response_phase_is_unwrapped_and_styles_distinct() -> None:
    names = tuple(n for n in THEORIES if n != "rigid")
    reduced = np.geomspace(0.01, 10.0, 200)
    delays = np.linspace(0.1, 2.0, len(names))
    side_force = np.array([1e5 / (1.0 + reduced * d) * np.exp(-1j * reduced * d)
                           for d in delays])
    result = YawResponse(names=names, speed=60.0, length=0.25, reduced_frequency=reduced,
                         side_force=side_force, aligning_moment=side_force)
    ax = plotting.yaw_response_plot(result, case_label=CASE)
    phase_ax = ax.get_figure(root=True).axes[1]
    lines = [line for line in phase_ax.get_lines() if len(line.get_xdata()) > 2]
    assert len(lines) == len(names)
    slowest = np.asarray(lines[-1].get_ydata(), dtype=float)
    assert slowest[-1] == pytest.approx(-np.degrees(20.0), rel=1e-9)  # -1146 deg, not wrapped
    assert np.all(np.diff(slowest) < 0.0)
    assert len({(line.get_color(), line.get_linestyle()) for line in lines}) == len(names)
    assert CASE in _texts(ax)


def test_phase_through_an_exact_zero_is_gapped_and_keeps_its_trend() -> None:
    reduced = np.linspace(0.1, 2.0, 39)
    factor = 1.0 - reduced  # real, changes sign at 1: the phase jumps by 180 deg there
    response = factor * np.exp(-1j * reduced)
    frequency, phase = plotting.theories._phase_curve(reduced, response)
    gap = np.flatnonzero(np.isnan(phase))
    assert gap.size == 1 and reduced[gap[0] - 1] < frequency[gap[0]] < reduced[gap[0]]
    finite = phase[np.isfinite(phase)]
    assert np.all(np.diff(finite) < 0.0)  # continues lagging across the zero


# ------------------------------------------------------------------------------ curves


def _critical_speeds() -> CriticalSpeeds:
    speeds = np.linspace(1.0, 100.0, 41)
    return CriticalSpeeds(start=1.0, stop=100.0,
                          crossings=(Crossing(15.26, 50.6, "destabilising"),
                                     Crossing(70.0, 52.0, "stabilising")),
                          eigen_solves=57, scan_speeds=speeds,
                          scan_max_growth_rate=np.sin(speeds / 20.0))


def test_critical_speeds_shade_exactly_the_unstable_interval() -> None:
    ax = plotting.critical_speeds_plot(_critical_speeds(), case_label=CASE)
    spans = [p for p in ax.patches if p.get_label() == "unstable speeds"]
    assert len(spans) == 1
    low, width = spans[0].get_x(), spans[0].get_width()
    assert low == pytest.approx(15.26) and low + width == pytest.approx(70.0)
    assert CASE in _texts(ax)


def test_marginal_and_unresolved_speeds_are_marked() -> None:
    result = dataclasses.replace(_critical_speeds(), marginal_speeds=(30.0,),
                                 unresolved_speeds=(80.0, 90.0), status_at_start=MARGINAL,
                                 stable_at_start=False)  # marginal: not stable, not unstable
    ax = plotting.critical_speeds_plot(result)
    spans = [p for p in ax.patches if p.get_label() == "unstable speeds"]
    assert [(s.get_x(), s.get_x() + s.get_width()) for s in spans] == [(15.26, 70.0)]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "marginal: a root touches zero" in labels and "not resolved by the search" in labels
    marginal = [line for line in ax.get_lines() if line.get_color() == style.MARGINAL_COLOUR]
    assert [line.get_xdata()[0] for line in marginal] == [30.0]


def test_a_gear_unstable_from_the_start_is_shaded_from_the_start() -> None:
    result = _critical_speeds()
    result = dataclasses.replace(result, crossings=result.crossings[1:],
                                 stable_at_start=False, status_at_start=UNSTABLE)
    ax = plotting.critical_speeds_plot(result)
    spans = [p for p in ax.patches if p.get_label() == "unstable speeds"]
    assert spans[0].get_x() == pytest.approx(1.0)
    assert spans[0].get_x() + spans[0].get_width() == pytest.approx(70.0)


def _delay_study() -> DelayStudy:
    exact = np.array([-1.0 + 5.0j, -1.0 - 5.0j])
    return DelayStudy(speed=60.0, orders=(1, 2), exact=exact,
                      taylor=(exact, np.append(exact, 40.0 + 0j)),
                      pade=(exact * (1 + 1e-6), exact * (1 + 1e-9)),
                      taylor_radius=(np.full(2, 1e-6), np.full(3, 1e-6)))


def _criterion_study() -> CriterionStudy:
    speeds = np.linspace(10.0, 80.0, 8)
    values = np.stack([np.stack([speeds * a]) for a in (1.0, 2.0)])
    values[0, 0, 2] = np.nan
    return CriterionStudy(parameter="gear.squared_damping", unit="N*m*s**2/rad**2",
                          criterion="decay", amplitudes=np.radians([2.0, 3.0]),
                          clearances=np.array([0.0]), speeds=speeds, values=values, curves=())


def _force_study() -> ForceAmplitudeStudy:
    speeds = np.linspace(10.0, 30.0, 5)
    shape = (2, 2, 5)
    force = np.arange(20.0).reshape(shape)
    return ForceAmplitudeStudy(parameter="gear.squared_damping", unit="N*m*s**2/rad**2",
                               initial_amplitude=np.radians(3.0),
                               stable_amplitudes=np.radians([0.43, 0.8]),
                               clearances=np.radians([0.0, 0.4]), speeds=speeds,
                               coefficient=force, torsion_amplitude=force,
                               side_force_amplitude=force, side_force_peak=force,
                               vertical_force_max=force + 100.0, vertical_force_min=force)


def test_force_amplitude_colour_follows_amplitude_and_dashes_follow_clearance() -> None:
    ax = plotting.force_amplitude_plot(_force_study())
    lines = ax.get_lines()
    assert lines[0].get_color() == lines[2].get_color() != lines[1].get_color()
    assert lines[0].get_linestyle() != lines[2].get_linestyle()


def test_criterion_study_marks_where_no_value_was_found() -> None:
    ax = plotting.criterion_study_plot(_criterion_study())
    crosses = [line for line in ax.get_lines() if line.get_marker() == "x"
               and len(line.get_xdata()) == 1]
    assert len(crosses) == 1 and crosses[0].get_xdata()[0] == pytest.approx(30.0)


def _every_plot() -> dict[str, tuple[object, ...]]:
    small = stability_map(somieski(), Sweep.linspace("speed", 60.0, 100.0, 6),
                          Sweep.linspace("gear.caster", 0.02, 0.2, 5))
    return {
        "stability_map_plot": (small,),
        "root_locus_plot": (_moving_locus(),),
        "eigen_plot": (eigen_analysis(somieski(), 80.0),),
        "critical_speeds_plot": (_critical_speeds(),),
        "critical_damping_plot": (SimpleNamespace(
            speeds=np.array([10.0, 20.0]), values=np.array([30.0, np.nan]), method="eigen",
            target_damping_ratio=ZETA_STAR, upper_limit=1e9, parameter="gear.torsional_damping",
            unit="N*m*s/rad"),),
        "criterion_study_plot": (_criterion_study(),),
        "delay_study_plot": (_delay_study(),),
        "theory_comparison_plot": (_comparison(THEORIES),),
        "yaw_response_plot": (YawResponse(
            names=("slip", "string"), speed=60.0, length=0.25,
            reduced_frequency=np.geomspace(0.1, 1.0, 5), side_force=np.ones((2, 5)) + 0j,
            aligning_moment=np.ones((2, 5)) + 0j),),
        "theory_maps_plot": (TheoryMaps(study="zero_caster", names=("slip", "string"),
                                        x=np.linspace(0.1, 1.0, 4), y=np.linspace(0.1, 1, 3),
                                        growth=np.linspace(-1, 1, 24).reshape(2, 4, 3)),),
        "force_amplitude_plot": (_force_study(),),
        "vertical_force_plot": (_force_study(),),
    }


#: Drawn by the ``time`` helper's ``time_history_plot``, which adds its case label itself.
NOT_OURS = {"time_history_plot"}


def test_every_plot_function_takes_and_shows_a_case_label() -> None:
    public = {name for name in plotting.__all__ if name.endswith("_plot")} - NOT_OURS
    cases = _every_plot()
    assert set(cases) == public
    for name, arguments in cases.items():
        function = getattr(plotting, name)
        parameter = inspect.signature(function).parameters["case_label"]
        assert parameter.kind is inspect.Parameter.POSITIONAL_OR_KEYWORD
        assert parameter.default is None
        ax = function(*arguments, case_label=CASE)
        assert CASE in _texts(ax), name
        matplotlib.pyplot.close("all")


def test_case_label_text_names_title_and_overrides() -> None:
    text = plotting.format_case_label("Somieski (1997) nose landing gear",
                                      ["gear.torsional_damping=0", " tire.relaxation_length=0.2 "])
    assert text == ("Somieski (1997) nose landing gear; gear.torsional_damping=0; "
                    "tire.relaxation_length=0.2")
    assert plotting.format_case_label("") == "untitled configuration"


def test_long_case_labels_wrap() -> None:
    label = "; ".join(f"tire.parameter_{k}=0" for k in range(12))
    ax = plotting.critical_speeds_plot(_critical_speeds(), case_label=label)
    lines = ax.get_title().splitlines()
    assert len(lines) >= 3 and max(len(line) for line in lines[1:]) <= style.CASE_LABEL_WIDTH
    assert " ".join(lines[1:]).replace("  ", " ") == label


# ------------------------------------------------------------------------------ saving


def test_save_figure_is_atomic_and_checks_its_path(tmp_path: Path) -> None:
    ax = plotting.critical_speeds_plot(_critical_speeds())
    path = plotting.save_figure(ax, tmp_path / "c.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.png"]
    assert not matplotlib.pyplot.get_fignums()
    # an ordinary file's mode, as the NetCDF beside it gets (not mkstemp's 0600)
    mask = os.umask(0o022)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask
    with pytest.raises(ParameterError, match="does not exist"):
        plotting.save_figure(plotting.critical_speeds_plot(_critical_speeds()),
                             tmp_path / "missing" / "c.png")
    assert not (tmp_path / "missing").exists()
    with pytest.raises(ParameterError, match="unknown figure format"):
        plotting.save_figure(plotting.critical_speeds_plot(_critical_speeds()),
                             tmp_path / "c.xyz")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.png"]
    assert not matplotlib.pyplot.get_fignums()
    svg = plotting.save_figure(plotting.critical_speeds_plot(_critical_speeds()),
                               tmp_path / "c.svg")
    assert svg.read_text(encoding="utf-8").lstrip().startswith("<?xml")


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root writes into read-only folders")
def test_save_figure_into_an_unwritable_folder_names_the_path(tmp_path: Path) -> None:
    target = tmp_path / "ro"
    target.mkdir()
    target.chmod(0o500)
    try:
        with pytest.raises(ParameterError, match="cannot write"):
            plotting.save_figure(plotting.critical_speeds_plot(_critical_speeds()),
                                 target / "c.png")
    finally:
        target.chmod(0o700)


def test_plot_lines_have_labels_only_where_they_mean_something() -> None:
    ax = plotting.theory_comparison_plot(_comparison(THEORIES))
    labelled = [line.get_label() for line in ax.get_lines()
                if not line.get_label().startswith("_")]
    assert sorted(labelled) == sorted(THEORIES)


# ------------------------------------------------------------------------------ the CLI

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.mark.parametrize("command", [
    ["map", "--x", "speed=60:100:6", "--y", "gear.caster=2 cm:20 cm:5"],
    ["root-locus", "--speeds", "5:40:12"],
    ["critical-speed", "--speeds", "5:40"],
])
def test_cli_figures_carry_the_title_and_overrides(tmp_path: Path, command: list[str]) -> None:
    from lgdyn.cli.main import main

    figure = tmp_path / "f.svg"  # matplotlib's SVG keeps each text in a comment
    argv = [command[0], str(EXAMPLES / "somieski_nlg.toml"), *command[1:],
            "--set", "gear.torsional_damping=40", "--png", str(figure)]
    assert main(argv) == 0
    text = figure.read_text(encoding="utf-8")
    assert "<!-- Somieski (1997) nose landing gear; gear.torsional_damping=40 -->" in text

"""Figures for the result objects.  Plot functions never compute.

Every ``*_plot`` function takes the result, an optional ``ax`` and a keyword
``case_label`` (:func:`format_case_label`: the configuration's title and the
overridden keys), drawn under the figure's title.
"""

from lgdyn.plotting.figures import (
    criterion_study_plot,
    critical_damping_plot,
    critical_speeds_plot,
    delay_study_plot,
    force_amplitude_plot,
    save_figure,
    time_history_plot,
    vertical_force_plot,
)
from lgdyn.plotting.locus import eigen_plot, root_locus_plot
from lgdyn.plotting.maps import stability_map_plot, theory_maps_plot
from lgdyn.plotting.style import CRITERION_DAMPING_RATIO, format_case_label
from lgdyn.plotting.theories import theory_comparison_plot, yaw_response_plot

__all__ = [
    "CRITERION_DAMPING_RATIO",
    "criterion_study_plot",
    "critical_damping_plot",
    "critical_speeds_plot",
    "delay_study_plot",
    "eigen_plot",
    "force_amplitude_plot",
    "format_case_label",
    "root_locus_plot",
    "save_figure",
    "stability_map_plot",
    "theory_comparison_plot",
    "theory_maps_plot",
    "time_history_plot",
    "vertical_force_plot",
    "yaw_response_plot",
]

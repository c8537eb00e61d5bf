"""Figures for the result objects.  Plot functions never compute."""

from lgdyn.plotting.figures import (
    criterion_study_plot,
    critical_damping_plot,
    critical_speeds_plot,
    delay_study_plot,
    eigen_plot,
    force_amplitude_plot,
    root_locus_plot,
    save_figure,
    stability_map_plot,
    theory_comparison_plot,
    theory_maps_plot,
    time_history_plot,
    vertical_force_plot,
    yaw_response_plot,
)

__all__ = [
    "criterion_study_plot",
    "critical_damping_plot",
    "critical_speeds_plot",
    "delay_study_plot",
    "eigen_plot",
    "force_amplitude_plot",
    "root_locus_plot",
    "save_figure",
    "stability_map_plot",
    "theory_comparison_plot",
    "theory_maps_plot",
    "time_history_plot",
    "vertical_force_plot",
    "yaw_response_plot",
]

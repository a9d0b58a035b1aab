"""Assessment metrics: pure, vectorised functions of SI time histories.

This module re-exports the metric library split over
:mod:`~fstcheck.assess.signal_tools` (RMS, filters, 2 m spatial statistic, :class:`Statistic`),
:mod:`~fstcheck.assess.wheel_rail` (Q/P, wheel-load reduction, wheelset lateral force, P),
:mod:`~fstcheck.assess.sperling` (Sperling W), :mod:`~fstcheck.assess.ride` (car-body
acceleration, GB 5599-85 average maximum, comfort N_MV), :mod:`~fstcheck.assess.weighting`
(Wb/Wc/Wd/Wk) and :mod:`~fstcheck.assess.vibration_level` (third octaves, VLz). Each function names
its source (standard and clause, or paper and equation) and the units of its arguments.
"""
from __future__ import annotations

from fstcheck.assess.ride import (AVERAGE_MAX_ACCELERATION_C, G, ComfortIndex, average_max_acceleration,
                                  average_max_acceleration_limit, car_body_acceleration, comfort_grade,
                                  comfort_index)
from fstcheck.assess.signal_tools import (Statistic, abs_max, bandpass, lowpass, rms, sliding_spatial_mean,
                                          spatial_grid_statistic, spatial_windows)
from fstcheck.assess.sperling import (SPERLING_BAND_HZ, SPERLING_GRADES, SperlingSegments, sperling,
                                      sperling_frequency_correction, sperling_from_lines, sperling_grade,
                                      sperling_segments, sperling_sinusoid)
from fstcheck.assess.vibration_level import (A0, BAND_WEIGHTS, THIRD_OCTAVE_NOMINAL_1_80, BandLevels,
                                             VibrationLevelMax, band_weights, third_octave_bands,
                                             third_octave_levels, vibration_level_from_bands,
                                             z_vibration_level, z_vibration_level_max)
from fstcheck.assess.weighting import WEIGHTING_PARAMETERS, apply_weighting, weighting_db, weighting_response
from fstcheck.assess.wheel_rail import (derailment_coefficient, wheel_load_reduction_rate,
                                        wheel_rail_vertical_force, wheelset_lateral_force,
                                        wheelset_lateral_force_limit)

__all__ = [
    # signal tools
    "Statistic", "rms", "abs_max", "lowpass", "bandpass", "spatial_windows", "spatial_grid_statistic",
    "sliding_spatial_mean",
    # wheel-rail
    "wheel_rail_vertical_force", "wheel_load_reduction_rate", "derailment_coefficient",
    "wheelset_lateral_force", "wheelset_lateral_force_limit",
    # Sperling
    "SPERLING_BAND_HZ", "SPERLING_GRADES", "SperlingSegments", "sperling_frequency_correction",
    "sperling_sinusoid", "sperling_from_lines", "sperling_segments", "sperling", "sperling_grade",
    # car body and comfort
    "G", "car_body_acceleration", "average_max_acceleration", "average_max_acceleration_limit",
    "AVERAGE_MAX_ACCELERATION_C", "ComfortIndex", "comfort_index", "comfort_grade",
    # weighting
    "WEIGHTING_PARAMETERS", "weighting_response", "weighting_db", "apply_weighting",
    # vibration level
    "A0", "THIRD_OCTAVE_NOMINAL_1_80", "BAND_WEIGHTS", "third_octave_bands", "band_weights",
    "third_octave_levels", "BandLevels", "vibration_level_from_bands", "z_vibration_level",
    "z_vibration_level_max", "VibrationLevelMax",
]

"""Time-domain solver of the vertical vehicle-track model."""
from fstcheck.solve.time.driver import (clamp_front, default_time_step, make_timeline, rear_margin,
                                        required_length, simulate, window_length)

__all__ = ["simulate", "default_time_step", "make_timeline", "required_length", "window_length", "clamp_front",
           "rear_margin"]

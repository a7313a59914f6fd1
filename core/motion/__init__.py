"""Motion within a machine's limits: the servo stream that a drive can execute.

* :mod:`.limits`: per-axis velocity, acceleration (and jerk) limits; what rounding the rows
  to the written decimals can add to their finite differences.
* :mod:`.check`: the limits as a consumer sees them, counted from the rows.
* :mod:`.path`: a polyline as the speed planner sees it (grid, derivatives, caps, stops).
* :mod:`.profile`: the time-optimal speed along it (forward and backward passes,
  :mod:`.topp_kernel`).
* :mod:`.servo`: the rows, one chord per servo period (the walk of
  :mod:`subtraj.core.walk.servo_kernel`), checked.
* :mod:`.corners`: what rounding a sharp corner inside a band gains over stopping at it.
"""

from subtraj.core.motion.check import LimitRatios, limit_ratios
from subtraj.core.motion.limits import AxisLimits, axis_limits, decimals_for, rounding_allowance
from subtraj.core.motion.path import PathGrid, path_grid, sharp_vertices
from subtraj.core.motion.profile import SpeedProfile, time_parameterise
from subtraj.core.motion.servo import ServoStream, servo_stream

__all__ = ["AxisLimits", "axis_limits", "decimals_for", "rounding_allowance", "LimitRatios",
           "limit_ratios", "PathGrid", "path_grid", "sharp_vertices", "SpeedProfile",
           "time_parameterise", "ServoStream", "servo_stream"]

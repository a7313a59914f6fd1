# the options of subtraj.gcode.settings.make_settings for this case
feed_mm_min: 600.0
period_s: 0.005
decimals: 4
corner_angle_deg: 55.0

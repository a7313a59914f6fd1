# the options of subtraj.gcode.settings.make_settings for this case
feed_mm_min: 120.0
period_s: 0.01

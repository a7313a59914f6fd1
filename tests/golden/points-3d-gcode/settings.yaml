# the options of subtraj.gcode.settings.make_settings for this case
feed_mm_min: 180.0
period_s: 0.02
decimals: 4

# the options of subtraj.gcode.settings.make_settings for this case
period_s: 0.01

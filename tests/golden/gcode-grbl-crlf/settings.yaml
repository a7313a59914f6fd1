# the options of subtraj.gcode.settings.make_settings for this case
profile: grbl
period_s: 0.02

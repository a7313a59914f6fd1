# subtraj machine profile: stock Grbl 1.1h (8-bit AVR, ATmega328P; reads at most 80 characters
# a line).  Set the planner model from your machine's `$$`: $11, $120-$122 and the baud rate.
name: grbl
description: Grbl 1.1h; blocks stream over serial, so the period is a planner block, not a servo tick.
period: 10ms            # ~100 blocks/s keeps the 16-block planner buffer fed over 115200 baud
max_feed: null          # the machine's $110-$112 limits apply inside Grbl anyway
max_velocity: 6000mm/min    # $110-$112 (a servo table keeps to it; Grbl applies it itself)
decimals: auto
max_line_length: 80     # Grbl's LINE_BUFFER_SIZE, after stripping
max_digits: 8           # Grbl's read_float keeps at most 8 significant digits
# exactly the G and M codes stock Grbl 1.1h accepts (gcode.c; M7 and M56 are compile-time
# options, off by default); tests/test_grbl.py checks them on Grbl itself
codes: [G0, G1, G2, G3, G4, G10, G17, G18, G19, G20, G21, G28, G28.1, G30, G30.1,
        G38.2, G38.3, G38.4, G38.5, G40, G43.1, G49, G53, G54, G55, G56, G57, G58, G59,
        G61, G80, G90, G91, G91.1, G92, G92.1, G93, G94,
        M0, M1, M2, M3, M4, M5, M8, M9, M30]
# codes CAM posts write that Grbl 1.1h refuses (error:20), named so that the refusal says so:
# a tool change (M6) and a tool length offset from the table (G43 Hn) must be taken out of
# the program (G43.1 Z.. is Grbl's own offset)
refuse: [G5, G41, G42, G43, G61.1, G64, G81, G82, G83, G90.1, G95, G96, G97, G98, G99,
         M6, M7, M48, M49, M56]
checksums: false        # '*' is not a G-code word for Grbl (error:1)
program_end: false      # Grbl streams blocks: M2/M30 are optional
# The planner model (planner.c): the blocks are chosen so that no join turns more than the
# speed there allows.  From `$$`:
junction_deviation: 0.01mm  # $11
accel: 500mm/s^2        # $120-$122 (one value, or [x, y, z])
lookahead: 16           # the planner's buffer (BLOCK_BUFFER_SIZE; 15 blocks queued at most)
baud: 115200            # the serial line (8N1)
block_rate: 400         # lines a second the 16 MHz AVR parses and plans (about 2.5 ms a line)
steps_per_mm: 250       # $100-$102: Grbl plans from block ends rounded to whole steps

# subtraj machine profile: Grbl 1.1 (8-bit AVR; reads at most 80 characters a line).
name: grbl
description: Grbl 1.1; blocks stream over serial, so the period is a planner block, not a servo tick.
period: 10ms            # ~100 blocks/s keeps the 16-block planner buffer fed over 115200 baud
max_feed: null          # the machine's $110-$112 limits apply inside Grbl anyway
decimals: auto
max_line_length: 80     # Grbl's LINE_BUFFER_SIZE, after stripping
max_digits: 8           # Grbl's read_float keeps at most 8 significant digits
codes: [G0, G1, G2, G3, G4, G10, G17, G18, G19, G20, G21, G28, G28.1, G30, G30.1,
        G38.2, G38.3, G38.4, G38.5, G40, G43.1, G49, G53, G54, G55, G56, G57, G58, G59,
        G61, G80, G90, G91, G91.1, G92, G92.1, G93, G94,
        M0, M1, M2, M30, M3, M4, M5, M7, M8, M9, M56]
refuse: [G64, G5, G90.1]
checksums: false        # '*' is not a G-code word for Grbl (error:1)
program_end: false      # Grbl streams blocks: M2/M30 are optional

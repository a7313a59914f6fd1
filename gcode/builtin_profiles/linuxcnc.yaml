# subtraj machine profile: LinuxCNC 2.9 (rs274ngc interpreter, trajectory planner, 1 ms servo).
name: linuxcnc
description: LinuxCNC with its default 1 ms servo thread; reads everything rs274ngc reads.
period: 1ms             # the servo period Ts (a CSV servo table has one row per period)
max_feed: null          # no cap beyond the program's own F words
# The machine's axes: set your own (the [JOINT_n]/[AXIS_x] MAX_VELOCITY and MAX_ACCELERATION
# of your INI). A servo table keeps every axis within them.
max_velocity: 100mm/s
decimals: auto          # enough for the chord and for the planner's kink test (see accel)
max_line_length: 252    # rs274ngc refuses longer lines: 'Command too long'
max_digits: null
codes: all
refuse: []
# How the planner wants its blocks (measured on LinuxCNC 2.9's planner, docs/machine.md):
block_periods: 2        # a block of one period runs at F/1.02 (TP_MIN_SEGMENT_CYCLES)
block_rate: 1000        # milltask hands over at most one motion command per servo period
lookahead: 50           # ARC_BLEND_OPTIMIZATION_DEPTH: it must be able to stop within them
accel: 1000mm/s^2       # each axis's; the planner's lookahead and kink test plan for it too
path_mode: G64 P{band} Q0   # before each run: blend within its share of the band, and Q0 so
                            # that the naive-CAM detector does not merge the blocks again
path_share: 0.5         # the planner's blending gets half of the band, the curve the rest
default_mode: G64       # what LinuxCNC is in where a program sets no path mode
checksums: false        # rs274ngc: "Bad character '*' used"
program_end: true       # rs274ngc: 'File ended with no percent sign or program end'

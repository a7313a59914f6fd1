# subtraj machine profile: LinuxCNC (rs274ngc interpreter, 1 ms servo thread).
name: linuxcnc
description: LinuxCNC with its default 1 ms servo period; reads everything rs274ngc reads.
period: 1ms
max_feed: null          # no cap beyond the program's own F words
decimals: auto          # enough digits that rounding changes a chord by < 0.1 %
max_line_length: 255    # rs274ngc's LINELEN
max_digits: null
codes: all
refuse: []

# subtraj machine profile: a generic ISO (Fanuc-style) controller.
name: generic
description: A cautious common subset for an unknown ISO 6983 controller.
period: 1ms
max_feed: null
decimals: auto
max_line_length: 128
max_digits: 10
codes: [G0, G1, G2, G3, G4, G9, G10, G15, G16, G17, G18, G19, G20, G21, G28, G30, G40,
        G43, G49, G52, G53, G54, G55, G56, G57, G58, G59, G61, G64, G68, G69,
        G80, G81, G82, G83, G84, G85, G86, G87, G88, G89, G90, G91, G92, G94, G98, G99,
        M0, M1, M2, M3, M4, M5, M6, M7, M8, M9, M30]
refuse: []
checksums: true         # RepRap-style '*NN' checksums are checked and accepted
program_end: true       # ISO 6983 programs end in M2 or M30

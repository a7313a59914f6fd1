"""Toolpath formats: readers of G-code (:mod:`.reader`) and point lists (:mod:`.points`) that
yield the pipeline's items, and writers of G-code (:mod:`.gcode_writer`) and CSV servo tables
(:mod:`.csv_writer`) that are its sinks.  Text streams in and out; no files, no terminals."""

"""The rs274ngc language as LinuxCNC 2.9 reads it: parameters, expressions, O-word control
flow and polar words, evaluated in front of the interpreter (:mod:`subtraj.gcode.language.stage`).
"""

"""The batch stage: CAM programs of many short runs, their windows in groups of flat arrays.

G-code in, G-code blocks at one feed out, the default conversion: :func:`.stage.convert_batched`
takes a group of runs through prepare, budget, fit, plan and proof in one compiled call a
stage and gives the writer one table of pieces per stretch of runs
(:class:`.pieces.PieceTable`), where :func:`subtraj.core.pipeline.convert` takes them window
by window.  The output is the same, byte for byte.
"""

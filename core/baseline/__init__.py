"""The baseline the paper compares against: NURBS interpolation (A9.1) walked by Newton or
Taylor steps (:mod:`.nurbs_fit`, :mod:`.nurbs_walk`, :mod:`.nurbs_sampler`), and the benchmark of
Figs. 5-6 (:mod:`.bench`)."""

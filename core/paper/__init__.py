"""The paper's reproduction on top of the product path: the error metrics of section 4
(:mod:`.metrics`), the simulated machine of section 5 (:mod:`.machine`), the sweeps behind
Figs. 7-10 (:mod:`.sweeps`) and the subdivision tensor M (:mod:`.tensor`)."""

"""The walk: fixed-chord sampling of a subdivided curve (section 3.2 of the paper).

:func:`~subtraj.core.walk.sampler.sample_fixed_chord` walks a whole curve,
:class:`~subtraj.core.walk.sampler.StepSampler` one compensated step at a time; both run the
kernel of :mod:`.kernel`, compiled by :mod:`.jit` for long walks.
"""

from subtraj.core.walk.sampler import Samples, StepSampler, sample_fixed_chord

__all__ = ["Samples", "StepSampler", "sample_fixed_chord"]

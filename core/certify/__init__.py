"""Certify: prove that each piece of output stays inside the band (:mod:`.check`, with the
Fréchet bound of :mod:`.frechet`), or refine the window until it does."""

from subtraj.core.certify.check import Verdict, certify, curve_check, refine, straight

__all__ = ["Verdict", "certify", "curve_check", "refine", "straight"]

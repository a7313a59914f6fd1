"""The feed limit: Eq. (1) of the paper, corrected, with an acceleration look-ahead
(:mod:`.limit`), on the curvature of the walked polyline (:mod:`.curvature`)."""

from subtraj.core.feed.limit import FeedProfile, limit_feed, limited_curve

__all__ = ["FeedProfile", "limit_feed", "limited_curve"]

"""Fixed-decimal number output: never ``%g`` (``1.23457e+06`` is not G-code)."""

from __future__ import annotations

__all__ = ["fixed", "feed_text", "FEED_RELATIVE"]

#: Generated F words are exact to this share of the feed.
FEED_RELATIVE = 1e-6


def fixed(value: float, decimals: int) -> str:
    """``value`` with exactly ``decimals`` digits after the point; ``-0`` becomes ``0``.

    >>> fixed(1234567.0, 3)
    '1234567.000'
    """
    text = f"{value:.{decimals}f}"
    if text.startswith("-") and not text.strip("-0."):
        text = text[1:]
    return text


def feed_text(feed: float, max_digits: int | None = None) -> str:
    """An F value: the fewest decimals (at least one) that keep it within 1e-6 of itself
    relative, or as many as ``max_digits`` digits allow.

    >>> feed_text(250.342326), feed_text(333.33), feed_text(600.0)
    ('250.3423', '333.33', '600.0')
    """
    integer = len(str(int(abs(feed))))
    most = 9 if max_digits is None else max(0, min(9, max_digits - integer))
    text = fixed(feed, min(1, most))
    for decimals in range(1, most + 1):
        text = fixed(feed, decimals)
        if abs(float(text) - feed) <= FEED_RELATIVE * abs(feed):
            break
    return text

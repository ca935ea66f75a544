"""Values of command-line options that more than one command takes, parsed (the commands'
modules import this one, not each other: `slosh sweep` does not load `slosh rao`'s machinery)."""

from __future__ import annotations

import math

from slosh_cli.errors import SloshInputError


def parse_headings(headings: str | None) -> list[float]:
    """``--headings`` ("0,45,90") as finite floats [deg]; SloshInputError otherwise."""
    if not headings:
        return []
    try:
        out = [float(h) for h in headings.split(",") if h.strip()]
    except ValueError:
        raise SloshInputError(
            f"--headings: {headings!r} is not a comma-separated list of degrees"
        ) from None
    if not all(math.isfinite(h) for h in out):
        raise SloshInputError(f"--headings: {headings!r} must be finite numbers")
    return out

"""Writing a figure: legible text whatever the fonts, an atomic PNG, the list of what was drawn.

* **Glyphs**: a case or tank name in a script the default font lacks (CJK: DejaVu Sans has no
  Han glyphs) made matplotlib warn once per glyph and draw empty boxes. :func:`save` gives each
  such text a fallback font that has the glyphs when one is installed (Noto Sans CJK, Source
  Han Sans, WenQuanYi, Droid Sans Fallback, IPA: matplotlib >= 3.6 takes a list of families
  glyph by glyph), else draws "?" for each missing glyph — quietly.
* **Atomic**: the PNG is written under a temporary name in its folder and renamed, so a run
  stopped while drawing (SIGTERM) or a full disk never leaves a truncated image; a signal
  between the rename and its record in :func:`drawn` is held until both are done (a PNG on
  disk is always one that was recorded).
* **What was drawn**: :func:`drawn` lists the files :func:`save` wrote since :func:`reset` — what
  ``slosh run`` records and reports when the plots are interrupted.
"""

from __future__ import annotations

import contextlib
import functools
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import font_manager
from matplotlib.text import Text

from slosh_cli.io import interrupts

#: Where the legend of a time history goes: a fixed corner. matplotlib's default ("best") tries
#: each of its positions against every vertex of every line (``Legend._find_best_position``):
#: with a 3-hour storm's 540 001 rows a line, 12.9 s of the 19.6 s its plots took
#: (docs/performance.md "The plots of a long run").
HISTORY_LEGEND = "upper right"
#: The points a drawn time history keeps at most (:func:`envelope`).
HISTORY_POINTS = 4000
#: Fonts with CJK (and many other) glyphs, tried in this order.
FALLBACK_FONTS = (
    "Noto Sans CJK JP",
    "Noto Sans CJK SC",
    "Source Han Sans",
    "WenQuanYi Zen Hei",
    "WenQuanYi Micro Hei",
    "Droid Sans Fallback",
    "IPAGothic",
    "AR PL UMing CN",
)
#: What a glyph no installed font has is drawn as.
MISSING = "?"

_DRAWN: list[Path] = []


def envelope(t, y, points: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The history (``t``, ``y``), both (n,), to draw: itself when n ≤ ``points`` (default
    :data:`HISTORY_POINTS`), else the smallest and the largest value of each of ``points`` / 2
    bins of consecutive samples, in their order (the min–max envelope: what a figure a few
    thousand pixels wide can show of a 3-hour storm's 540 001 rows, with every extreme kept).
    NaN counts as neither (a bin of NaN only is drawn as a gap)."""
    t, y = np.asarray(t), np.asarray(y)
    points = HISTORY_POINTS if points is None else points
    n, bins = len(y), max(1, points // 2)
    if n <= points:
        return t, y
    per = -(-n // bins)
    pad = per * bins - n
    yy = np.concatenate([y.astype(float), np.full(pad, np.nan)]).reshape(bins, per)
    nan = np.isnan(yy)
    lo = np.argmin(np.where(nan, np.inf, yy), axis=1)
    hi = np.argmax(np.where(nan, -np.inf, yy), axis=1)
    first = np.arange(bins) * per
    idx = np.stack([first + np.minimum(lo, hi), first + np.maximum(lo, hi)], axis=1).ravel()
    idx = idx[idx < n]
    return t[idx], y[idx]


def reset() -> None:
    """Forget the files drawn so far (:func:`drawn`)."""
    _DRAWN.clear()


def drawn() -> list[Path]:
    """The PNG files :func:`save` wrote since :func:`reset`, in order."""
    return list(_DRAWN)


@functools.lru_cache(maxsize=8)
def _charmap(path: str) -> frozenset[int]:
    from matplotlib.ft2font import FT2Font  # the font file's own character map

    return frozenset(FT2Font(path).get_charmap())


def _covered(family: str) -> frozenset[int] | None:
    """The code points of the installed font of ``family``, or None when it is not installed
    (matplotlib's lookup would fall back to another family)."""
    with contextlib.suppress(Exception):
        path = font_manager.findfont(family, fallback_to_default=False)
        return _charmap(path)
    return None


@functools.lru_cache(maxsize=1)
def _fallbacks() -> tuple[tuple[str, frozenset[int]], ...]:
    return tuple((f, c) for f in FALLBACK_FONTS if (c := _covered(f)) is not None)


def legible(text: Text) -> None:
    """Make ``text`` drawable without missing glyphs (module docstring)."""
    s = text.get_text()
    if not s or s.isascii() or "$" in s:
        return
    families = list(text.get_fontfamily())
    have = set()
    for fam in families:
        name = plt.rcParams.get(f"font.{fam}", [fam]) if fam in _GENERIC else [fam]
        for n in name:
            c = _covered(n)
            if c is not None:
                have |= c
                break
    missing = {ch for ch in s if ord(ch) not in have and not ch.isspace()}
    if not missing:
        return
    extra = [f for f, c in _fallbacks() if any(ord(ch) in c for ch in missing)]
    if extra:
        text.set_fontfamily([*families, *extra])
        for _, c in _fallbacks():
            have |= c
        missing = {ch for ch in missing if ord(ch) not in have}
    if missing:
        text.set_text("".join(MISSING if ch in missing else ch for ch in s))


_GENERIC = {"sans-serif", "serif", "monospace", "cursive", "fantasy"}


def save(fig, path, dpi: int = 110, tight: bool = True, rect=None) -> Path:
    """Write ``fig`` as the PNG ``path`` (module docstring), close it; returns the path.
    ``tight``: lay it out with ``tight_layout`` (within ``rect``, figure fractions (left,
    bottom, right, top), when given)."""
    path = Path(path)
    for t in fig.findobj(Text):
        legible(t)
    if tight:
        fig.tight_layout(rect=rect)
        # placed: without this, tight_layout leaves a placeholder layout engine, for which
        # savefig lays the whole figure out once more before drawing it (the same pixels)
        fig.set_layout_engine(None)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        with interrupts.deferred():  # a signal between the rename and the record waits
            os.replace(tmp, path)
            _DRAWN.append(path)
        interrupts.check()
    finally:
        plt.close(fig)
        with contextlib.suppress(OSError):
            tmp.unlink()
    return path

"""Writing a figure (slosh_cli/plots/output.py): the glyphs a font lacks drawn quietly, the PNG
written whole or not at all, and every PNG on disk listed by :func:`drawn` — the list ``slosh
run`` records when a signal stops its plots."""

from __future__ import annotations

import os
import signal
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pytest

from slosh_cli.io import interrupts
from slosh_cli.plots import output


@pytest.fixture
def no_signal():
    interrupts.reset()
    output.reset()
    yield
    interrupts.reset()
    output.reset()


def _figure(title: str = "t"):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_title(title)
    return fig


def test_a_signal_at_the_rename_leaves_a_recorded_png(tmp_path, monkeypatch, no_signal):
    """SIGTERM delivered just as the PNG is renamed into place (the handler runs between two
    bytecodes): the KeyboardInterrupt comes once the file is recorded, so a PNG on disk is in
    :func:`drawn` (it was not: `slosh run` recorded no plot for the PNG that existed)."""
    real = os.replace

    def replace_then_signal(src, dst):
        real(src, dst)
        interrupts._handler(signal.SIGTERM, None)

    monkeypatch.setattr(os, "replace", replace_then_signal)
    path = tmp_path / "a.png"
    with pytest.raises(KeyboardInterrupt):
        output.save(_figure(), path)
    assert path.is_file() and output.drawn() == [path]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_a_signal_while_drawing_leaves_nothing(tmp_path, monkeypatch, no_signal):
    """SIGTERM while the image is rendered: no PNG, no temporary file, nothing recorded."""

    def savefig_then_signal(self, *a, **k):
        interrupts._handler(signal.SIGTERM, None)

    monkeypatch.setattr(plt.Figure, "savefig", savefig_then_signal)
    with pytest.raises(KeyboardInterrupt):
        output.save(_figure(), tmp_path / "a.png")
    assert list(tmp_path.iterdir()) == [] and output.drawn() == []


def test_glyphs_the_font_lacks_are_drawn_quietly(tmp_path, no_signal):
    """A Han title (DejaVu Sans has none): no glyph warning, the PNG written."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        output.save(_figure("試験: 貨物"), tmp_path / "cjk.png")
    assert (tmp_path / "cjk.png").is_file()
    assert not [w for w in caught if "Glyph" in str(w.message)], [str(w.message) for w in caught]


@pytest.mark.parametrize("n", [10, 4000, 4001, 7919, 540_001])
def test_the_envelope_of_a_long_history_keeps_every_bins_extremes_in_order(n):
    """``envelope`` (the drawn time histories): a history of at most ``HISTORY_POINTS`` rows is
    drawn whole; a longer one as the smallest and largest value of each bin of consecutive
    samples (checked against the bins computed here one by one), in time order, so that its
    largest and smallest values, and every bin's, are on the drawn line."""
    rng = np.random.default_rng(n)
    t = np.arange(n) * 0.02
    y = np.cumsum(rng.normal(size=n))
    y[n // 3] = 1e3  # a spike the line must reach
    te, ye = output.envelope(t, y)
    if n <= output.HISTORY_POINTS:
        assert te is t and ye is y
        return
    assert len(te) <= output.HISTORY_POINTS and np.all(np.diff(te) > 0)
    assert ye.max() == y.max() == 1e3 and ye.min() == y.min()
    bins = output.HISTORY_POINTS // 2
    per = -(-n // bins)
    for b in range(0, -(-n // per)):
        seg = y[b * per : (b + 1) * per]
        sel = (te >= t[b * per]) & (te <= t[min((b + 1) * per, n) - 1])
        assert set(ye[sel]) == {seg.min(), seg.max()}
    assert np.all(np.isin(ye, y)) and np.all(np.isin(te, t))


def test_the_envelope_draws_a_gap_for_a_bin_of_nan_only():
    n = 10_000
    t = np.arange(n, dtype=float)
    y = np.sin(t / 50.0)
    y[2000:2600] = np.nan  # a diverged stretch: NaN in, NaN out (a gap); NaN beside values: ignored
    te, ye = output.envelope(t, y)
    assert np.isnan(ye).any() and np.nanmax(ye) == np.nanmax(y) and np.nanmin(ye) == np.nanmin(y)
    assert not np.isnan(ye[(te < 1990) | (te > 2610)]).any()


def _panels(layout=None):
    fig, axes = plt.subplots(2, 2, figsize=(6, 4), layout=layout)
    for i, ax in enumerate(axes.flat):
        ax.plot(np.linspace(0, 1, 50), np.sin(np.linspace(0, 7 * (i + 1), 50)), label=f"c{i}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"signal {i} [m]")
        ax.legend(loc="upper right")
    fig.suptitle("panels")
    return fig


@pytest.mark.parametrize("tight", [True, False])
def test_save_draws_a_figure_once_with_matplotlibs_pixels(tmp_path, monkeypatch, no_signal,
                                                          tight):  # fmt: skip
    """:func:`output.save` lays a figure out and draws it once (``tight_layout`` left a
    placeholder layout engine behind, for which ``savefig`` ran a whole layout pass of the
    figure before drawing it: 0.1 s of a plot's 0.3 s), and its PNG is pixel for pixel the one
    matplotlib's own ``tight_layout()`` + ``savefig`` writes; a figure with its own layout
    engine (constrained, ``tight=False``: the modes plot) keeps it."""
    from matplotlib.figure import Figure
    from matplotlib.image import imread

    layout = None if tight else "constrained"
    ref = _panels(layout)
    if tight:
        ref.tight_layout()
    ref.savefig(tmp_path / "ref.png", dpi=110, format="png")
    plt.close(ref)
    draws = []
    real = Figure.draw
    monkeypatch.setattr(Figure, "draw", lambda self, r: (draws.append(1), real(self, r))[1])
    path = output.save(_panels(layout), tmp_path / "ours.png", tight=tight)
    assert np.array_equal(imread(path), imread(tmp_path / "ref.png"))
    assert len(draws) == (1 if tight else 2)  # constrained: its layout pass, then the drawing

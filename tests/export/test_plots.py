"""The figures' own choices: plain-text log tick labels, and PNGs of the same pixels.

Log axes are labelled as matplotlib labels them (10^2, 2x10^0), with the power
in Unicode superscripts instead of mathtext (export.plots._PlainLogFormatter);
the PNGs are deflated at zlib level 3 instead of Pillow's default 6, which
must change no pixel.
"""

from __future__ import annotations

import io

import numpy as np
from matplotlib.figure import Figure
from PIL import Image

import export.plots as plots


def _labels(lo: float, hi: float, minor: bool = False) -> list[str]:
    """The labels a drawn log axis from lo to hi shows (its ticks in view), in order."""
    fig = Figure()
    ax = fig.add_subplot()
    ax.plot([lo, hi], [0.0, 1.0])
    ax.set_xscale("log")
    plots._plain_log_ticks(ax.xaxis)
    ax.set_xlim(lo, hi)
    fig.canvas.draw()
    axis = ax.xaxis
    locs = axis.get_minorticklocs() if minor else axis.get_majorticklocs()
    fmt = axis.get_minor_formatter() if minor else axis.get_major_formatter()
    drawn = {t.get_text() for t in (axis.get_minorticklabels() if minor
                                    else axis.get_majorticklabels())}
    out = [lab for x, lab in zip(locs, fmt.format_ticks(locs), strict=True)
           if lo <= x <= hi and lab]
    assert set(out) <= drawn  # what the figure shows
    return out


def test_decades_are_ten_to_a_superscript_power():
    assert _labels(1e-2, 1e3) == ["10\u207b\u00b2", "10\u207b\u00b9", "10\u2070", "10\u00b9",
                                  "10\u00b2", "10\u00b3"]


def test_the_labels_are_matplotlibs_own_without_mathtext():
    # matplotlib's label of 1000 on a log axis is "$\mathdefault{10^{3}}$"; ours is 10³.
    f = plots._PlainLogFormatter()
    fig = Figure()
    ax = fig.add_subplot()
    ax.set_xscale("log")
    ax.set_xlim(1e2, 1e4)
    f.set_axis(ax.xaxis)
    assert f(1e3) == "10\u00b3"
    assert f(1e-12) == "10\u207b\u00b9\u00b2"


def test_labelled_minor_ticks_carry_their_mantissa():
    # Less than a decade: matplotlib labels some minor ticks, as 2x10^0 and so on.
    minor = _labels(1.5, 9.0, minor=True)
    assert minor and all("\u00d710\u2070" in m and "$" not in m for m in minor)
    assert "2\u00d710\u2070" in minor


def test_a_label_it_cannot_write_stays_mathtext(monkeypatch):
    from matplotlib.ticker import LogFormatterSciNotation

    monkeypatch.setattr(LogFormatterSciNotation, "__call__",
                        lambda self, x, pos=None: r"$\mathdefault{10^{\frac{1}{2}}}$")
    assert plots._PlainLogFormatter()(3.0) == r"$\mathdefault{10^{\frac{1}{2}}}$"


def test_the_png_has_the_pixels_of_pillows_default_level():
    fig = Figure(figsize=(3.0, 2.0))
    ax = fig.add_subplot()
    x = np.linspace(0.0, 10.0, 200)
    ax.plot(x, np.sin(x), label="sin")
    ax.legend()
    ours = plots._png(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=plots._DPI, metadata={"Software": None})
    with Image.open(io.BytesIO(ours)) as a, Image.open(buf) as b:
        assert a.size == b.size
        assert np.array_equal(np.asarray(a), np.asarray(b))
    assert ours != buf.getvalue()  # deflated at another level: other bytes, same pixels

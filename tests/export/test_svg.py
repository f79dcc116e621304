"""SVG gore drawings: true scale in mm, hairlines, texts inside the viewBox (chromium)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from envelope.errors import InputError
from export.svg import svg_text
from gores import cut_gores
from gores.drawing import DrawingInfo
from tests.export.shop_checks import check_notched, check_svg
from tests.helpers import written
from tests.shapes import LOPSIDED, PATTERNS, SPHERE, make

NS = {"svg": "http://www.w3.org/2000/svg"}


def points(text: str) -> np.ndarray:
    return np.array([[float(v) for v in pair.split(",")] for pair in text.split()])


@pytest.mark.parametrize("name", sorted(PATTERNS))
def test_svg_is_true_scale_in_mm_and_opens_on_the_gore(tmp_path, name):
    p = make(name)
    text = svg_text(p, DrawingInfo("m", "3", gore_index=1), laser=True)
    check_svg(text)
    root = ET.fromstring(text)
    vb = [float(v) for v in root.get("viewBox").split()]
    groups = {g.get("id"): g for g in root.findall("svg:g", NS)}
    assert {"CUT", "SEAL", "STATIONS", "TEXT"} <= set(groups)
    xy = points(groups["CUT"].find("svg:polygon", NS).get("points"))
    check_notched(xy * [1.0, -1.0], p, tol=1e-3)  # 1 um rounding
    assert groups["CUT"].get("stroke") == "#ff0000"  # pure RGB red: cut
    assert float(groups["CUT"].get("stroke-width")) == 0.025
    # the view opens on the gore: its top edge 2 mm below the top of the view, or below
    # the end names (at most 25 mm text centred on the centre line) on a narrow gore
    gap = xy[:, 1].min() - vb[1]
    assert 2.0 - 1e-3 <= gap <= 2.0 + 25.0
    assert vb[0] < xy[:, 0].min() and vb[0] + vb[2] > xy[:, 0].max()
    for line in groups["SEAL"].findall("svg:polyline", NS):
        np.testing.assert_allclose(np.abs(points(line.get("points"))[:, 1]),
                                   p.outline_half_width * 1000.0, atol=5e-4)
    texts = [t.text for t in groups["TEXT"].findall("svg:text", NS)]
    assert f"m - GORE {1:0{len(str(p.count))}d} OF {p.count} - REVISION 3" in texts


def test_two_writes_give_identical_bytes(tmp_path):
    p = cut_gores(LOPSIDED.meridian, count=9, seam_allowance=0.01)
    a = written(tmp_path / "a.svg", svg_text(p)).read_bytes()
    b = written(tmp_path / "b.svg", svg_text(p)).read_bytes()
    assert a == b


@pytest.mark.parametrize(("kw", "word"), [
    (dict(stroke_width=0.0), "stroke_width"),
    (dict(stroke_width=1.0), "stroke_width"),
    (dict(info=DrawingInfo(gore_index=99)), "gore_index"),
])
def test_bad_options_raise(kw, word):
    p = cut_gores(SPHERE.meridian, count=12)
    with pytest.raises(InputError, match=word):
        svg_text(p, **kw)
    with pytest.raises(InputError, match="not a GorePattern"):
        svg_text(None)  # type: ignore[arg-type]


def test_points_text_is_each_numbers_own():
    """The points written at once (export.svg._points) are each number by _f: negative
    zeros, values that round to them, large and negative values."""
    from export.svg import _f, _points

    rng = np.random.default_rng(3)
    xy = np.concatenate([
        [[0.0, -0.0], [-0.0, 0.0], [-4e-4, 4e-4], [-5e-4, 5e-4], [-5.0001e-4, 4.9999e-4],
         [-100.0, 100.0], [-10.0004, 1e6], [123.4565, -0.0004]],
        rng.normal(0.0, 1e-3, (200, 2)), rng.normal(0.0, 1e3, (200, 2))])
    assert _points(xy) == " ".join(f"{_f(x)},{_f(-y)}" for x, y in xy)

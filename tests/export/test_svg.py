"""SVG gore drawings: true scale in mm, outline geometry, determinism, bad input."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from envelope.errors import InputError
from export.dxf import station_label
from export.svg import write_svg
from gores.pattern import cut_gores
from tests.gores.test_pattern import LOPSIDED, SPHERE

NS = {"svg": "http://www.w3.org/2000/svg"}
CASES = [
    (SPHERE, dict(count=12, seam_allowance=0.05, base_fitting_radius=0.3,
                  apex_fitting_radius=0.6)),
    (LOPSIDED, dict(count=40, width="chord", seam_allowance=0.004, station_spacing=0.25)),
]


def points(text: str) -> np.ndarray:
    return np.array([[float(v) for v in pair.split(",")] for pair in text.split()])


@pytest.mark.parametrize(("shape", "kw"), CASES)
def test_svg_is_true_scale_in_mm(tmp_path, shape, kw):
    p = cut_gores(shape.meridian, **kw)
    root = ET.parse(write_svg(p, tmp_path / "gore.svg", gore_index=1)).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    w, h = root.get("width"), root.get("height")
    assert w.endswith("mm") and h.endswith("mm")
    # 3 decimals in mm: the true size to half a micrometre
    assert float(w[:-2]) == pytest.approx(p.length * 1000.0, abs=5e-4)
    assert float(h[:-2]) == pytest.approx(p.cut_width * 1000.0, abs=5e-4)
    vb = [float(v) for v in root.get("viewBox").split()]
    assert vb[2:] == [float(w[:-2]), float(h[:-2])]
    assert vb[0] == 0.0 and vb[1] == pytest.approx(-0.5 * vb[3], abs=1e-3)
    groups = {g.get("id"): g for g in root.findall("svg:g", NS)}
    assert set(groups) == {"CUT", "SEAL", "STATIONS", "TEXT"}
    cut = groups["CUT"].findall("svg:polygon", NS)
    assert len(cut) == 1
    xy = points(cut[0].get("points"))
    expected = p.cut_outline * [1000.0, -1000.0]  # SVG y points down
    np.testing.assert_allclose(xy, expected, rtol=0, atol=5e-4)
    assert xy[:, 0].min() == 0.0 and xy[:, 0].max() == float(w[:-2])
    assert np.abs(xy[:, 1]).max() == pytest.approx(0.5 * float(h[:-2]), abs=1e-3)
    seal = groups["SEAL"].findall("svg:polyline", NS)
    assert len(seal) == 2
    for line in seal:
        np.testing.assert_allclose(np.abs(points(line.get("points"))[:, 1]),
                                   p.outline_half_width * 1000.0, atol=5e-4)
    ticks = groups["STATIONS"].findall("svg:line", NS)
    assert len(ticks) == int(np.count_nonzero(p.station_half_width > 0))
    texts = [t.text for t in groups["TEXT"].findall("svg:text", NS)]
    assert f"GORE 1 OF {p.count}" in texts
    assert [station_label(float(s)) for s in p.station_s] == texts[:p.station_s.size]


def test_two_writes_give_identical_bytes(tmp_path):
    p = cut_gores(LOPSIDED.meridian, count=9, seam_allowance=0.01)
    a = write_svg(p, tmp_path / "a.svg").read_bytes()
    b = write_svg(p, tmp_path / "b.svg").read_bytes()
    assert a == b


@pytest.mark.parametrize(("kw", "word"), [
    (dict(stroke_width=0.0), "stroke_width"),
    (dict(text_height=float("nan")), "text_height"),
    (dict(gore_index=99), "gore_index"),
])
def test_bad_options_raise_and_write_nothing(tmp_path, kw, word):
    p = cut_gores(SPHERE.meridian, count=12)
    with pytest.raises(InputError, match=word):
        write_svg(p, tmp_path / "bad.svg", **kw)
    with pytest.raises(InputError, match="not a GorePattern"):
        write_svg(None, tmp_path / "bad.svg")  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []

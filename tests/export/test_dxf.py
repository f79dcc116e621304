"""DXF gore drawings: audit, units, layers, true size in mm, determinism, bad input."""

from __future__ import annotations

import ezdxf
import numpy as np
import pytest
from ezdxf import bbox

from envelope.errors import InputError
from export.dxf import station_label, write_dxf
from gores.pattern import cut_gores
from tests.gores.test_pattern import LOPSIDED, SPHERE

PATTERNS = {
    "sphere": dict(meridian=SPHERE.meridian, count=12, seam_allowance=0.05,
                   base_fitting_radius=0.3, apex_fitting_radius=0.6),
    "sphere-poles": dict(meridian=SPHERE.meridian, count=3, seam_allowance=0.2, width="chord"),
    "lopsided": dict(meridian=LOPSIDED.meridian, count=40, seam_allowance=0.004,
                     apex_fitting_radius=0.02, station_spacing=0.25),
}


def make(name: str):
    kw = dict(PATTERNS[name])
    return cut_gores(kw.pop("meridian"), **kw)


@pytest.mark.parametrize("name", sorted(PATTERNS))
def test_dxf_audits_clean_and_has_true_size_in_mm(tmp_path, name):
    p = make(name)
    path = write_dxf(p, tmp_path / "gore.dxf", gore_index=2)
    doc = ezdxf.readfile(path)
    auditor = doc.audit()
    assert not auditor.has_errors
    assert doc.header["$INSUNITS"] == 4
    assert doc.header["$MEASUREMENT"] == 1
    assert {"CUT", "SEAL", "STATIONS", "TEXT"} <= {layer.dxf.name for layer in doc.layers}
    msp = doc.modelspace()
    cut = msp.query("LWPOLYLINE[layer=='CUT']")
    assert len(cut) == 1 and cut[0].closed
    ext = bbox.extents(cut)
    assert ext.extmin.x == pytest.approx(0.0, abs=1e-9)
    assert ext.extmax.x == pytest.approx(p.length * 1000.0, rel=1e-12)
    assert ext.extmax.y == pytest.approx(p.cut_width * 500.0, rel=1e-12)
    assert ext.extmin.y == pytest.approx(-p.cut_width * 500.0, rel=1e-12)
    pts = np.array([v[:2] for v in cut[0].get_points("xy")])
    np.testing.assert_allclose(pts, p.cut_outline * 1000.0, rtol=0, atol=1e-9)
    seal = msp.query("LWPOLYLINE[layer=='SEAL']")
    assert len(seal) == 2 and not any(e.closed for e in seal)
    ys = sorted(float(np.max(np.abs([v[1] for v in e.get_points("xy")]))) for e in seal)
    assert ys == pytest.approx([p.max_finished_width * 500.0] * 2, rel=1e-12)
    ticks = msp.query("LINE[layer=='STATIONS']")
    assert len(ticks) == int(np.count_nonzero(p.station_half_width > 0))
    xs = sorted(line.dxf.start.x for line in ticks)
    np.testing.assert_allclose(xs, 1000.0 * p.station_x[p.station_half_width > 0], atol=1e-9)
    texts = [t.dxf.text for t in msp.query("TEXT[layer=='TEXT']")]
    assert f"GORE 2 OF {p.count}" in texts
    assert any(t.startswith(f"LENGTH {p.length:.3f} m") for t in texts)
    assert {station_label(float(s)) for s in p.station_s} <= set(texts)
    assert len(msp) == len(msp.query("*[layer=='CUT' | layer=='SEAL' | layer=='STATIONS' "
                                     "| layer=='TEXT']"))


def test_dxf_default_label_asks_for_n_identical_gores(tmp_path):
    p = make("sphere")
    doc = ezdxf.readfile(write_dxf(p, tmp_path / "g.dxf"))
    assert not doc.audit().has_errors
    texts = [t.dxf.text for t in doc.modelspace().query("TEXT")]
    assert f"GORE PATTERN - CUT {p.count} IDENTICAL GORES" in texts


def test_two_writes_give_identical_bytes(tmp_path):
    p = make("lopsided")
    a = write_dxf(p, tmp_path / "a.dxf").read_bytes()
    b = write_dxf(p, tmp_path / "b.dxf").read_bytes()
    assert a == b
    assert b"2451545.0" in a  # fixed $TDCREATE/$TDUPDATE (2000-01-01), not today
    assert ezdxf.options.write_fixed_meta_data_for_testing is False


@pytest.mark.parametrize(("kw", "word"), [
    (dict(gore_index=0), "gore_index"),
    (dict(gore_index=13), "gore_index"),
    (dict(text_height=-1.0), "text_height"),
    (dict(text_height=float("nan")), "text_height"),
])
def test_bad_options_raise_and_write_nothing(tmp_path, kw, word):
    with pytest.raises(InputError, match=word):
        write_dxf(make("sphere"), tmp_path / "bad.dxf", **kw)
    assert list(tmp_path.iterdir()) == []


def test_not_a_pattern_raises_and_writes_nothing(tmp_path):
    with pytest.raises(InputError, match="not a GorePattern"):
        write_dxf(SPHERE.meridian, tmp_path / "bad.dxf")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="count"):
        write_dxf(cut_gores(SPHERE.meridian, count=2), tmp_path / "bad.dxf")
    assert list(tmp_path.iterdir()) == []

"""The FE deck of one gore: read back by meshio and by hand, its totals against the design.

Expected values come from other modules: the film area from the gore pattern
(:mod:`gores`), the gross lift ``b*V`` and the envelope's weight from the
sized balloon (:mod:`envelope`), the payload from the mission's numbers.
"""

from __future__ import annotations

import math
import re

import meshio
import numpy as np
import pytest

from envelope import InputError
from envelope.atmosphere import G0
from export.fe_deck import fe_deck
from tests.shapes import FE_PAYLOAD as PAYLOAD
from tests.shapes import FILM, N, fe_balloon, fe_mesh


@pytest.fixture(scope="module")
def capped():
    return fe_balloon(True)


@pytest.fixture(scope="module")
def tapeless():
    return fe_balloon(False)


def _block(deck: str, keyword: str) -> list[str]:
    """Data lines under every card starting with ``keyword`` (case-insensitive)."""
    out, on = [], False
    for line in deck.splitlines():
        if line.startswith("*") and not line.startswith("**"):
            on = line.upper().startswith(keyword.upper())
            continue
        if on and line.strip() and not line.startswith("**"):
            out.append(line)
    return out


def _weight_inside_fittings(balloon, gores) -> float:
    """Weight of the film (caps included) and tapes inside the fitting radii, N."""
    length, lam = balloon.meridian_length, balloon.length_scale
    out = 0.0
    for lo, hi in ((0.0, gores.s_base), (gores.s_apex, length)):
        s = np.linspace(lo, hi, 2001)
        r = balloon.design.sample(s / lam).r * lam
        rho = balloon.build.thickness(FILM, s, length) * 920.0
        out += np.trapezoid(2.0 * np.pi * r * rho, s) * G0
        if balloon.build.has_tapes:
            out += N * 0.006 * (hi - lo) * G0
    return float(out)


def _read(deck: str, tmp_path) -> meshio.Mesh:
    path = tmp_path / "balloon.inp"
    path.write_text(deck)
    return meshio.read(path, file_format="abaqus")


def _areas(points: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Area vectors of quads as two triangles (0,1,2) and (0,2,3), m^2."""
    p = points[quads]
    return 0.5 * (np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
                  + np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))


@pytest.mark.parametrize("which", ["capped", "tapeless"])
def test_meshio_reads_the_deck_and_its_totals_are_right(which, request, tmp_path):
    bg = request.getfixturevalue(which)
    balloon, gores = bg
    # Flat facets are shorter than the curved meridian by about (ds/R)^2/24: the coarse
    # default (24 along) is 2e-3 short; 60 along is within 1e-3.
    mesh = fe_mesh(bg, along=60)
    deck = fe_deck(mesh, tape_element="T3D2", stabilisation=None)
    m = _read(deck, tmp_path)
    quads = np.concatenate([c.data for c in m.cells if c.type == "quad"])
    lines = [c.data for c in m.cells if c.type == "line"]
    rows = mesh.rows
    assert m.points.shape == (rows * (mesh.across + 1), 3)
    assert quads.shape == ((rows - 1) * mesh.across, 4)
    has_tapes = balloon.build.has_tapes
    assert (sum(len(x) for x in lines) if lines else 0) == (2 * (rows - 1) if has_tapes else 0)

    # Film area of all N gores against the gore pattern's.
    a = _areas(m.points, quads)
    area = N * np.linalg.norm(a, axis=1).sum()
    assert area == pytest.approx(gores.total_finished_area, rel=1e-3)

    # Pressure: one P load per film element; its vertical resultant is the gross lift.
    p = {int(e): float(v) for e, kind, v in (ln.split(",") for ln in _block(deck, "*DLOAD")
                                             if ln.split(",")[1].strip() == "P")}
    assert sorted(p) == list(range(1, quads.shape[0] + 1))
    lift = N * sum(p[e + 1] * a[e, 2] for e in range(quads.shape[0]))
    assert lift == pytest.approx(balloon.gross_lift, rel=1e-3)

    # Weight: film density x section thickness x area, and the tapes' (T3D2) section.
    rho = [float(x) for x in _block(deck, "*DENSITY")]
    sections = re.findall(r"\*SHELL SECTION, ELSET=(\w+), MATERIAL=FILM\n(\S+)", deck)
    t = {name: float(v) for name, v in sections}
    film_weight, offset = 0.0, 0
    for i, c in enumerate(m.cells):
        if c.type == "quad":
            name, = (n for n, ids in m.cell_sets.items() if n in t and len(ids[i]))
            film_weight += t[name] * np.linalg.norm(a[offset:offset + len(c.data)],
                                                    axis=1).sum()
            offset += len(c.data)
    film_weight *= N * rho[0] * G0
    tape_weight = 0.0
    if has_tapes:
        seg = np.concatenate(lines)
        length = np.linalg.norm(m.points[seg[:, 1]] - m.points[seg[:, 0]], axis=1).sum()
        area_t = float(_block(deck, "*SOLID SECTION")[0])
        tape_weight = N * length * area_t * rho[1] * G0
    # The deck leaves out what the fittings carry: the film and tapes inside their radii.
    inside = _weight_inside_fittings(balloon, gores)
    assert film_weight + tape_weight == pytest.approx(
        balloon.envelope_mass * G0 - inside, rel=1e-3)
    # Net lift of the distributed loads: gross lift minus the envelope's weight = payload.
    assert lift - film_weight - tape_weight == pytest.approx(
        balloon.gross_lift - balloon.envelope_mass * G0 + inside, rel=1e-3)

    # The payload's share on the base ring's first node.
    (node, dof, force), = (ln.split(",") for ln in _block(deck, "*CLOAD"))
    assert int(dof) == 3
    assert float(force) * N == pytest.approx(-PAYLOAD * G0, rel=1e-6)
    base = m.points[int(node) - 1]
    assert math.hypot(base[0], base[1]) == pytest.approx(0.3, rel=1e-9)


def test_the_default_deck_has_the_same_mesh_and_loads(capped):
    mesh = fe_mesh(capped)
    plain = fe_deck(mesh, tape_element="T3D2", stabilisation=None)
    deck = fe_deck(mesh, stabilisation=5.0)
    assert _block(deck, "*NODE,") == _block(plain, "*NODE,")
    assert _block(deck, "*ELEMENT, TYPE=S4") == _block(plain, "*ELEMENT, TYPE=S4")
    pressure = [ln for ln in _block(deck, "*DLOAD") if ", P," in ln]
    assert pressure == [ln for ln in _block(plain, "*DLOAD") if ", P," in ln]
    # SPRINGA tapes: their weight as nodal loads on the seams, their stiffness EA/2/length.
    loads = [ln.split(",") for ln in _block(deck, "*CLOAD")]
    tape = -sum(float(f) for node, dof, f in loads[1:])
    seg = np.linalg.norm(np.diff(mesh.nodes[mesh.tapes], axis=1)[:, 0], axis=1)
    assert tape * N == pytest.approx(N * 0.006 * G0 * 0.5 * seg.sum(), rel=1e-9)
    k = [float(x) for x in re.findall(r"\*SPRING, ELSET=TAPE_\d+\n\n(\S+)", deck)]
    assert np.allclose(np.array(k) * seg, 0.5 * 2.0e4, rtol=1e-9)
    # Two steps: the ground springs are removed in the second.
    assert deck.count("*STEP") == 2 and "*MODEL CHANGE, TYPE=ELEMENT, REMOVE\nGROUND" in deck


@pytest.mark.parametrize("kw, key", [({"element": "C3D8"}, "element"),
                                     ({"tape_element": "B31"}, "tape_element"),
                                     ({"stabilisation": 0.0}, "stabilisation"),
                                     ({"increment": 2.0}, "increment")])
def test_bad_deck_input_names_the_argument(tapeless, kw, key):
    with pytest.raises(InputError) as err:
        fe_deck(fe_mesh(tapeless), **kw)
    assert key in str(err.value)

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

from envelope import EnvelopeBuild, InputError, size_balloon
from envelope.atmosphere import G0
from export.fe_deck import fe_deck
from export.fe_mesh import gore_mesh
from gores import cut_gores

#: examples/capped.toml's balloon: 2.5 t, 20.5 um film, two caps, 159 tapes of 6 g/m.
PAYLOAD, FILM, B, N = 2500.0, 0.0189, 0.04916, 159
CAPS = ((45.0, 0.0189), (25.0, 0.0189))


def _balloon(tapes: bool):
    build = EnvelopeBuild(caps=CAPS if tapes else (), n_tapes=N if tapes else None,
                          tape_linear_density=0.006 if tapes else None, film_density=920.0)
    balloon = size_balloon(PAYLOAD, FILM, specific_buoyancy=B, build=build)
    gores = cut_gores(balloon.meridian(stations=2001), count=N, seam_allowance=0.012,
                      base_fitting_radius=0.3, apex_fitting_radius=0.6, areal_density=FILM)
    return balloon, gores


@pytest.fixture(scope="module")
def capped():
    return _balloon(True)


@pytest.fixture(scope="module")
def tapeless():
    return _balloon(False)


def _mesh(bg, **kw):
    balloon, gores = bg
    ea = 2.0e4 if balloon.build.has_tapes else None
    return gore_mesh(balloon, gores, film_modulus=3.0e8, tape_stiffness=ea, **kw)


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
    mesh = _mesh(bg, along=60)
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
    mesh = _mesh(capped)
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


def test_rows_lie_on_the_cap_edges_and_caps_are_thicker(capped):
    balloon, _ = capped
    mesh = _mesh(capped)
    length = balloon.meridian_length
    for c, _ in CAPS:
        assert np.min(np.abs(mesh.row_s - (length - c))) < 1e-9
    t0 = FILM / 920.0
    s = mesh.element_s
    assert np.allclose(mesh.thickness[s < length - 45.0], t0)
    assert np.allclose(mesh.thickness[s > length - 25.0], 3 * t0)


def _elongation(mesh) -> np.ndarray:
    """Length over width of each band's elements (the width at the band's wider row)."""
    rows = mesh.nodes.reshape(mesh.rows, mesh.across + 1, 3)
    width = np.linalg.norm(rows[:, 1] - rows[:, 0], axis=1)
    return np.diff(mesh.row_s) / np.maximum(width[1:], width[:-1])


def test_graded_rows_bound_the_elements_near_the_fittings(capped):
    even, graded = _mesh(capped), _mesh(capped, grading=3.0)

    def yardstick(mesh):  # the elongation of the band at the widest parallel
        r = np.hypot(mesh.nodes[:: mesh.across + 1, 0], mesh.nodes[:: mesh.across + 1, 1])
        return _elongation(mesh)[min(np.argmax(r), mesh.rows - 2)]

    assert np.max(_elongation(even)) > 9 * yardstick(even)  # the long thin ends (117 vs 12.2)
    assert np.max(_elongation(graded)) <= 3.0 * yardstick(graded) * (1 + 1e-9)
    # Grading only shortens elements, and the caps' edges stay rows.
    assert np.max(np.diff(graded.row_s)) <= np.max(np.diff(even.row_s)) * (1 + 1e-12)
    assert graded.rows > even.rows
    for c, _ in CAPS:
        assert np.min(np.abs(graded.row_s - (capped[0].meridian_length - c))) < 1e-9


def _area(mesh) -> float:
    return mesh.n_gores * np.linalg.norm(_areas(mesh.nodes, mesh.film), axis=1).sum()


def test_the_film_area_converges_at_second_order(capped):
    _, gores = capped
    err = [gores.total_finished_area - _area(_mesh(capped, along=n)) for n in (24, 48, 96)]
    assert all(e > 0 for e in err)  # chords inside the curved surface
    assert 3.0 < err[0] / err[1] < 5.0 and 3.0 < err[1] / err[2] < 5.0


@pytest.mark.parametrize("kw, key", [
    ({"across": 3}, "across"), ({"across": 1}, "across"), ({"along": 2}, "along"),
    ({"film_modulus": -1.0}, "film_modulus"), ({"film_poisson": 0.5}, "film_poisson"),
    ({"tape_stiffness": None}, "tape_stiffness"), ({"grading": 0.5}, "grading"),
    ({"grading": float("nan")}, "grading")])
def test_bad_mesh_input_names_the_argument(capped, kw, key):
    balloon, gores = capped
    args = {"film_modulus": 3.0e8, "tape_stiffness": 2.0e4} | kw
    with pytest.raises(InputError) as err:
        gore_mesh(balloon, gores, **args)
    assert key in str(err.value)


def test_tape_stiffness_without_tapes_is_refused(tapeless):
    balloon, gores = tapeless
    with pytest.raises(InputError, match="tape_stiffness"):
        gore_mesh(balloon, gores, film_modulus=3.0e8, tape_stiffness=1.0e4)


@pytest.mark.parametrize("kw, key", [({"element": "C3D8"}, "element"),
                                     ({"tape_element": "B31"}, "tape_element"),
                                     ({"stabilisation": 0.0}, "stabilisation"),
                                     ({"increment": 2.0}, "increment")])
def test_bad_deck_input_names_the_argument(tapeless, kw, key):
    with pytest.raises(InputError) as err:
        fe_deck(_mesh(tapeless), **kw)
    assert key in str(err.value)

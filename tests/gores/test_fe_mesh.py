"""The FE mesh of one gore: rows on the cap edges, graded rows, the film area, bad input.

The film area is checked against the gore pattern (:mod:`gores.pattern`), the rows
against the mission's cap lengths.
"""

from __future__ import annotations

import numpy as np
import pytest

from envelope import InputError
from gores.fe_mesh import gore_mesh
from tests.shapes import CAPS, FILM, fe_balloon, fe_mesh


@pytest.fixture(scope="module")
def capped():
    return fe_balloon(True)


@pytest.fixture(scope="module")
def tapeless():
    return fe_balloon(False)


def _areas(points: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Area vectors of quads as two triangles (0,1,2) and (0,2,3), m^2."""
    p = points[quads]
    return 0.5 * (np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
                  + np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))


def test_rows_lie_on_the_cap_edges_and_caps_are_thicker(capped):
    balloon, _ = capped
    mesh = fe_mesh(capped)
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
    even, graded = fe_mesh(capped), fe_mesh(capped, grading=3.0)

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
    err = [gores.total_finished_area - _area(fe_mesh(capped, along=n)) for n in (24, 48, 96)]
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

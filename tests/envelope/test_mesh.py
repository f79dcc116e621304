"""Revolved and faceted envelope meshes: topology, validity, convergence."""

from __future__ import annotations

import math

import manifold3d
import numpy as np
import pytest
import trimesh

from envelope.errors import BalloonError, InputError
from envelope.mesh import (
    MeshError,
    check_mesh,
    facet,
    frame_normals,
    gore_face_index,
    revolve,
    sector_face_index,
    segments_for_volume_tolerance,
    volume_factor,
)
from envelope.profile import Meridian
from tests.helpers import polyline_volume_area, sphere, spheroid


def _assert_clean(mesh: trimesh.Trimesh, meridian: Meridian, m: int) -> None:
    n = meridian.n_stations
    assert len(mesh.vertices) == m * (n - 2) + 2
    assert len(mesh.faces) == 2 * m * (n - 2)
    on_axis = np.flatnonzero(np.hypot(mesh.vertices[:, 0], mesh.vertices[:, 1]) == 0.0)
    assert on_axis.tolist() == [0, len(mesh.vertices) - 1]
    np.testing.assert_array_equal(mesh.vertices[0], [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(mesh.vertices[-1], [0.0, 0.0, meridian.z[-1] - meridian.z[0]])
    assert mesh.nondegenerate_faces().all()
    assert len(np.unique(np.sort(mesh.faces, axis=1), axis=0)) == len(mesh.faces)
    assert len(np.unique(mesh.vertices, axis=0)) == len(mesh.vertices)
    assert mesh.is_watertight
    assert mesh.is_winding_consistent
    assert mesh.volume > 0.0
    solid = manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=mesh.vertices.astype(np.float32),
            tri_verts=mesh.faces.astype(np.uint32),
        )
    )
    assert solid.status() == manifold3d.Error.NoError
    assert solid.genus() == 0
    assert solid.volume() == pytest.approx(mesh.volume, rel=1e-5)


@pytest.mark.parametrize("m", [3, 4, 7, 64])
@pytest.mark.parametrize("shape", [sphere, spheroid])
def test_revolve_is_a_clean_closed_mesh(shape, m):
    meridian = shape()
    _assert_clean(revolve(meridian, m), meridian, m)


def test_revolve_minimal_meridian():
    meridian = Meridian(
        s=[0.0, 1.0, 2.0],
        r=[0.0, 1.0, 0.0],
        z=[0.0, 0.5, 1.0],
        theta=[0.0, 0.0, 0.0],
        tension=[1.0, 1.0, 1.0],
        pressure=[0.0, 0.0, 0.0],
    )
    mesh = revolve(meridian, 5)
    _assert_clean(mesh, meridian, 5)
    # Two cones of base radius 1 over a regular pentagon.
    assert mesh.volume == pytest.approx(volume_factor(5) * math.pi / 3.0, rel=1e-12)


def test_vertex_order_is_ring_by_ring(spheroid_meridian):
    m = 16
    mesh = revolve(spheroid_meridian, m)
    rings = mesh.vertices[1:-1].reshape(spheroid_meridian.n_stations - 2, m, 3)
    np.testing.assert_allclose(
        np.hypot(rings[..., 0], rings[..., 1]),
        np.broadcast_to(spheroid_meridian.r[1:-1, None], (len(rings), m)),
        rtol=1e-14,
    )
    np.testing.assert_array_equal(
        rings[..., 2], np.broadcast_to(spheroid_meridian.z[1:-1, None], (len(rings), m))
    )
    phi = np.arctan2(rings[..., 1], rings[..., 0]) % (2 * np.pi)
    np.testing.assert_allclose(phi[3], 2 * np.pi * np.arange(m) / m, atol=1e-12)
    again = revolve(spheroid_meridian, m)
    np.testing.assert_array_equal(again.vertices, mesh.vertices)
    np.testing.assert_array_equal(again.faces, mesh.faces)


def test_volume_is_exactly_the_polygon_factor_of_the_polyline(spheroid_meridian):
    vol, _ = polyline_volume_area(spheroid_meridian)
    for m in (3, 8, 128, 1000):
        mesh = revolve(spheroid_meridian, m)
        assert mesh.volume == pytest.approx(volume_factor(m) * vol, rel=1e-11)


def _order(err_m: float, err_2m: float) -> float:
    return math.log2(abs(err_m) / abs(err_2m))


@pytest.mark.parametrize("shape", [sphere, spheroid])
def test_azimuthal_error_falls_as_one_over_m_squared(shape):
    meridian = shape()
    vol, area = polyline_volume_area(meridian)
    errs = []
    for m in (16, 32, 64):
        mesh = revolve(meridian, m)
        errs.append((mesh.volume / vol - 1.0, mesh.area / area - 1.0))
    for (ev1, ea1), (ev2, ea2) in zip(errs, errs[1:], strict=False):
        assert ev1 < 0 and ea1 < 0  # inscribed polygons lose volume and area
        assert _order(ev1, ev2) == pytest.approx(2.0, abs=0.05)
        assert _order(ea1, ea2) == pytest.approx(2.0, abs=0.05)


def test_sphere_volume_and_area_converge_to_the_exact_ones():
    radius = 2.0
    exact_v, exact_a = 4.0 / 3.0 * math.pi * radius**3, 4.0 * math.pi * radius**2
    errs = []
    for n, m in ((26, 16), (51, 32), (101, 64), (201, 128)):
        mesh = revolve(sphere(radius, n), m)
        errs.append((mesh.volume / exact_v - 1.0, mesh.area / exact_a - 1.0))
    assert abs(errs[-1][0]) < 1e-3 and abs(errs[-1][1]) < 1e-3
    for (ev1, ea1), (ev2, ea2) in zip(errs, errs[1:], strict=False):
        assert _order(ev1, ev2) == pytest.approx(2.0, abs=0.1)
        assert _order(ea1, ea2) == pytest.approx(2.0, abs=0.1)


def test_segments_for_volume_tolerance_meets_the_tolerance_and_is_minimal():
    for tol in (1e-2, 1e-3, 1e-4, 1e-6):
        m = segments_for_volume_tolerance(tol)
        assert 1.0 - volume_factor(m) <= tol < 1.0 - volume_factor(m - 1)
        g = segments_for_volume_tolerance(tol, multiple_of=159)
        assert g % 159 == 0 and 1.0 - volume_factor(g) <= tol
        assert g - 159 < 3 or 1.0 - volume_factor(g - 159) > tol
    meridian = sphere(n=51)
    vol, _ = polyline_volume_area(meridian)
    m = segments_for_volume_tolerance(1e-4)
    assert abs(revolve(meridian, m).volume / vol - 1.0) <= 1e-4
    with pytest.raises(InputError):
        segments_for_volume_tolerance(0.0)
    with pytest.raises(InputError):
        segments_for_volume_tolerance(float("nan"))


@pytest.mark.parametrize("n_gores", [3, 5, 24])
def test_facet_has_n_flat_panels_with_tendons_on_the_profile(spheroid_meridian, n_gores):
    mer = spheroid_meridian
    mesh = facet(mer, n_gores)
    _assert_clean(mesh, mer, n_gores)
    gore = mesh.face_attributes["gore"]
    counts = np.bincount(gore)
    assert len(counts) == n_gores and np.all(counts == 2 * (mer.n_stations - 2))
    # Every vertex is a tendon vertex and lies on the design profile.
    rings = mesh.vertices[1:-1].reshape(mer.n_stations - 2, n_gores, 3)
    np.testing.assert_allclose(
        np.hypot(rings[..., 0], rings[..., 1]), mer.r[1:-1, None] + 0 * rings[..., 0], rtol=1e-14
    )
    phi = np.arctan2(rings[..., 1], rings[..., 0]) % (2 * np.pi)
    np.testing.assert_allclose(
        np.sin(phi - 2 * np.pi * np.arange(n_gores) / n_gores), 0.0, atol=1e-14
    )
    # Each panel is flat across: the two triangles of every band quad are coplanar.
    band = mesh.face_normals[n_gores:-n_gores].reshape(-1, 2, 3)
    np.testing.assert_allclose(np.einsum("ij,ij->i", band[:, 0], band[:, 1]), 1.0, atol=1e-9)
    # Faces of gore g lie between tendon lines g and g+1.
    centroid_phi = np.arctan2(mesh.triangles_center[:, 1], mesh.triangles_center[:, 0]) % (
        2 * np.pi
    )
    np.testing.assert_array_equal(np.floor(centroid_phi / (2 * np.pi / n_gores)).astype(int), gore)


def test_gore_face_index_on_a_finer_revolution(sphere_meridian):
    n_gores, m = 6, 24
    mesh = revolve(sphere_meridian, m)
    gore = gore_face_index(sphere_meridian.n_stations, m, n_gores)
    assert gore.shape == (len(mesh.faces),)
    centroid_phi = np.arctan2(mesh.triangles_center[:, 1], mesh.triangles_center[:, 0]) % (
        2 * np.pi
    )
    np.testing.assert_array_equal(np.floor(centroid_phi / (2 * np.pi / n_gores)).astype(int), gore)
    np.testing.assert_array_equal(sector_face_index(sphere_meridian.n_stations, m) // 4, gore)
    with pytest.raises(InputError, match="multiple"):
        gore_face_index(sphere_meridian.n_stations, 25, n_gores)


def _with(meridian: Meridian, **kw) -> Meridian:
    fields = {k: getattr(meridian, k) for k in ("s", "r", "z", "theta", "tension", "pressure")}
    fields.update(kw)
    return Meridian(**fields)


def test_bad_inputs_raise_input_error(sphere_meridian):
    for bad in (2, 0, -5, 3.5, True, "8"):
        with pytest.raises(InputError):
            revolve(sphere_meridian, bad)
    with pytest.raises(InputError):
        facet(sphere_meridian, 2)
    off_base = sphere_meridian.r.copy()
    off_base[0] = 1e-9
    with pytest.raises(InputError, match="axis"):
        revolve(_with(sphere_meridian, r=off_base))
    off_apex = sphere_meridian.r.copy()
    off_apex[-1] = -1e-12
    with pytest.raises(InputError, match="axis"):
        facet(_with(sphere_meridian, r=off_apex), 8)
    pinched = sphere_meridian.r.copy()
    pinched[40] = 0.0
    with pytest.raises(InputError, match="r > 0"):
        revolve(_with(sphere_meridian, r=pinched))
    with pytest.raises(InputError):
        revolve("not a meridian")


def test_inside_out_profile_is_rejected(sphere_meridian):
    upside_down = _with(sphere_meridian, z=-sphere_meridian.z)
    with pytest.raises(MeshError, match="volume"):
        revolve(upside_down, 16)


def test_check_mesh_rejects_broken_meshes(sphere_meridian):
    good = revolve(sphere_meridian, 12)
    check_mesh(good)
    holed = trimesh.Trimesh(good.vertices, good.faces[1:], process=False)
    with pytest.raises(MeshError, match="watertight"):
        check_mesh(holed)
    flipped = good.faces.copy()
    flipped[5] = flipped[5, ::-1]
    with pytest.raises(MeshError, match="winding"):
        check_mesh(trimesh.Trimesh(good.vertices, flipped, process=False))
    with pytest.raises(MeshError, match="volume"):
        check_mesh(trimesh.Trimesh(good.vertices, good.faces[:, ::-1], process=False))
    dup = np.vstack([good.faces, good.faces[:1]])
    with pytest.raises(MeshError, match="duplicate"):
        check_mesh(trimesh.Trimesh(good.vertices, dup, process=False))
    two = trimesh.util.concatenate([good, good.copy().apply_translation([10.0, 0.0, 0.0])])
    with pytest.raises(MeshError, match="genus"):
        check_mesh(two)  # two closed outward spheres: manifold, but genus -1
    squashed = good.vertices.copy()
    squashed[good.faces[3]] = squashed[good.faces[3, 0]]
    with pytest.raises(MeshError, match="degenerate"):
        check_mesh(trimesh.Trimesh(squashed, good.faces, process=False))
    assert issubclass(MeshError, BalloonError)


def test_geometry_only_check_still_catches_bad_geometry(sphere_meridian):
    good = revolve(sphere_meridian, 12)
    holed = trimesh.Trimesh(good.vertices, good.faces[1:], process=False)
    check_mesh(holed, topology=False)  # topology is the caller's promise here
    with pytest.raises(MeshError, match="watertight"):
        check_mesh(holed)
    with pytest.raises(MeshError, match="volume"):
        check_mesh(
            trimesh.Trimesh(good.vertices, good.faces[:, ::-1], process=False), topology=False
        )
    nan = good.vertices.copy()
    nan[4, 2] = np.nan
    with pytest.raises(MeshError, match="non-finite"):
        check_mesh(trimesh.Trimesh(nan, good.faces, process=False), topology=False)


def test_frame_normals_are_trimesh_vertex_normals_and_check_the_geometry() -> None:
    """A frame's normals are the bits of Trimesh.vertex_normals on the same arrays (the USD
    scene's frames are unchanged), and the geometry checks of check_mesh(topology=False)
    still fail a reversed, a degenerate or a non-finite frame."""
    design = revolve(spheroid(), 40)
    squashed = design.vertices * [1.0, 1.3, 0.7]  # another shape on the same faces
    for verts in (design.vertices, squashed):
        expected = trimesh.Trimesh(verts, design.faces, process=False).vertex_normals
        assert np.array_equal(frame_normals(verts, design.faces), expected)
    with pytest.raises(MeshError, match="volume"):
        frame_normals(squashed, design.faces[:, ::-1])
    flat = squashed.copy()
    flat[1:41] = flat[1]  # the first ring collapsed to a point
    with pytest.raises(MeshError, match="degenerate"):
        frame_normals(flat, design.faces)
    nan = squashed.copy()
    nan[4, 2] = np.nan
    with pytest.raises(MeshError, match="non-finite"):
        frame_normals(nan, design.faces)
    with pytest.raises(MeshError, match="no faces"):
        frame_normals(squashed, design.faces[:0])

"""A CalculiX/Abaqus input deck (.inp) of one gore of the float balloon (docs/fea.md).

:func:`fe_deck` turns a :class:`~gores.fe_mesh.GoreMesh` into the text of a
deck: SI units throughout (m, N, kg, s, Pa). What it holds:

- the film as membrane elements (``M3D4``) or, with ``element="S4"``, thin
  shells of the film's thickness, one element set and section per thickness
  (``FILM_1`` the gore film, ``FILM_2``... where caps lie), all in ``FILM``;
- one load tape per seam as ``T3D2`` trusses on the seam nodes (set ``TAPES``),
  each with half a tape's section: the seams lie in planes of symmetry that
  cut every tape lengthwise in two;
- symmetry: the seam nodes may not move across their plane (a cylindrical
  ``*TRANSFORM`` about the axis, local direction 2 fixed);
- the fittings as rigid rings: their nodes keep their radius and azimuth and
  move along the axis together (``*EQUATION`` to the first node of each ring);
  the apex ring is the support (its axial motion fixed), the payload's share
  ``L/N`` hangs on the base ring;
- loads: the differential pressure ``b(z - z0)`` at each element's centroid
  (``*DLOAD`` ``P``, one line per element), the weight of film and tapes
  (``GRAV``), the payload and the base disc's pressure on the base ring;
- one static step with geometric nonlinearity (``NLGEOM``), and output of
  element stresses, nodal displacements and the support's reaction to the
  ``.dat`` file (read by :mod:`export.ccx_results`).

The function is pure: objects in, text out; it opens no file.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from envelope.atmosphere import G0
from envelope.errors import InputError
from envelope.validate import check_int, check_real
from gores.fe_mesh import TAPE_AREA, GoreMesh

#: Film and tape element types the deck can be written with.
ELEMENTS = ("S4", "M3D4")
TAPE_ELEMENTS = ("SPRINGA", "T3D2")
#: Numbers per data line (CalculiX reads at most 16 entries on a line).
_PER_LINE = 8


def _ids(values: Iterable[int]) -> str:
    v = [str(int(x)) for x in values]
    return "\n".join(", ".join(v[i:i + _PER_LINE]) + ("," if i + _PER_LINE < len(v) else "")
                     for i in range(0, len(v), _PER_LINE))


def _g(x: float) -> str:
    return f"{x:.10g}"


def _thickness_groups(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distinct thicknesses (rounded to 1e-12 m) and each element's group index."""
    key = np.round(t, 12)
    values, group = np.unique(key, return_inverse=True)
    return values, group


def _symmetry_equations(mesh: GoreMesh, seams: np.ndarray) -> list[str]:
    """Seam nodes stay in their meridional plane: ``-sin(phi)*u_x + cos(phi)*u_y = 0``."""
    out = []
    for k in seams:
        x, y, _ = mesh.nodes[k - 1]
        phi = math.atan2(y, x)
        c, s = math.cos(phi), math.sin(phi)
        if abs(c) >= abs(s):  # the larger coefficient first: its DOF is eliminated
            out += ["2", f"{k}, 2, {_g(c)}, {k}, 1, {_g(-s)}"]
        else:
            out += ["2", f"{k}, 1, {_g(-s)}, {k}, 2, {_g(c)}"]
    return out


def _node_normals(mesh: GoreMesh) -> np.ndarray:
    """Unit outward normal at each node: the mean of its elements' area vectors."""
    p = mesh.nodes[mesh.film]
    a = np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])
    acc = np.zeros_like(mesh.nodes)
    for c in range(4):
        np.add.at(acc, mesh.film[:, c], a)
    out: np.ndarray = acc / np.linalg.norm(acc, axis=1)[:, None]
    return out


def fe_deck(mesh: GoreMesh, *, element: str = "S4", tape_element: str = "SPRINGA",
            title: str = "balloon", stabilisation: float | None = None,
            increment: float = 0.05, max_increments: int = 400) -> str:
    """The input deck of a gore mesh.

    Parameters
    ----------
    mesh : GoreMesh
    element : {"S4", "M3D4"}
        Film element type: shells of the film's thickness (the default; their
        small bending stiffness keeps the start of the solution regular) or membranes.
    tape_element : {"SPRINGA", "T3D2"}
        Tape element: axial springs of stiffness ``EA/(2*length)`` per segment
        (the default; they need no expansion and no knots in CalculiX) or trusses.
    title : str
        One line written into the deck's heading (the mission name).
    stabilisation : float, optional
        Stiffness of a spring from every node to the ground along the surface
        normal, N/m (> 0): a first step carries the loads with them, a second
        step removes them, so that the result does not depend on them. None: one step.
    increment : float
        First load increment as a fraction of the full load, in (0, 1].
    max_increments : int
        Most increments CalculiX may take in a step, >= 1.

    Returns
    -------
    str
        The deck, lines ending in ``\\n``. Node and element numbers are the
        mesh's 0-based indices plus 1; tape elements follow the film elements
        (the first seam's, then the second's), stabilising springs follow them.
    """
    if not isinstance(mesh, GoreMesh):
        raise InputError(f"mesh = {type(mesh).__name__} is not a GoreMesh")
    if element not in ELEMENTS:
        raise InputError(f"element = {element!r} is not one of {', '.join(ELEMENTS)}",
                         key="element")
    if tape_element not in TAPE_ELEMENTS:
        raise InputError(f"tape_element = {tape_element!r} is not one of "
                         f"{', '.join(TAPE_ELEMENTS)}", key="tape_element")
    if stabilisation is not None:
        stabilisation = check_real("stabilisation", stabilisation, 0.0, math.inf,
                                   low_open=True, unit="N/m")
    increment = check_real("increment", increment, 0.0, 1.0, low_open=True)
    max_increments = check_int("max_increments", max_increments, 1)
    title = " ".join(str(title).split()) or "balloon"
    n = mesh.n_gores
    n_film = mesh.film.shape[0]
    ea = mesh.tape_stiffness if mesh.tape_stiffness is not None else 0.0
    has_tapes = mesh.tape_stiffness is not None
    out: list[str] = []
    w = out.append
    w("*HEADING")
    w(f"{title}: one gore of {n} at float, SI units (m, N, kg, s, Pa)")
    w(f"** Film: {element}, E = {_g(mesh.film_modulus)} Pa, nu = {_g(mesh.film_poisson)}; "
      "tapes: " + (f"{tape_element}, EA = {_g(ea)} N each" if has_tapes
                   else "none"))
    w("** The gore's seams lie in planes of symmetry (each carries half a tape); the fittings")
    w("** are rigid rings; the apex ring is the support. See docs/fea.md.")
    w("*NODE, NSET=NALL")
    for k, (x, y, z) in enumerate(mesh.nodes, start=1):
        w(f"{k}, {_g(x)}, {_g(y)}, {_g(z)}")
    values, group = _thickness_groups(mesh.thickness)
    for g in range(values.size):
        w(f"*ELEMENT, TYPE={element}, ELSET=FILM_{g + 1}")
        for ie in np.flatnonzero(group == g):
            q = mesh.film[ie] + 1
            w(f"{ie + 1}, {q[0]}, {q[1]}, {q[2]}, {q[3]}")
    w("*ELSET, ELSET=FILM")
    w(", ".join(f"FILM_{g + 1}" for g in range(values.size)))
    seg = np.linalg.norm(np.diff(mesh.nodes[mesh.tapes], axis=1)[:, 0], axis=1)
    n_tape = mesh.tapes.shape[0] if has_tapes else 0
    if has_tapes and tape_element == "T3D2":
        w("*ELEMENT, TYPE=T3D2, ELSET=TAPES")
        for e, (na, nb) in enumerate(mesh.tapes + 1, start=n_film + 1):
            w(f"{e}, {na}, {nb}")
    elif has_tapes:  # one set per segment: each has its own stiffness EA/(2*length)
        for e, (na, nb) in enumerate(mesh.tapes + 1, start=n_film + 1):
            w(f"*ELEMENT, TYPE=SPRINGA, ELSET=TAPE_{e - n_film}")
            w(f"{e}, {na}, {nb}")
        w("*ELSET, ELSET=TAPES")
        w(_ids(range(n_film + 1, n_film + n_tape + 1)))
    seams = mesh.seam_nodes() + 1
    base = mesh.row_nodes(0) + 1
    apex = mesh.row_nodes(mesh.rows - 1) + 1
    for name, ids in (("SEAMS", seams), ("BASE", base), ("APEX", apex)):
        w(f"*NSET, NSET={name}")
        w(_ids(ids))
    w("** Symmetry: each seam node stays in the meridional plane of its tape.")
    w("*EQUATION")
    out += _symmetry_equations(mesh, np.setdiff1d(seams, np.concatenate([base, apex])))
    w("** Rigid rings: the fitting nodes keep x and y (below) and move along the axis with")
    w("** the ring's first node.")
    for ring in (base, apex):
        for k in ring[1:]:
            w("2")
            w(f"{k}, 3, 1., {ring[0]}, 3, -1.")
    w("*BOUNDARY")
    w("BASE, 1, 2")
    w("APEX, 1, 2")
    w(f"{apex[0]}, 3, 3")
    w("*MATERIAL, NAME=FILM")
    w("*ELASTIC")
    w(f"{_g(mesh.film_modulus)}, {_g(mesh.film_poisson)}")
    w("*DENSITY")
    w(_g(mesh.film_density))
    section = "*MEMBRANE SECTION" if element.startswith("M") else "*SHELL SECTION"
    for g, t in enumerate(values):
        w(f"{section}, ELSET=FILM_{g + 1}, MATERIAL=FILM")
        w(_g(t))
    if has_tapes and tape_element == "T3D2":
        w("*MATERIAL, NAME=TAPE")
        w("*ELASTIC")
        w(f"{_g(ea / TAPE_AREA)}, 0.")
        w("*DENSITY")
        w(_g(mesh.tape_linear_density / TAPE_AREA))
        w("** Half a tape's section on each seam (the symmetry plane halves it).")
        w("*SOLID SECTION, ELSET=TAPES, MATERIAL=TAPE")
        w(_g(0.5 * TAPE_AREA))
    elif has_tapes:
        w("** Half a tape on each seam (the symmetry plane halves it): EA/2 over the length.")
        for e in range(n_tape):
            w(f"*SPRING, ELSET=TAPE_{e + 1}")
            w("")
            w(f"{0.5 * ea / seg[e]:.10e}")
    n_nodes = mesh.nodes.shape[0]
    if stabilisation is not None:
        # One spring per node along its surface normal (the film's out-of-plane freedom
        # is what is singular at the start); in-plane the film is stiff by itself.
        first = n_film + n_tape
        normals = _node_normals(mesh)
        for k in range(1, n_nodes + 1):
            nx, ny, nz = normals[k - 1]
            t = np.cross(normals[k - 1], [0.0, 0.0, 1.0] if abs(nz) < 0.9 else [1.0, 0.0, 0.0])
            w(f"*ORIENTATION, NAME=NORMAL_{k}")
            w(f"{_g(nx)}, {_g(ny)}, {_g(nz)}, {_g(t[0])}, {_g(t[1])}, {_g(t[2])}")
            w(f"*ELEMENT, TYPE=SPRING1, ELSET=GROUND_{k}")
            w(f"{first + k}, {k}")
            w(f"*SPRING, ELSET=GROUND_{k}, ORIENTATION=NORMAL_{k}")
            w("1")
            w(f"{stabilisation:.10e}")
        w("*ELSET, ELSET=GROUND")
        w(_ids(range(first + 1, first + n_nodes + 1)))
    static = f"{_g(increment)}, 1., {_g(min(increment, 1e-6))}, {_g(max(increment, 0.25))}"
    w(f"*STEP, NLGEOM, INC={max_increments}")
    w("*STATIC")
    w(static)
    w("*DLOAD")
    w(f"FILM, GRAV, {_g(G0)}, 0., 0., -1.")
    if has_tapes and tape_element == "T3D2":
        w(f"TAPES, GRAV, {_g(G0)}, 0., 0., -1.")
    w("** Differential pressure b(z - z0) at each element's centroid, Pa.")
    for e, p in enumerate(mesh.pressure, start=1):
        w(f"{e}, P, {_g(p)}")
    w("*CLOAD")
    w("** The payload's share L/N and the base disc's pressure force on the base ring, N.")
    w(f"{base[0]}, 3, {_g((-mesh.payload_weight + mesh.base_plate_force) / n)}")
    if has_tapes and tape_element == "SPRINGA":
        w("** The tapes' weight (half a tape per seam), lumped on the seam nodes, N.")
        half = 0.5 * mesh.tape_linear_density * G0 * seg
        nodal = np.zeros(n_nodes)
        np.add.at(nodal, mesh.tapes[:, 0], 0.5 * half)
        np.add.at(nodal, mesh.tapes[:, 1], 0.5 * half)
        for kk in np.flatnonzero(nodal):
            w(f"{kk + 1}, 3, {_g(-nodal[kk])}")
    if stabilisation is not None:
        w("*END STEP")
        w("** Second step: the same loads without the ground springs.")
        w(f"*STEP, NLGEOM, INC={max_increments}")
        w("*STATIC")
        w(static)
        w("*MODEL CHANGE, TYPE=ELEMENT, REMOVE")
        w("GROUND")
    w("*NODE PRINT, NSET=APEX, TOTALS=ONLY")
    w("RF")
    w("*NODE PRINT, NSET=NALL")
    w("U")
    w("*EL PRINT, ELSET=FILM, GLOBAL=YES")
    w("S")
    w("*END STEP")
    return "\n".join(out) + "\n"

"""The finite-element check of the float stresses: deck, CalculiX run, comparison (docs/fea.md).

:func:`fea_check` writes the deck of one gore (:mod:`gores.fe_mesh`,
:mod:`export.fe_deck`) into a temporary folder, runs ``ccx`` on it when it is
on PATH (a bounded wall time, bounded threads), reads the ``.dat`` results
(:mod:`export.ccx_results`) and compares them, station by station along the
meridian, with the stress model of docs/fea.md#the-model (:func:`model_stations`):

- tape force: FE from the stretch of each tape segment, ``EA*(l/l0 - 1)``;
- film meridional and hoop stress: FE the mean over the elements across the
  gore of the Cauchy stress projected on the deformed meridian and parallel.

A ccx that fails, stops or runs out of time raises
:class:`~envelope.errors.ConvergenceError` with its last messages. Without
ccx the outcome holds the deck and says that it did not run.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from envelope.atmosphere import G0, air_temperature
from envelope.errors import ConvergenceError, InputError
from envelope.lobe import lobe_radius
from envelope.profile import readonly
from envelope.sizing import SizedBalloon
from envelope.stress import (
    film_share,
    film_stress_hoop,
    film_stress_meridional,
    gore_width,
    normal_load,
    tape_force,
)
from envelope.validate import check_int, check_real
from export.ccx_results import CcxResults, read_dat
from export.fe_deck import fe_deck
from gores.fe_mesh import ACROSS, ALONG, FILM_POISSON, GoreMesh, gore_mesh
from gores.result import GorePattern

#: Default wall time of one ccx run, s, and the threads it may use.
TIMEOUT, THREADS = 600.0, 1
#: Stiffness of the ground springs of the first step per unit of the mesh's mean nodal
#: load (N/m per N): the springs alone would hold the loads within about 1/this m.
STABILISATION = 0.3
#: The part of the meridian compared: between these fractions of the gore's length.
MIDDLE = (0.1, 0.9)
#: Lines of ccx's output kept in an error message.
MESSAGE_LINES = 12

#: Columns of the comparison table, in order (SI units; rel_* are fractions).
COLUMNS = ("station", "s", "tape_force_fe", "tape_force_model", "rel_tape_force",
           "film_meridional_fe", "film_meridional_model", "rel_film_meridional",
           "film_hoop_fe", "film_hoop_model", "rel_film_hoop",
           "tape_strain_fe", "film_strain_fe", "strain_model", "lobe_bulge_fe",
           "seam_radial_fe", "meridional_curvature", "film_principal_fe")


@dataclass(frozen=True)
class FeaComparison:
    """FE and model figures at the centre of every band of elements along the gore, SI.

    Attributes
    ----------
    s : ndarray, shape (k,)
        Arc length from the base pole, m.
    middle : ndarray of bool, shape (k,)
        Stations in the compared part of the meridian (:data:`MIDDLE`).
    tape_force_fe, tape_force_model : ndarray, shape (k,)
        Force in one tape, N (zeros without tapes).
    film_meridional_fe, film_meridional_model, film_hoop_fe, film_hoop_model : ndarray
        Film stress, Pa.
    rel_tape_force, rel_film_meridional : ndarray
        FE over model minus 1 (0 for the tape force without tapes).
    rel_film_hoop : ndarray
        (FE - model) over the model's larger principal stress there: the hoop
        stress of a tapeless envelope is 0 in the model, so it is measured
        against what a design check compares with the strength.
    tape_strain_fe, film_strain_fe : ndarray
        FE meridional strain (stretch of the line between two rows of nodes) of
        the seams (the tapes' line; with or without tapes) and of the gore's
        centre line.
    strain_model : ndarray
        The model's one meridional strain of tapes and film (strain compatibility).
    lobe_bulge_fe : ndarray
        How far the gore's centre line moved out from the surface through the two
        seams (normal to the deformed seam line, in its meridian plane), m.
    seam_radial_fe : ndarray
        Radial displacement of the seams, m (negative: towards the axis).
    meridional_curvature : ndarray
        |d theta/d s| of the design shape, 1/m: shell kinematics make the centre
        line's strain the seams' plus ``lobe_bulge_fe*meridional_curvature``
        (docs/fea.md#why-the-sharing-differs).
    film_principal_fe : ndarray
        The largest in-plane principal stress of the band's film elements, Pa
        (what a design check compares with the film's strength).
    reaction : float
        The support's vertical reaction over the gore's share of the payload
        (a check of the balance of the loads: near 0).
    run_time : float
        ccx's wall time, s.
    n_elements : int
        Film elements of the gore.
    """

    s: np.ndarray
    middle: np.ndarray
    tape_force_fe: np.ndarray
    tape_force_model: np.ndarray
    film_meridional_fe: np.ndarray
    film_meridional_model: np.ndarray
    film_hoop_fe: np.ndarray
    film_hoop_model: np.ndarray
    rel_tape_force: np.ndarray
    rel_film_meridional: np.ndarray
    rel_film_hoop: np.ndarray
    tape_strain_fe: np.ndarray
    film_strain_fe: np.ndarray
    strain_model: np.ndarray
    lobe_bulge_fe: np.ndarray
    seam_radial_fe: np.ndarray
    meridional_curvature: np.ndarray
    film_principal_fe: np.ndarray
    reaction: float
    run_time: float
    n_elements: int

    def __post_init__(self) -> None:
        for name in COLUMNS[1:]:
            arr = readonly(getattr(self, name))
            if not np.all(np.isfinite(arr)):
                raise ConvergenceError(f"the FE comparison holds a non-finite {name}")
            object.__setattr__(self, name, arr)
        middle = np.array(self.middle, dtype=bool)
        middle.setflags(write=False)
        object.__setattr__(self, "middle", middle)

    @property
    def station(self) -> np.ndarray:
        """Station numbers, 1 at the base end."""
        return np.arange(1, self.s.size + 1)

    def worst(self) -> dict[str, float]:
        """Largest |relative difference| of each figure in the middle of the meridian."""
        m = self.middle
        return {name: float(np.max(np.abs(getattr(self, name)[m])))
                for name in ("rel_tape_force", "rel_film_meridional", "rel_film_hoop")}

    def peaks(self) -> dict[str, tuple[float, float]]:
        """(FE, model) largest tape force (N) and film stress (Pa) in the middle of the meridian.

        The film's is the larger in-plane principal stress: the FE's largest over the
        elements, the model's the larger of its meridional and hoop stress.
        """
        m = self.middle
        model_film = np.maximum(self.film_meridional_model, self.film_hoop_model)
        return {"tape_force": (float(np.max(self.tape_force_fe[m])),
                               float(np.max(self.tape_force_model[m]))),
                "film_stress": (float(np.max(self.film_principal_fe[m])),
                                float(np.max(model_film[m])))}

    def csv(self) -> str:
        """The table as CSV text: a header of :data:`COLUMNS` and ``compared`` (1 in the
        middle of the meridian, 0 near the fittings), one row per station."""
        cols = [self.station] + [getattr(self, c) for c in COLUMNS[1:]]
        lines = [",".join((*COLUMNS, "compared"))]
        for row, mid in zip(zip(*cols, strict=True), self.middle, strict=True):
            lines.append(",".join([str(int(row[0]))] + [f"{v:.6g}" for v in row[1:]]
                                  + [str(int(mid))]))
        return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class FeaOutcome:
    """What :func:`fea_check` did: the deck, and the comparison when ccx ran.

    Attributes
    ----------
    deck : str
        The input deck (``balloon.inp``).
    comparison : FeaComparison or None
        None when ccx did not run.
    message : str
        One line: the agreement, or why ccx did not run.
    """

    deck: str
    comparison: FeaComparison | None
    message: str


def float_film(balloon: SizedBalloon) -> tuple[float, float, float] | None:
    """The film at float: (air temperature K, modulus Pa, strength Pa) of the build's film
    table at the float altitude's 1976 air temperature (the stress model's film temperature
    without a flight); None without a film table or a float altitude."""
    table = balloon.build.film_table if balloon.build is not None else None
    if table is None or balloon.float_altitude is None:
        return None
    t = float(air_temperature(balloon.float_altitude))
    return t, table.modulus(t), table.strength(t)


def float_film_modulus(balloon: SizedBalloon) -> float:
    """The deck's default film modulus, Pa: :func:`float_film`'s.

    Raises
    ------
    InputError
        The build has no film table.
    """
    film = float_film(balloon)
    if film is None:
        raise InputError("the balloon's build has no film table: the FE check needs the "
                         "film's modulus", key="film_table")
    return film[1]


def model_stations(balloon: SizedBalloon, mesh: GoreMesh, s: np.ndarray,
                   thickness: np.ndarray) -> dict[str, np.ndarray]:
    """Tape force and film stresses of the stress model at arc lengths ``s`` (m), SI.

    The stress model's own functions (:mod:`envelope.stress`, :mod:`envelope.lobe`;
    docs/stress.md) on the float design shape, with the deck's film modulus and
    tape stiffness: the meridional sharing by strain compatibility (``phi``), the
    tape force ``(1 - phi)*T/N``, the film stress ``phi*T/(c*t)``, and the lobe's
    hoop stress ``(1 - phi)*q*R_n/t`` with R_n from the lobe equation (the panel
    stretched by its own hoop stress over the tape-to-tape chord).
    """
    lam, weight = balloon.length_scale, balloon.weight
    p = balloon.design.sample(np.asarray(s) / lam)
    r, theta = p.r * lam, p.theta
    tension = 2.0 * math.pi * p.Q * weight
    n = mesh.n_gores
    width = gore_width(r, n, mesh.width_mode)  # the design shape: r_d = r
    ring = n * width
    tapes = mesh.tape_stiffness is not None
    phi = film_share(thickness, ring, mesh.film_modulus, n if tapes else 0,
                     mesh.tape_stiffness if mesh.tape_stiffness is not None else math.inf)
    pressure = balloon.design.tau * balloon.specific_buoyancy * (p.z - balloon.design.a) * lam
    ring_weight = 2.0 * math.pi * r * thickness * mesh.film_density * G0 + (
        n * mesh.tape_linear_density * G0)
    q = normal_load(pressure, ring_weight, r, theta)
    radius = lobe_radius(r, theta, width, n, (1.0 - phi) * q, mesh.film_modulus, thickness)
    return {"tape_force": tape_force(tension, phi, n),
            "film_meridional": film_stress_meridional(tension, phi, ring, thickness),
            "film_hoop": film_stress_hoop(q, phi, radius, thickness)}


def _fe_stations(mesh: GoreMesh, res: CcxResults) -> dict[str, np.ndarray]:
    """FE tape force and film stresses of every band of elements (base to apex)."""
    n_nodes = mesh.nodes.shape[0]
    u = np.zeros((n_nodes, 3))
    ok = (res.node_ids >= 1) & (res.node_ids <= n_nodes)
    u[res.node_ids[ok] - 1] = res.displacement[ok]
    x = mesh.nodes + u
    n_film = mesh.film.shape[0]
    s6 = res.element_stress(n_film)
    sig = np.empty((n_film, 3, 3))
    for (i, j), c in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)), range(6),
                         strict=True):
        sig[:, i, j] = sig[:, j, i] = s6[:, c]
    q = x[mesh.film]
    e_m = 0.5 * (q[:, 2] + q[:, 3] - q[:, 0] - q[:, 1])
    e_m /= np.linalg.norm(e_m, axis=1)[:, None]
    e_h = 0.5 * (q[:, 1] + q[:, 2] - q[:, 0] - q[:, 3])
    e_h -= np.sum(e_h * e_m, axis=1)[:, None] * e_m
    e_h /= np.linalg.norm(e_h, axis=1)[:, None]
    s_m = np.einsum("ei,eij,ej->e", e_m, sig, e_m)
    s_h = np.einsum("ei,eij,ej->e", e_h, sig, e_h)
    s_mh = np.einsum("ei,eij,ej->e", e_m, sig, e_h)
    principal = 0.5 * (s_m + s_h) + np.hypot(0.5 * (s_m - s_h), s_mh)
    bands = mesh.rows - 1
    out = {"film_meridional": s_m.reshape(bands, mesh.across).mean(axis=1),
           "film_hoop": s_h.reshape(bands, mesh.across).mean(axis=1),
           "film_principal": principal.reshape(bands, mesh.across).max(axis=1)}
    out.update(_lobe_kinematics(mesh, x))
    # The seams are the tapes' lines: a tape's force is its stretch times EA.
    ea = mesh.tape_stiffness
    out["tape_force"] = np.zeros(bands) if ea is None else ea * out["tape_strain"]
    return out


def _lobe_kinematics(mesh: GoreMesh, x: np.ndarray) -> dict[str, np.ndarray]:
    """Seam and centre-line strains, the lobe's bulge and the seams' radial motion, per band.

    ``x`` is the deformed node array. The bulge is the centre line's offset from
    the seam line, normal to the seam line in the (radius, z) half-plane, minus the
    same offset before loading (zero for an arc-width gore on the surface).
    """
    rows, k = mesh.rows, mesh.across + 1
    before, after = mesh.nodes.reshape(rows, k, 3), x.reshape(rows, k, 3)
    mid = mesh.across // 2

    def strain(col: int) -> np.ndarray:
        l0 = np.linalg.norm(np.diff(before[:, col], axis=0), axis=1)
        return np.asarray(np.linalg.norm(np.diff(after[:, col], axis=0), axis=1) / l0 - 1.0)

    def offset(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rho = np.hypot(p[..., 0], p[..., 1])
        seam = np.column_stack([rho[:, 0], p[:, 0, 2]])
        tangent = np.gradient(seam, mesh.row_s, axis=0)
        tangent /= np.linalg.norm(tangent, axis=1)[:, None]
        outward = np.column_stack([tangent[:, 1], -tangent[:, 0]])
        rel = np.column_stack([rho[:, mid], p[:, mid, 2]]) - seam
        return np.sum(rel * outward, axis=1), rho[:, 0]

    (w0, rho0), (w1, rho1) = offset(before), offset(after)
    bulge, radial = w1 - w0, rho1 - rho0  # at the rows; the bands' values are the means
    return {"tape_strain": 0.5 * (strain(0) + strain(mesh.across)), "film_strain": strain(mid),
            "lobe_bulge": 0.5 * (bulge[1:] + bulge[:-1]),
            "seam_radial": 0.5 * (radial[1:] + radial[:-1])}


def _curvature(balloon: SizedBalloon, s: np.ndarray) -> np.ndarray:
    """|d theta/d s| of the design shape at arc lengths ``s`` (m), 1/m: the derivative of
    its theta polynomial in ``t = s/l``, over the meridian's length l."""
    length = balloon.meridian_length
    slope = balloon.design.polynomials.derivative()(np.asarray(s) / length)[:, 0]
    return np.asarray(np.abs(slope) / length)


def compare(balloon: SizedBalloon, mesh: GoreMesh, res: CcxResults,
            run_time: float = 0.0) -> FeaComparison:
    """The FE results of ``mesh`` against the model, band by band."""
    fe = _fe_stations(mesh, res)
    bands = mesh.rows - 1
    s = 0.5 * (mesh.row_s[1:] + mesh.row_s[:-1])
    t = mesh.thickness.reshape(bands, mesh.across)[:, 0]
    model = model_stations(balloon, mesh, s, t)
    lo, hi = mesh.row_s[0], mesh.row_s[-1]
    middle = (s >= lo + MIDDLE[0] * (hi - lo)) & (s <= lo + MIDDLE[1] * (hi - lo))
    if mesh.tape_stiffness is None:
        rel_tape = np.zeros(bands)
    else:
        rel_tape = fe["tape_force"] / model["tape_force"] - 1.0
    rel_m = fe["film_meridional"] / model["film_meridional"] - 1.0
    top = np.maximum(model["film_meridional"], model["film_hoop"])
    rel_h = (fe["film_hoop"] - model["film_hoop"]) / top
    return FeaComparison(
        s=s, middle=middle, tape_force_fe=fe["tape_force"], tape_force_model=model["tape_force"],
        film_meridional_fe=fe["film_meridional"],
        film_meridional_model=model["film_meridional"], film_hoop_fe=fe["film_hoop"],
        film_hoop_model=model["film_hoop"], rel_tape_force=rel_tape, rel_film_meridional=rel_m,
        rel_film_hoop=rel_h, tape_strain_fe=fe["tape_strain"], film_strain_fe=fe["film_strain"],
        strain_model=model["film_meridional"] / mesh.film_modulus,
        lobe_bulge_fe=fe["lobe_bulge"], seam_radial_fe=fe["seam_radial"],
        meridional_curvature=_curvature(balloon, s), film_principal_fe=fe["film_principal"],
        reaction=float(res.reaction[2] * mesh.n_gores / mesh.payload_weight),
        run_time=run_time, n_elements=int(mesh.film.shape[0]))


def _last_lines(text: str) -> str:
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return " | ".join(lines[-MESSAGE_LINES:])


def run_ccx(deck: str, *, ccx: str, timeout: float = TIMEOUT, threads: int = THREADS
            ) -> tuple[str, float]:
    """Run ``ccx`` on ``deck`` in a temporary folder; return the ``.dat`` text and the wall time.

    Raises
    ------
    ConvergenceError
        ccx exited with an error, did not finish the job or ran out of time;
        the message carries its last lines.
    """
    timeout = check_real("timeout", timeout, 0.0, math.inf, low_open=True, unit="s")
    threads = check_int("threads", threads, 1, 256)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), CCX_NPROC_STIFFNESS=str(threads),
               CCX_NPROC_EQUATION_SOLVER=str(threads))
    with tempfile.TemporaryDirectory(prefix="balloon-fea-") as tmp:
        Path(tmp, "balloon.inp").write_text(deck)
        start = time.perf_counter()
        try:
            proc = subprocess.run([ccx, "-i", "balloon"], cwd=tmp, env=env, timeout=timeout,
                                  capture_output=True, text=True, errors="replace", check=False)
        except subprocess.TimeoutExpired as exc:
            out = exc.stdout.decode(errors="replace") if isinstance(exc.stdout, bytes) else (
                exc.stdout or "")
            raise ConvergenceError(f"ccx ran out of its {timeout:g} s: {_last_lines(out)}",
                                   run_time=timeout) from None
        elapsed = time.perf_counter() - start
        log = proc.stdout + proc.stderr
        if proc.returncode != 0 or "Job finished" not in log or "*ERROR" in log:
            raise ConvergenceError(f"ccx failed (exit status {proc.returncode}): "
                                   f"{_last_lines(log)}", run_time=elapsed)
        return Path(tmp, "balloon.dat").read_text(errors="replace"), elapsed


def stabilisation(mesh: GoreMesh) -> float:
    """Ground-spring stiffness of the first step, N/m: STABILISATION x the mean nodal load."""
    p = mesh.nodes[mesh.film]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]), axis=1)
    load = np.sum(np.abs(mesh.pressure) * area) / mesh.nodes.shape[0]
    return STABILISATION * float(load)


def fea_check(balloon: SizedBalloon, gores: GorePattern, *, film_modulus: float,
              tape_stiffness: float | None = None, film_poisson: float = FILM_POISSON,
              across: int = ACROSS, along: int = ALONG, grading: float | None = None,
              title: str = "balloon",
              timeout: float = TIMEOUT, threads: int = THREADS,
              ccx: str | None = None) -> FeaOutcome:
    """Deck, ccx run and comparison of one balloon's float stresses.

    Parameters
    ----------
    balloon, gores
        The sized balloon (float design shape, build) and its gore pattern.
    film_modulus : float
        Pa (> 0).
    tape_stiffness : float, optional
        EA of one tape, N (> 0); with tapes only.
    film_poisson : float
        In [0, 0.5).
    across, along : int
        Mesh density (see :func:`gores.fe_mesh.gore_mesh`).
    grading : float, optional
        Rows closed up near the fittings (see :func:`gores.fe_mesh.gore_mesh`).
    title : str
        The deck's heading.
    timeout : float
        Wall time ccx may take, s (> 0).
    threads : int
        Threads ccx may use (OMP_NUM_THREADS), >= 1.
    ccx : str, optional
        The ccx executable; default ``ccx`` on PATH (None there: no run).

    Returns
    -------
    FeaOutcome

    Raises
    ------
    InputError
        A value out of range.
    ConvergenceError
        ccx failed or did not converge (its last messages in the text).
    """
    mesh = gore_mesh(balloon, gores, film_modulus=film_modulus, film_poisson=film_poisson,
                     tape_stiffness=tape_stiffness, across=across, along=along,
                     grading=grading)
    deck = fe_deck(mesh, title=title, stabilisation=stabilisation(mesh))
    exe = ccx if ccx is not None else shutil.which("ccx")
    if exe is None:
        return FeaOutcome(deck, None, "ccx (CalculiX) is not on PATH: the deck was written, "
                                      "not run")
    if not Path(exe).exists() and shutil.which(exe) is None:
        raise InputError(f"ccx = {exe!r} is not an executable", key="ccx")
    dat, elapsed = run_ccx(deck, ccx=exe, timeout=timeout, threads=threads)
    cmp = compare(balloon, mesh, read_dat(dat), elapsed)
    w = cmp.worst()
    msg = (f"ccx ran {elapsed:.1f} s on {cmp.n_elements} elements; middle 80% of the meridian: "
           f"tape force within {100 * w['rel_tape_force']:.1f}%, film meridional "
           f"{100 * w['rel_film_meridional']:.1f}%, hoop {100 * w['rel_film_hoop']:.1f}% "
           f"of the larger stress")
    return FeaOutcome(deck, cmp, msg)

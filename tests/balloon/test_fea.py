"""The FE check: ccx runs on a coarse deck of a tapeless and of the capped balloon.

What the coarse deck must show (the figures at two densities are in docs/fea.md):

- equilibrium: the support's reaction is a small part of the gore's payload;
- the meridional force across each parallel, tapes plus film, is the shape
  model's ``T`` (the FE's own balance, against the independent shape solver);
- a tapeless envelope: wherever the FE film is close to uniaxial (its hoop
  stress under a tenth of the meridional), its meridional stress is the
  model's ``T/(2*pi*r*t)`` within 5%.

Without ccx the tests that need it are skipped; the runner's own behaviour
(no ccx, a failing ccx, a ccx out of time) is tested with stand-in programs.
"""

from __future__ import annotations

import math
import shutil
import stat

import numpy as np
import pytest

from balloon import fea
from balloon.fea import float_film_modulus
from balloon.mission import load_mission
from balloon.pipeline import cut_mission_gores, size_mission
from envelope import ConvergenceError
from tests.helpers import EXAMPLES

CCX = shutil.which("ccx")
needs_ccx = pytest.mark.skipif(CCX is None, reason="ccx (CalculiX) is not on PATH")
#: The deck's defaults for capped.toml: the film table's modulus at the float air
#: temperature (242.6 K) and tapes.stiffness.
E_FILM = float_film_modulus(size_mission(load_mission(EXAMPLES / "capped.toml")))
EA_TAPE = load_mission(EXAMPLES / "capped.toml").tapes.stiffness
#: How much stiffer the stiff runs are.
STIFFER = 5.0
#: The coarse deck of the normal tests.
COARSE = {"across": 2, "along": 16}

#: Seconds each (a forked figure worker / a CalculiX run): in the slow set.
pytestmark = pytest.mark.slow


def _capped():
    m = load_mission(EXAMPLES / "capped.toml")
    b = size_mission(m)
    return m, b, cut_mission_gores(m, b)


def _tapeless():
    m = load_mission(EXAMPLES / "capped.toml")
    m = m.model_copy(update={"caps": (), "tapes": None})
    b = size_mission(m)
    return m, b, cut_mission_gores(m, b)


def _ring_force(balloon, c: fea.FeaComparison, n: int, tapes: bool) -> np.ndarray:
    """Tapes plus film across the parallel at each station (FE), N."""
    lam = balloon.length_scale
    r = balloon.design.sample(c.s / lam).r * lam
    t = balloon.build.thickness(balloon.areal_density, c.s, balloon.meridian_length)
    film = 2.0 * math.pi * r * t * c.film_meridional_fe
    return film + (n * c.tape_force_fe if tapes else 0.0)


def _tension(balloon, s: np.ndarray) -> np.ndarray:
    lam = balloon.length_scale
    return 2.0 * math.pi * balloon.design.sample(s / lam).Q * balloon.weight


@pytest.fixture(scope="module")
def tapeless_runs():
    """The tapeless balloon at the float modulus and five times stiffer (2.9 GPa; ten
    times, 5.8 GPa, does not converge on this coarse deck)."""
    m, b, g = _tapeless()
    return b, g, {e: fea.fea_check(b, g, film_modulus=e, ccx=CCX, **COARSE)
                  for e in (E_FILM, STIFFER * E_FILM)}


@needs_ccx
def test_tapeless_film_stress_where_the_film_is_uniaxial(tapeless_runs):
    b, g, runs = tapeless_runs
    out = runs[E_FILM]
    c = out.comparison
    assert c is not None and "ccx ran" in out.message
    assert abs(c.reaction) < 0.1
    assert np.all(c.tape_force_fe == 0.0)
    mid = c.middle
    uniaxial = mid & (np.abs(c.film_hoop_fe) < 0.1 * c.film_meridional_fe)
    assert uniaxial.sum() >= 0.5 * mid.sum()
    assert np.max(np.abs(c.rel_film_meridional[uniaxial])) < 0.05
    total = _ring_force(b, c, g.count, tapes=False)
    assert np.allclose(total[uniaxial], _tension(b, c.s[uniaxial]), rtol=0.05)


@needs_ccx
def test_a_stiffer_film_moves_the_fe_onto_the_inextensible_model(tapeless_runs):
    # The model's shape is the inextensible limit: near the apex, where the film
    # stretches most, the elastic FE film turns biaxial; five times the modulus
    # must bring the FE a good deal closer to the model there.
    _, _, runs = tapeless_runs
    soft, stiff = (runs[e].comparison.worst()["rel_film_meridional"]
                   for e in (E_FILM, STIFFER * E_FILM))
    assert stiff < 0.5 * soft


@pytest.fixture(scope="module")
def capped_runs():
    """capped.toml's balloon at the deck's defaults and with film and tapes five times stiffer
    (the same film share phi)."""
    m, b, g = _capped()
    return m, b, g, {k: fea.fea_check(b, g, film_modulus=k * E_FILM, tape_stiffness=k * EA_TAPE,
                                      ccx=CCX, **COARSE).comparison for k in (1.0, STIFFER)}


@needs_ccx
def test_the_film_strains_more_than_the_tapes_by_the_lobes_bulge(capped_runs):
    # Shell kinematics: a film line that moves out by w from the seams, on a meridian of
    # curvature kappa, stretches w*kappa more than the seams. The FE's own displacements
    # must show it: this is why its film carries more than the model's share.
    *_, runs = capped_runs
    c = runs[1.0]
    m = c.middle
    excess = c.film_strain_fe[m] - c.tape_strain_fe[m]
    kinematic = c.lobe_bulge_fe[m] * c.meridional_curvature[m]
    assert np.sum(excess > 0.2 * c.tape_strain_fe[m]) >= 0.5 * m.sum()
    # To a tenth of its peak at every station: the strains are chords of elements 7-11 m
    # long, the bulge their ends' mean.
    assert np.all(np.abs(excess - kinematic) < 0.1 * np.max(excess))
    assert np.all(c.lobe_bulge_fe[m] > 0.0)
    # Where the lobes bulge most the seams have moved in towards the axis.
    assert c.seam_radial_fe[m][np.argmax(c.lobe_bulge_fe[m])] < 0.0
    # The model has the tapes and film strained alike, so it gives the tapes more.
    assert np.all(c.tape_force_fe[m] < c.tape_force_model[m])


@needs_ccx
def test_stiffer_film_and_tapes_do_not_bring_the_sharing_onto_the_model(capped_runs):
    # The bulge of a shallow lobe grows as the square root of the film's hoop surplus,
    # faster than the strains it is compared with: five times the stiffness leaves the
    # film's excess strain a larger part of the tape's (docs/fea.md#why-the-sharing-differs).
    *_, runs = capped_runs

    def excess(c):
        m = c.middle
        return np.median((c.film_strain_fe[m] - c.tape_strain_fe[m]) / c.tape_strain_fe[m])

    assert excess(runs[STIFFER]) > 2.0 * excess(runs[1.0]) > 0.0


@needs_ccx
def test_capped_tapes_and_film_carry_the_shape_models_force(capped_runs):
    m, b, g, runs = capped_runs
    c = runs[1.0]
    assert abs(c.reaction) < 0.02
    below_caps = c.middle & (c.s < b.meridian_length - max(cap.length for cap in m.caps))
    total = _ring_force(b, c, g.count, tapes=True)
    assert np.allclose(total[below_caps], _tension(b, c.s[below_caps]), rtol=0.05)
    assert np.all(c.tape_force_fe[c.middle] > 0.0)
    assert np.all(c.film_meridional_fe[c.middle] > 0.0)
    # The table has one row per station and no NaN.
    rows = c.csv().splitlines()
    assert rows[0].split(",") == [*fea.COLUMNS, "compared"] and len(rows) == c.s.size + 1
    assert "nan" not in c.csv().lower()


def test_without_ccx_the_deck_is_returned_and_it_says_so(monkeypatch):
    m, b, g = _tapeless()
    monkeypatch.setattr(fea.shutil, "which", lambda name: None)
    out = fea.fea_check(b, g, film_modulus=E_FILM, **COARSE)
    assert out.comparison is None
    assert "not on PATH" in out.message and "\n" not in out.message
    assert out.deck.startswith("*HEADING")


def _fake(tmp_path, body: str) -> str:
    exe = tmp_path / "ccx"
    exe.write_text("#!/bin/sh\n" + body + "\n")
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    return str(exe)


def test_a_failing_ccx_raises_with_its_last_messages(tmp_path):
    m, b, g = _tapeless()
    exe = _fake(tmp_path, 'echo " divergence"; echo " *ERROR: too many cutbacks"; exit 201')
    with pytest.raises(ConvergenceError, match="too many cutbacks") as err:
        fea.fea_check(b, g, film_modulus=E_FILM, ccx=exe, **COARSE)
    assert "exit status 201" in str(err.value)


def test_a_ccx_that_runs_out_of_time_raises(tmp_path):
    m, b, g = _tapeless()
    exe = _fake(tmp_path, 'echo " STEP 1"; exec sleep 30')
    with pytest.raises(ConvergenceError, match="ran out of its 0.5 s"):
        fea.fea_check(b, g, film_modulus=E_FILM, ccx=exe, timeout=0.5, **COARSE)


@needs_ccx
@pytest.mark.slow
def test_the_default_deck_balances_the_capped_balloon():
    # The default density (4 x 24, about a minute on one loaded core): tapes plus film
    # carry the shape model's T below the caps, measured within 3.2% (docs/fea.md).
    m, b, g = _capped()
    c = fea.fea_check(b, g, film_modulus=E_FILM, tape_stiffness=EA_TAPE, ccx=CCX).comparison
    assert abs(c.reaction) < 0.02
    below_caps = c.middle & (c.s < b.meridian_length - max(cap.length for cap in m.caps))
    total = _ring_force(b, c, g.count, tapes=True)
    assert np.allclose(total[below_caps], _tension(b, c.s[below_caps]), rtol=0.05)

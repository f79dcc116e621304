"""Issue 14, second round: each way found to break the promises, kept fixed.

Reading the mission file (bounded, never blocking), one-line messages with no
raw control characters, the output write step (targets checked first, the
product named, no empty folder after a full disk), HOME that cannot be used,
the documented ranges (many --tau values, launch altitudes), and the Python
API misused (immutable results, arguments of the wrong kind).
"""

from __future__ import annotations

import errno
import json
import math
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import export.atomic
from envelope import atmosphere
from envelope.ascent import TAU_MAX, solve_ascent, solve_ascent_series
from envelope.design import solve_design
from envelope.errors import InputError
from envelope.limits import (
    MIN_ALTITUDE_STEP,
    check_launch_altitude,
    highest_launch_altitude,
    lowest_launch_altitude,
)
from export.atomic import write_bytes, write_files
from export.cli import EXIT_FAILURE, EXIT_INPUT, TAU_COUNT_MAX, main, one_line
from export.readfile import MISSION_MAX_BYTES, parse_toml, read_mission_bytes
from tests.helpers import LIGHT, assert_one_line, snapshot


def _cli(argv: list[str], capsys) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def _light_text(**edits: str) -> str:
    """The light example with ``key = value`` lines replaced (key as in the file)."""
    lines = []
    for line in LIGHT.read_text().splitlines():
        key = line.split("=", 1)[0].strip()
        lines.append(f"{key} = {edits.pop(key)}" if key in edits and "=" in line else line)
    assert not edits, f"keys not in the light example: {edits}"
    return "\n".join(lines) + "\n"


def _design_fails(tmp_path: Path, capsys, mission: Path | str, *words: str) -> str:
    out = tmp_path / "out"
    code, stdout, err = _cli(["design", str(mission), "--out", str(out), "--quiet"], capsys)
    line = assert_one_line(code, err, EXIT_INPUT, *words)
    assert stdout == "" and not out.exists()
    return line


# -- reading the mission file ------------------------------------------------------------------

def test_dev_zero_is_refused_without_reading(tmp_path, capsys):
    _design_fails(tmp_path, capsys, "/dev/zero", "/dev/zero", "character device",
                  "not a regular file")


def test_a_fifo_is_refused_without_blocking(tmp_path, capsys):
    fifo = tmp_path / "mission.toml"
    os.mkfifo(fifo)
    # No writer ever opens the FIFO: a blocking open or read would hang here; the alarm
    # turns a hang into a failure instead of a stuck suite.
    old = signal.signal(signal.SIGALRM, lambda *a: pytest.fail("reading a FIFO blocked"))
    signal.alarm(10)
    try:
        _design_fails(tmp_path, capsys, fifo, "mission.toml", "pipe (FIFO)")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def test_a_file_over_the_size_limit_is_refused(tmp_path):
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * MISSION_MAX_BYTES + b"\n")
    with pytest.raises(InputError, match=f"larger than {MISSION_MAX_BYTES} bytes"):
        read_mission_bytes(big)
    ok = tmp_path / "ok.toml"
    ok.write_bytes(b"#" * (MISSION_MAX_BYTES - 1) + b"\n")
    assert read_mission_bytes(ok) == ok.read_bytes()


def test_deep_nesting_is_one_input_error(tmp_path, capsys):
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 600 + "]" * 600 + "\n")
    _design_fails(tmp_path, capsys, deep, "deep.toml", "nested too deep")
    with pytest.raises(InputError, match="nested too deep"):
        parse_toml(b"x = " + b"{a = " * 600 + b"1" + b"}" * 600, "inline")


def test_an_integer_past_pythons_digit_limit_is_one_input_error(tmp_path, capsys):
    f = tmp_path / "digits.toml"
    f.write_text(_light_text(mass="1" + "0" * 5000))
    _design_fails(tmp_path, capsys, f, "digits.toml", f"more than {sys.get_int_max_str_digits()}")


def test_an_integer_too_large_for_a_float_names_the_key(tmp_path, capsys):
    f = tmp_path / "huge.toml"
    f.write_text(_light_text(mass="1" + "0" * 400))
    line = _design_fails(tmp_path, capsys, f, "payload.mass", "out of range", "allowed range")
    assert len(line) < 200, line


# -- one line, nothing raw ------------------------------------------------------------------------

CONTROL = "\n\x1b[31m\r\x07\u2028"


def test_one_line_escapes_every_control_character():
    text = one_line(f"a{CONTROL}b")
    assert text.isprintable() and text.startswith("a") and text.endswith("b")
    assert "\\n" in text and "\\x1b" in text and "\\u2028" in text


def test_control_characters_in_a_key_are_escaped(tmp_path, capsys):
    f = tmp_path / "mission.toml"
    f.write_text(LIGHT.read_text().replace("[payload]\n",
                                           '[payload]\n"ma\\nss\\u001b[31m" = 1.0\n', 1))
    line = _design_fails(tmp_path, capsys, f, "ma\\nss\\x1b[31m", "not a mission key")
    assert line.isprintable()


def test_control_characters_in_the_mission_path_are_escaped(tmp_path, capsys):
    f = tmp_path / f"x{CONTROL}y.toml"
    f.write_text("[payload]\nmass = -1.0\n")
    line = _design_fails(tmp_path / "w", capsys, f, "x\\n\\x1b[31m")
    assert line.isprintable()
    missing = tmp_path / "gone\n\x1b[2J.toml"
    line = _design_fails(tmp_path / "v", capsys, missing, "does not exist")
    assert line.isprintable()


# -- the write step ---------------------------------------------------------------------------

@pytest.fixture
def old_set(tmp_path) -> Path:
    folder = tmp_path / "out"
    write_files(folder, {"a.txt": b"old a", "loads.md": b"old loads", "z.txt": b"old z"},
                create=True)
    return folder


NEW = {"a.txt": b"new a", "loads.md": b"new loads", "z.txt": b"new z"}


def test_a_target_that_is_a_folder_stops_the_write_before_any_rename(old_set):
    (old_set / "loads.md").unlink()
    (old_set / "loads.md").mkdir()
    with pytest.raises(OSError) as info:
        write_files(old_set, NEW)
    assert info.value.filename == str(old_set / "loads.md") and "folder" in info.value.strerror
    assert (old_set / "a.txt").read_bytes() == b"old a"  # renamed first otherwise
    assert sorted(os.listdir(old_set)) == ["a.txt", "loads.md", "z.txt"]


def test_the_cli_names_the_product_that_cannot_be_replaced(tmp_path, capsys):
    out = tmp_path / "out"
    (out / "loads.md").mkdir(parents=True)
    code, _, err = _cli(["design", str(LIGHT), "--out", str(out), "--quiet"], capsys)
    line = assert_one_line(code, err, EXIT_FAILURE, str(out / "loads.md"), "folder")
    assert ".tmp" not in line
    assert sorted(os.listdir(out)) == ["loads.md"]


def test_a_full_disk_names_the_file_and_leaves_no_new_folder(tmp_path, monkeypatch, capsys):
    real = export.atomic._stage
    calls = []

    def full(path, data):
        calls.append(path)
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
        return real(path, data)

    monkeypatch.setattr(export.atomic, "_stage", full)
    out = tmp_path / "new" / "deeper"
    code, _, err = _cli(["design", str(LIGHT), "--out", str(out), "--quiet"], capsys)
    line = assert_one_line(code, err, EXIT_FAILURE, str(calls[2]), "No space left")
    assert ".tmp" not in line
    assert not (tmp_path / "new").exists()


def test_a_write_error_names_the_product_not_the_staged_file(old_set, monkeypatch):
    def broken_fsync(fd):
        raise OSError(errno.EIO, os.strerror(errno.EIO))

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(OSError) as info:
        write_files(old_set, NEW)
    assert info.value.filename == str(old_set / "a.txt")
    assert snapshot(old_set) == {"a.txt": b"old a", "loads.md": b"old loads", "z.txt": b"old z"}


def test_plot_onto_a_folder_is_refused_and_nothing_is_staged_in_its_parent(tmp_path, capsys):
    target = tmp_path / "dir"
    target.mkdir()
    code, out, err = _cli(["shape", "--sigma", "0.5", "--plot", str(target)], capsys)
    assert_one_line(code, err, EXIT_INPUT, "--plot", "is a folder")
    with pytest.raises(OSError) as info:
        write_bytes(target, b"png")
    assert info.value.errno == errno.EISDIR and info.value.filename == str(target)
    assert sorted(os.listdir(tmp_path)) == ["dir"] and not any(target.iterdir())


def test_a_stale_journal_that_names_foreign_files_is_ignored(old_set):
    """Recovery renames only staged files of ours onto plain names in the folder."""
    (old_set / "evil").write_bytes(b"x")
    (old_set / export.atomic.JOURNAL).write_text(json.dumps(
        [["evil", "a.txt"], [".z.txt.balloon-abc.tmp", "../escape"], "junk"]))
    write_files(old_set, NEW)
    assert snapshot(old_set) == {**NEW, "evil": b"x"}
    assert not (old_set.parent / "escape").exists()


# -- HOME that cannot be used --------------------------------------------------------------------

def _home_cases(tmp_path: Path) -> dict[str, str]:
    a_file = tmp_path / "home-is-a-file"
    a_file.write_text("x")
    return {"missing": str(tmp_path / "no-such-home"), "a-file": str(a_file),
            "proc": "/proc/self/fdinfo"}


@pytest.mark.parametrize("case", ["missing", "a-file", "proc"])
def test_bad_input_with_an_unusable_home_prints_one_line(case, tmp_path):
    home = _home_cases(tmp_path)[case]
    bad = tmp_path / "bad.toml"
    bad.write_text(_light_text(mass="-1.0"))
    env = {k: v for k, v in os.environ.items()
           if k not in ("MPLCONFIGDIR", "XDG_CONFIG_HOME", "XDG_CACHE_HOME")}
    env["HOME"] = home
    proc = subprocess.run([sys.executable, "-m", "export.cli", "design", str(bad), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, env=env,
                          cwd=tmp_path, timeout=120)
    assert_one_line(proc.returncode, proc.stderr, EXIT_INPUT, "payload.mass")
    assert not Path(home).is_dir() or case == "proc"  # the missing HOME was not created


def test_a_whole_job_with_home_a_regular_file_is_silent(tmp_path):
    """ezdxf and matplotlib both load (DXF and PNG products); neither may complain."""
    home = _home_cases(tmp_path)["a-file"]
    mission = tmp_path / "m.toml"
    mission.write_text(_light_text(steps="2"))
    env = {k: v for k, v in os.environ.items()
           if k not in ("MPLCONFIGDIR", "XDG_CONFIG_HOME", "XDG_CACHE_HOME")}
    env["HOME"] = home
    proc = subprocess.run([sys.executable, "-m", "export.cli", "design", str(mission), "--out",
                           str(tmp_path / "out"), "--quiet"], capture_output=True, text=True,
                          env=env, cwd=tmp_path, timeout=300)
    assert (proc.returncode, proc.stderr) == (0, "")
    assert (tmp_path / "out" / "gore.dxf").exists() and (tmp_path / "out" / "gore.png").exists()


def test_prepare_environment_keeps_a_usable_home(tmp_path, monkeypatch):
    from export.environ import prepare_environment

    for var in ("MPLCONFIGDIR", "XDG_CONFIG_HOME", "XDG_CACHE_HOME"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))
    assert prepare_environment() == {}
    monkeypatch.setenv("HOME", str(tmp_path / "missing"))
    set_ = prepare_environment()
    assert sorted(set_) == ["MPLCONFIGDIR", "XDG_CACHE_HOME", "XDG_CONFIG_HOME"]
    assert not (tmp_path / "missing").exists()


# -- documented ranges -----------------------------------------------------------------------

def test_a_sweep_of_more_taus_than_the_old_step_budget(capsys):
    """2500 values from 1 to TAU_MAX: more landings than the old global budget of 2000."""
    design = solve_design(1.0)
    taus = np.geomspace(1.0, TAU_MAX, 2500)
    shapes = solve_ascent_series(design, taus)
    assert len(shapes) == 2500 and shapes[-1].tau == TAU_MAX
    # An independent check of the last: the force balance tau*V = 1 + Lam*A_d.
    s = shapes[-1]
    assert abs(s.tau * s.volume - (1.0 + s.lam * s.design_area)) < 1e-7


def test_balloon_shape_with_2100_tau_values(capsys):
    taus = [f"{t:.10g}" for t in np.geomspace(1.0, TAU_MAX, 2100)]
    code, out, err = _cli(["shape", "--sigma", "0.5", "--json", "--tau", *taus], capsys)
    assert (code, err) == (0, "")
    objs = json.loads(out)
    assert len(objs) == 2100 and objs[-1]["tau"] == TAU_MAX


def test_too_many_tau_values_on_the_command_line(capsys):
    code, out, err = _cli(["shape", "--sigma", "0.5", "--tau",
                           *["2"] * (TAU_COUNT_MAX + 1)], capsys)
    assert_one_line(code, err, EXIT_INPUT, "--tau", f"at most {TAU_COUNT_MAX}")
    assert out == ""


def test_lowest_launch_altitude_against_the_atmosphere():
    """Checked with volume_ratio, the atmosphere's own tau: within the limit at the
    returned altitude, beyond it a metre below."""
    assert lowest_launch_altitude(36000.0) == 0.0  # tau(0) = 169 there
    for h_float in (68000.0, 75000.0, 86000.0):
        low = lowest_launch_altitude(h_float)
        assert 0.0 < low < h_float
        assert atmosphere.volume_ratio(low, h_float) <= TAU_MAX
        assert atmosphere.volume_ratio(low - 1.0, h_float) > TAU_MAX


def test_float_above_the_solver_range_names_the_launch_altitude(tmp_path, capsys):
    f = tmp_path / "high.toml"
    f.write_text(_light_text(altitude="70000.0"))
    low = lowest_launch_altitude(70000.0)
    _design_fails(tmp_path, capsys, f, "ascent.launch_altitude = 0.0", f"[{low:g}, ")


def test_launch_a_rounding_step_below_float(tmp_path, capsys):
    f = tmp_path / "close.toml"
    f.write_text(_light_text(launch_altitude=repr(math.nextafter(30000.0, 0.0))))
    _design_fails(tmp_path, capsys, f, "ascent.launch_altitude = 29999.999999999996",
                  "allowed range", "ascent steps")
    high = highest_launch_altitude(30000.0, 16)
    assert high == pytest.approx(30000.0 - 15 * MIN_ALTITUDE_STEP)
    assert check_launch_altitude(high, 30000.0, 16) == high
    steps = np.linspace(high, 30000.0, 16)
    assert np.all(np.diff(steps) > 0.0)


# -- the Python API ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def shape():
    return solve_design(0.5)


def test_result_arrays_cannot_be_made_writable_or_resized(shape):
    r_max = shape.r_max
    arrays = [shape.states, shape.design_radius, shape.sample(11).r,
              shape.meridian(10.0, 1.0e4, 0.06, 11).r]
    for a in arrays:
        with pytest.raises(ValueError):
            a.setflags(write=True)
        with pytest.raises(ValueError):
            a.resize(3, refcheck=False)
        with pytest.raises(ValueError):
            a[0] = 1.0
    assert shape.r_max == r_max and shape.states.shape[1] > 3


@pytest.mark.parametrize("call, name", [
    pytest.param(lambda d: solve_design(10**400), "sigma", id="sigma=10**400"),
    pytest.param(lambda d: solve_design(0.5, mesh=None), "mesh", id="design-mesh=None"),
    pytest.param(lambda d: solve_ascent_series(d, 2.0), "taus", id="taus=2.0"),
    pytest.param(lambda d: solve_ascent_series(d, np.array(2.0)), "taus", id="taus=array(2.0)"),
    pytest.param(lambda d: solve_ascent_series(d, [2.0], mesh=None), "mesh", id="mesh=None"),
    pytest.param(lambda d: solve_ascent_series(d, [2.0], progress=5), "progress",
                 id="progress=5"),
    pytest.param(lambda d: solve_ascent(d, 10**400), "tau", id="tau=10**400"),
])
def test_misused_api_raises_input_error_naming_the_argument(shape, call, name):
    with pytest.raises(InputError) as info:
        call(shape)
    assert str(info.value).startswith(name), str(info.value)
    assert info.value.key == name


@pytest.mark.parametrize("s, words", [
    pytest.param([math.nan], "finite", id="nan"),
    pytest.param([0.0, math.inf], "finite", id="inf"),
    pytest.param(2.5, "1-D", id="a-bare-float"),
    pytest.param([[0.5]], "1-D", id="2-D"),
    pytest.param([-0.5], "-0.5", id="below-0"),
    pytest.param(True, "1-D", id="bool"),
])
def test_sample_refuses_bad_stations_with_the_right_reason(shape, s, words):
    with pytest.raises(InputError, match="arc length") as info:
        shape.sample(s)
    assert words in str(info.value)
    if isinstance(s, float) and 0 <= s <= shape.length:
        assert "must lie in" not in str(info.value)  # the old message, wrong for 2.5



# -- very large jobs ----------------------------------------------------------------------------

def test_a_job_of_too_many_steps_times_gores_is_refused_before_the_ascent(tmp_path, capsys,
                                                                          monkeypatch):
    """1000 gores x 31 steps: over JOB_SIZE_MAX, refused with both keys named, and before
    a single ascent shape is solved."""
    import envelope.sizing
    from export.job import JOB_SIZE_MAX

    def no_ascent(*args, **kwargs):
        raise AssertionError("the ascent was solved before the size check")

    monkeypatch.setattr("export.job.ascent_states", no_ascent)
    assert envelope.sizing.ascent_states is not no_ascent
    f = tmp_path / "big.toml"
    text = _light_text(steps=str(JOB_SIZE_MAX // 1000 + 1))
    f.write_text(text.replace("film_width = 1.6", "count = 1000"))
    _design_fails(tmp_path, capsys, f, "ascent.steps = 31", "1000 gores", "gores.count",
                  f"at most {JOB_SIZE_MAX}", "ascent.steps <= 30")


def test_the_light_example_at_the_size_limit_is_accepted():
    from export.job import JOB_SIZE_MAX, check_job_size

    check_job_size(JOB_SIZE_MAX // 54, 54)  # no error at the limit
    with pytest.raises(InputError, match="gores.film_width"):
        check_job_size(JOB_SIZE_MAX // 54 + 1, 54, "gores.film_width")


def test_a_home_of_another_user_is_redirected(tmp_path, monkeypatch):
    """What an ordinary user with HOME=/root meets (this suite runs as root, for whom no
    folder is closed): every look inside HOME fails with PermissionError. Simulated at
    the os level; the redirection is then checked with ezdxf's and matplotlib's own
    path functions."""
    import ezdxf._options
    import matplotlib

    from export.environ import prepare_environment

    foreign = tmp_path / "root"
    foreign.mkdir()
    real_stat, real_mkdir = os.stat, os.mkdir

    def closed(path) -> bool:
        p = os.fspath(path)
        return p.startswith(str(foreign)) and p != str(foreign)

    def stat(path, *args, **kwargs):
        if closed(path):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fspath(path))
        return real_stat(path, *args, **kwargs)

    def mkdir(path, *args, **kwargs):
        if closed(path):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fspath(path))
        return real_mkdir(path, *args, **kwargs)

    for var in ("MPLCONFIGDIR", "XDG_CONFIG_HOME", "XDG_CACHE_HOME"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("HOME", str(foreign))
    monkeypatch.setattr(os, "stat", stat)
    monkeypatch.setattr(os, "mkdir", mkdir)
    with pytest.raises(PermissionError):  # what ezdxf met before: its config lookup fails
        ezdxf._options.config_home_path().joinpath("ezdxf.ini").exists()
    redirected = prepare_environment()
    assert sorted(redirected) == ["MPLCONFIGDIR", "XDG_CACHE_HOME", "XDG_CONFIG_HOME"]
    config = ezdxf._options.config_home_path()
    assert not str(config).startswith(str(foreign))
    assert config.joinpath("ezdxf.ini").exists() is False  # no PermissionError now
    assert matplotlib._get_config_or_cache_dir(lambda: None) == redirected["MPLCONFIGDIR"]

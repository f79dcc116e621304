"""The ``balloon`` console command.

``balloon shape --sigma S [--tau T ...] [--json] [--plot FILE.png]``
    the nondimensional design or ascent shape (docs/outputs.md#shape-json);
``balloon design [MISSION.toml] --out DIR``
    the whole job on a mission file, or on the built-in example mission;
``balloon sweep MISSION.toml --payload KG... --altitude M... [--areal-density KG_M2...]
[--jobs N] --out DIR``
    size every combination in parallel into ``DIR/sweep.csv`` and ``DIR/sweep.png``.

Exit status: 0 done; 1 a file could not be written (nothing is left
half-written); 2 bad input (one line on stderr naming the value and its
allowed range, no traceback, no files written); 3 a solver did not converge
(its diagnostics on stderr); 130 interrupted (SIGINT or SIGTERM: one line,
the output folder holds its old files or the complete new set).

Only the standard library is imported at module level: the signal handlers
are in place before the solvers (CasADi takes about half a second to import)
are loaded, so an interrupt during the imports is handled like any other.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path

EXIT_FAILURE = 1
EXIT_INPUT = 2
EXIT_CONVERGENCE = 3
EXIT_INTERRUPTED = 130

#: Most --tau values one ``balloon shape`` solves (one sweep; 10000 take about 10 s).
TAU_COUNT_MAX = 10000


class _OneLineParser(argparse.ArgumentParser):
    """A parser whose errors are one line on stderr (exit 2), no usage block."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(EXIT_INPUT, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _OneLineParser(prog="balloon", description=(
        "Structural design of zero-pressure natural-shape scientific balloons."))
    sub = p.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)

    sh = sub.add_parser("shape", help="solve a design or ascent shape (nondimensional)")
    sh.add_argument("--sigma", required=True, metavar="S",
                    help="shape factor Sigma, in [0, 4]")
    sh.add_argument("--tau", nargs="+", metavar="T",
                    help="volume ratio(s) V_design/V, in [1, 10000]; several are solved "
                         "as one warm-started sweep")
    sh.add_argument("--json", action="store_true", help="print JSON instead of a summary")
    sh.add_argument("--plot", metavar="FILE.png", help="also draw the profile(s) to a PNG")

    de = sub.add_parser("design", help="run the whole job on a mission file")
    de.add_argument("mission", nargs="?", help="mission TOML file (default: built-in example)")
    de.add_argument("--out", required=True, metavar="DIR", help="output folder")
    de.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    de.add_argument("--usda", action="store_true",
                    help="also write balloon.usda, the USD scene as text (balloon.usdc, the "
                         "same scene as a binary crate, is always written)")
    de.add_argument("--no-html", action="store_true",
                    help="skip report.html (the report as a web page with a 3D viewer)")

    sw = sub.add_parser("sweep", help="size every payload x altitude x film of a mission")
    sw.add_argument("mission", help="mission TOML file: every key but the swept ones")
    sw.add_argument("--payload", nargs="+", required=True, metavar="KG",
                    help="payload masses, kg, > 0")
    sw.add_argument("--altitude", nargs="+", required=True, metavar="M",
                    help="float altitudes, m, in (0, 86000]")
    sw.add_argument("--areal-density", nargs="+", metavar="KG_M2",
                    help="envelope areal densities, kg/m^2, > 0 (default: the mission's)")
    sw.add_argument("--jobs", metavar="N", help="worker processes (default: all cores)")
    sw.add_argument("--out", required=True, metavar="DIR", help="output folder")
    sw.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    return p


def _number(name: str, text: str, low: float, high: float) -> float:
    """``text`` as a number in [low, high], or an InputError naming both."""
    from envelope.errors import InputError
    from envelope.validate import check_real

    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{name} = {text.strip()!r} is not a number; allowed range "
                         f"[{low:g}, {high:g}]") from None
    return check_real(name, value, low, high)


def _protect_negative_numbers(argv: Sequence[str]) -> list[str]:
    """Let argparse take ``--sigma -1e-3`` or ``--tau -inf`` as values, not options.

    argparse reads any word starting with '-' that is not a plain negative
    integer or decimal as an option; a leading space makes it a value (float()
    ignores the space), so the range check can name it.
    """
    out = []
    for word in argv:
        if word.startswith("-") and not word.startswith("--"):
            try:
                float(word)
            except ValueError:
                pass
            else:
                word = " " + word
        out.append(word)
    return out


def _check_plot_path(path: str) -> None:
    from envelope.errors import InputError

    target = Path(path).expanduser()
    if target.is_dir():
        raise InputError(f"--plot {path!r} is a folder; allowed: a PNG file name, e.g. "
                         f"{str(target / 'shape.png')!r}")
    folder = target.resolve().parent
    if not folder.is_dir() or not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"--plot {path!r}: folder {str(folder)!r} does not exist or is "
                         "not writable")


def _shape(args: argparse.Namespace) -> int:
    from envelope.ascent import TAU_MAX, solve_ascent_series
    from envelope.design import SIGMA_MAX, solve_design
    from envelope.errors import InputError

    sigma = _number("--sigma", args.sigma, 0.0, SIGMA_MAX)
    if len(args.tau or []) > TAU_COUNT_MAX:
        raise InputError(f"--tau: {len(args.tau)} values given; allowed: at most "
                         f"{TAU_COUNT_MAX} values in one run")
    taus = [_number("--tau", t, 1.0, TAU_MAX) for t in args.tau or []]
    if args.plot:
        _check_plot_path(args.plot)
    design = solve_design(sigma)
    shapes = list(solve_ascent_series(design, taus)) if taus else [design]
    if args.plot:
        from .plots import write_shape_plot

        write_shape_plot(design, shapes, args.plot)
    objs = [s.summary() for s in shapes]
    if args.json:
        print(json.dumps(objs[0] if len(objs) == 1 and len(taus) <= 1 else objs, indent=2))
        return 0
    for s, o in zip(shapes, objs, strict=True):
        print(f"Sigma = {o['sigma']:g}, tau = {o['tau']:g}")
        print(f"  theta0 = {o['theta0_deg']:.6f} deg   length l = {o['length']:.6f}"
              f"   a = {o['a']:.6f}")
        print(f"  r_max = {o['r_max']:.6f} at z = {o['z_at_r_max']:.6f}"
              f"   height = {o['height']:.6f}")
        print(f"  volume = {o['volume']:.6f}   area = {o['area']:.6f}"
              f"   Q base/apex = {o['tension_base']:.6f} / {o['tension_apex']:.6f}")
        rel = o["force_balance_error"] / (1.0 + s.lam * o["design_area"])
        print(f"  force balance tau*V - (1 + Lam*A_d) = {o['force_balance_error']:.2e}"
              f" (relative {rel:.1e})"
              f"   ({s.diagnostics.iterations} Newton iterations,"
              f" {s.diagnostics.seconds * 1e3:.1f} ms)")
    return 0


def _design(args: argparse.Namespace) -> int:
    from .mission import example_mission, load_mission

    # The mission is checked before the job's modules (and ezdxf, matplotlib) load.
    mission = load_mission(args.mission) if args.mission else example_mission()
    from .signals import held_signals

    with held_signals():  # usd-core's import would swallow an interrupt (see .signals)
        from .job import run_job

    bar = None
    progress = None
    if not args.quiet:
        from tqdm import tqdm

        # disable=None: no bar when stderr is not a terminal (logs, CI).
        bar = tqdm(total=mission.ascent.steps, desc="ascent shapes", unit="shape",
                   file=sys.stderr, leave=False, disable=None)

        def progress(done: int) -> None:
            bar.n = done
            bar.refresh()
    try:
        result = run_job(mission, args.out, progress=progress, html=not args.no_html,
                         usda=args.usda)
    finally:
        if bar is not None:
            bar.close()
    if not args.quiet:
        print(summary_text(result))
    return 0


def _numbers(name: str, texts: Sequence[str]) -> list[float]:
    """Each word of ``texts`` as a float (the ranges are checked by the sweep)."""
    from envelope.errors import InputError

    out = []
    for t in texts:
        try:
            out.append(float(t))
        except ValueError:
            raise InputError(f"{name} = {t.strip()!r} is not a number") from None
    return out


def _sweep(args: argparse.Namespace) -> int:
    from envelope.errors import InputError

    from .job import check_output
    from .mission import load_mission
    from .sweep import run_sweep, sweep_cases, write_sweep

    mission = load_mission(args.mission)
    films = (_numbers("--areal-density", args.areal_density) if args.areal_density
             else [mission.envelope.areal_density])
    cases = sweep_cases(_numbers("--payload", args.payload),
                        _numbers("--altitude", args.altitude), films)
    jobs = None if args.jobs is None else _number("--jobs", args.jobs, 1, 256)
    if jobs is not None and not jobs.is_integer():
        raise InputError(f"--jobs = {args.jobs.strip()!r} is not a whole number; allowed "
                         "range [1, 256]")
    check_output(args.out)
    bar = None
    progress = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=len(cases), desc="sweep cases", unit="case", file=sys.stderr,
                   leave=False, disable=None)

        def progress(done: int) -> None:
            bar.n = done
            bar.refresh()
    try:
        result = run_sweep(mission, cases, None if jobs is None else int(jobs), progress)
    finally:
        if bar is not None:
            bar.close()
    files = write_sweep(result, args.out, mission.name)
    if not args.quiet:
        n = len(result.rows)
        print(f"{mission.name}: {n} case{'s' if n != 1 else ''}, {result.failed} could not be "
              f"sized; {', '.join(str(f) for f in files)}")
    return 0


def summary_text(result) -> str:
    """The short summary printed at the end of ``balloon design``."""
    s = result.summary
    lines = [
        f"{s['mission']}: Sigma = {s['sigma']:.4f}, lambda = {s['lambda_m']:.3f} m",
        f"  volume {s['volume_m3']:,.0f} m^3, diameter {s['diameter_m']:.2f} m, "
        f"height {s['height_m']:.2f} m",
        f"  {s['n_gores']} gores, {s['gore_length_m']:.3f} m long, "
        f"{s['gore_max_width_m']:.4f} m wide (cut {s['gore_cut_width_m']:.4f} m)",
        f"  film mass {s['film_mass_kg']:,.1f} kg, gross lift {s['gross_lift_N']:,.0f} N",
        f"  apex tension {s['apex_tension_N']:,.1f} N total, apex pressure "
        f"{s['apex_pressure_Pa']:.2f} Pa",
        f"  largest tendon load {s['max_tendon_load_N']:,.1f} N "
        f"at s = {s['max_tendon_load_s_m']:.2f} m",
        f"  {len(result.files)} files in {result.files[0].parent} ({result.seconds:.1f} s)",
    ]
    if s.get("cap_mass_kg") or s.get("tape_mass_kg"):
        lines.insert(-1, f"  envelope {s['envelope_mass_kg']:,.1f} kg: caps "
                         f"{s['cap_mass_kg']:,.1f} kg, tapes {s['tape_mass_kg']:,.1f} kg")
    if s.get("min_tape_safety_factor") is not None:
        lines.insert(-1, f"  smallest tape safety factor {s['min_tape_safety_factor']:.2f} at "
                         f"s = {s['min_tape_safety_factor_s_m']:.2f} m, "
                         f"{s['min_tape_safety_factor_altitude_m']:,.0f} m altitude")
    if s.get("full_altitude_m", s["float_altitude_m"]) < s["float_altitude_m"]:
        lines.insert(-1, f"  free lift {s['free_lift']:g}: launch gas "
                         f"{s['launch_gas_mass_kg']:,.2f} kg, full at "
                         f"{s['full_altitude_m']:,.0f} m, {s['vented_gas_mass_kg']:,.2f} kg vented")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``balloon`` command; returns the exit status."""
    from .signals import check_interrupt, install, the_run_is_over

    restore = install()
    try:
        status = _main(argv)
        check_interrupt()  # one a library swallowed: the run was still interrupted
        return status
    except KeyboardInterrupt:
        return _interrupted()
    except RuntimeError as exc:
        # CasADi turns an interrupt inside its solver into RuntimeError.
        if "KeyboardInterrupt" in str(exc):
            return _interrupted()
        raise
    finally:
        # As the command (argv from sys.argv) the process exits next: a signal then
        # must not print a traceback from the interpreter's exit. Called from Python,
        # the caller's handlers come back.
        if argv is None:
            the_run_is_over()
        else:
            restore()


def _main(argv: Sequence[str] | None) -> int:
    args = _parser().parse_args(_protect_negative_numbers(
        sys.argv[1:] if argv is None else argv))
    from .environ import prepare_environment

    prepare_environment()
    from envelope.errors import BalloonError, ConvergenceError, InputError

    try:
        status = {"shape": _shape, "design": _design, "sweep": _sweep}[args.command](args)
        # Flush here, inside the handlers: a closed pipe (| head) then ends
        # quietly instead of failing at interpreter exit.
        sys.stdout.flush()
        return status
    except BrokenPipeError:
        # The reader of our output went away: not an error of ours. Point
        # stdout at devnull so the interpreter's final flush cannot fail.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except InputError as exc:
        return _say(f"balloon: error: {exc}", EXIT_INPUT)
    except ConvergenceError as exc:
        diag = ", ".join(f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}"
                         for k, v in exc.diagnostics.items())
        return _say(f"balloon: solver did not converge: {exc}" + (f" ({diag})" if diag else ""),
                    EXIT_CONVERGENCE)
    except BalloonError as exc:
        return _say(f"balloon: error: {exc}", EXIT_FAILURE)
    except OSError as exc:
        # A file that could not be written (disk full, I/O error): nothing was
        # left half-written (see export.atomic.write_files).
        where = f" {exc.filename}" if exc.filename else ""
        return _say(f"balloon: error: could not write{where}: {exc.strerror or exc}",
                    EXIT_FAILURE)


def one_line(text: str) -> str:
    """``text`` with every non-printable character escaped (``\\n``, ``\\x1b``, ...).

    A newline or a terminal escape sequence in a key, a value or a path the
    user gave must neither split the one-line message nor reach the terminal.
    """
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


def _say(message: str, status: int) -> int:
    """Print ``message`` as one clean line on stderr; return ``status``."""
    print(one_line(message), file=sys.stderr)
    return status


def _interrupted() -> int:
    return _say("balloon: interrupted (no file was left half-written)", EXIT_INTERRUPTED)


if __name__ == "__main__":
    sys.exit(main())

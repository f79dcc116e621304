"""What users run, as ratios measured in one run: a sweep case, the job, the sweep pool.

Four ratios (issue 24), each beside a control that shows how loaded the
machine was while it was measured:

- **sweep case / its solves**: one ``balloon sweep`` case
  (:func:`balloon.sweep.run_case`, the built-in mission with 90 gores and 24
  ascent altitudes) against its own design and ascent solves
  (:func:`balloon.pipeline.size_mission` and :func:`envelope.sizing.ascent_states`),
  in this process, warm, alternated, medians (of wall times; the CPU times'
  ratio, which a busy machine disturbs less, is printed under the table);
- **design / bare import**: ``python -m balloon.cli design --out DIR`` on the
  built-in mission against a subprocess that only imports the job's libraries
  (:data:`LIBRARIES`), alternated, medians of wall times;
- **design --no-html / bare import**, the same way;
- **figures here / in the worker**: the job in this process, warm, with its
  figures drawn in this process against drawn by the forked worker
  (:mod:`balloon.figures`): what the worker gains on this machine;
- **sweep --jobs 2 / --jobs 1**: the 40-case sweep of :mod:`benchmarks.sweep`
  (light mission), alternated, with its control (a pure-Python loop, on a
  pool of two against one process: about 2 when two cores are free).

The control beside each ratio: ``spin`` is the time of a pure-Python loop of
10^7 additions in one process, timed right before each repeat (its median;
about 2.9 s on this machine when quiet: larger means the machine was busy),
and ``pool`` is the control speed-up of two processes over one.

Usage::

    python -m benchmarks.speed [--repeat 5] [--quick] [--only ROW ...] [--out FILE.md]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from .common import environment, environment_line, load_average, markdown_table
from .sweep import _control, _spin

ROOT = Path(__file__).resolve().parent.parent
#: The libraries ``balloon design`` imports, as the modules it uses (the bare-import baseline).
LIBRARIES = ("numpy", "scipy.interpolate", "scipy.optimize", "casadi", "matplotlib.figure",
             "matplotlib.backends.backend_agg", "matplotlib.backends.backend_svg",
             "pxr.Usd", "pxr.UsdGeom", "trimesh", "ezdxf", "pydantic", "markdown_it")
#: The issue's targets: (ratio name, bound, "<=" or ">=").
TARGETS = {"sweep_case": (2.0, "<="), "design": (1.5, "<="), "design_no_html": (1.3, "<="),
           "sweep_jobs": (1.7, ">=")}


def _spin_s(n: int = 10_000_000) -> float:
    t = time.perf_counter()
    _spin(n)
    return time.perf_counter() - t


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _children_cpu() -> float:
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return kids.ru_utime + kids.ru_stime


def _wall(cmd: list[str], cpu: list[float] | None = None) -> float:
    """Wall seconds of a subprocess; its CPU seconds (and its children's) appended to ``cpu``."""
    c, t = _children_cpu(), time.perf_counter()
    subprocess.run(cmd, check=True, cwd=ROOT, env=_env(), stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    if cpu is not None:
        cpu.append(_children_cpu() - c)
    return wall


def sweep_case(repeat: int, spin_n: int) -> dict[str, Any]:
    """One sweep case against its own design and ascent solves (in-process, warm)."""
    from balloon.mission import example_mission
    from balloon.pipeline import size_mission
    from balloon.sweep import run_case, sweep_cases
    from envelope.sizing import ascent_states

    mission = example_mission().with_values(gores__count=90)
    case = sweep_cases([mission.payload.mass], [mission.float.altitude],
                       [mission.envelope.areal_density])[0]

    def solves():
        balloon = size_mission(mission)
        return ascent_states(balloon, mission.ascent_altitudes())

    run_case(mission, case)  # warm: imports and the CasADi build
    solves()
    t_case, t_solve, c_case, c_solve, spins = [], [], [], [], []
    for _ in range(repeat):
        spins.append(_spin_s(spin_n))
        c, t = time.process_time(), time.perf_counter()
        row = run_case(mission, case)
        t_case.append(time.perf_counter() - t)
        c_case.append(time.process_time() - c)
        c, t = time.process_time(), time.perf_counter()
        solves()
        t_solve.append(time.perf_counter() - t)
        c_solve.append(time.process_time() - c)
    assert not row["error"], row["error"]
    case_s, solve_s = statistics.median(t_case), statistics.median(t_solve)
    cpu_case, cpu_solve = statistics.median(c_case), statistics.median(c_solve)
    return {"ours_s": case_s, "base_s": solve_s, "ratio": case_s / solve_s,
            "spin_s": statistics.median(spins), "steps": mission.ascent.steps,
            "gores": mission.gores.count, "case_times": t_case, "solve_times": t_solve,
            "case_cpu_s": cpu_case, "solve_cpu_s": cpu_solve, "cpu_ratio": cpu_case / cpu_solve}


def design_vs_import(repeat: int, spin_n: int, no_html: bool) -> dict[str, Any]:
    """``balloon design`` (built-in mission) against a bare import of its libraries."""
    imports = [sys.executable, "-c", "import " + ", ".join(LIBRARIES)]
    t_job, t_imp, spins, c_job, c_imp = [], [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        job = [sys.executable, "-m", "balloon.cli", "design", "--out", tmp, "--quiet",
               *(["--no-html"] if no_html else [])]
        _wall(imports)  # warm the file cache
        _wall(job)
        for _ in range(repeat):
            spins.append(_spin_s(spin_n))
            t_imp.append(_wall(imports, c_imp))
            t_job.append(_wall(job, c_job))
    job_s, imp_s = statistics.median(t_job), statistics.median(t_imp)
    return {"ours_s": job_s, "base_s": imp_s, "ratio": job_s / imp_s,
            "spin_s": statistics.median(spins), "job_times": t_job, "import_times": t_imp,
            "job_cpu_s": statistics.median(c_job), "import_cpu_s": statistics.median(c_imp)}


def figure_worker(repeat: int, spin_n: int) -> dict[str, Any]:
    """The job in this process (warm), figures drawn here against drawn by the worker."""
    from balloon.job import run_job
    from balloon.mission import example_mission

    mission = example_mission()
    t_here, t_worker, spins = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        run_job(mission, tmp, background_figures=False)  # warm: imports, CasADi build
        for _ in range(repeat):
            spins.append(_spin_s(spin_n))
            t = time.perf_counter()
            run_job(mission, tmp, background_figures=False)
            t_here.append(time.perf_counter() - t)
            t = time.perf_counter()
            run_job(mission, tmp, background_figures=True)
            t_worker.append(time.perf_counter() - t)
    here, worker = statistics.median(t_here), statistics.median(t_worker)
    return {"ours_s": worker, "base_s": here, "ratio": here / worker,
            "spin_s": statistics.median(spins), "here_times": t_here, "worker_times": t_worker}


def sweep_jobs(repeat: int, spin_n: int, quick: bool) -> dict[str, Any]:
    """The 40-case sweep on --jobs 1 and --jobs 2, with the pool control."""
    from balloon.mission import load_mission
    from balloon.sweep import run_sweep

    from .sweep import MISSION, _cases

    mission = load_mission(MISSION)
    cases = _cases(2, 2, 1) if quick else _cases(5, 4, 2)
    run_sweep(mission, cases[:1], jobs=1)  # warm
    t1, t2, ctl, spins = [], [], [], []
    for _ in range(repeat):
        spins.append(_spin_s(spin_n))
        t = time.perf_counter()
        run_sweep(mission, cases, jobs=1)
        t1.append(time.perf_counter() - t)
        t = time.perf_counter()
        run_sweep(mission, cases, jobs=2)
        t2.append(time.perf_counter() - t)
        ctl.append(_control(4 if quick else 8))
    s1, s2 = statistics.median(t1), statistics.median(t2)
    return {"ours_s": s2, "base_s": s1, "ratio": s1 / s2, "spin_s": statistics.median(spins),
            "control": statistics.median(ctl), "controls": ctl, "cases": len(cases),
            "jobs1_times": t1, "jobs2_times": t2}


#: The rows of the report, in order (``--only`` picks some).
ROWS = ("sweep_case", "design", "design_no_html", "figure_worker", "sweep_jobs")


def run(repeat: int = 5, quick: bool = False,
        only: tuple[str, ...] | None = None) -> dict[str, Any]:
    """The ratios in one run: all of them, or those named in ``only`` (of :data:`ROWS`)."""
    spin_n = 1_000_000 if quick else 10_000_000
    started = time.perf_counter()
    env = environment()
    todo = ROWS if not only else only
    measure = {
        "sweep_case": lambda: sweep_case(repeat, spin_n),
        "design": lambda: design_vs_import(repeat, spin_n, no_html=False),
        "design_no_html": lambda: design_vs_import(repeat, spin_n, no_html=True),
        "figure_worker": lambda: figure_worker(repeat, spin_n),
        "sweep_jobs": lambda: sweep_jobs(max(1, min(repeat, 3)), spin_n, quick),
    }
    out: dict[str, Any] = {name: measure[name]() for name in ROWS if name in todo}
    out.update(environment=env, load_after=load_average(), spin_n=spin_n,
               seconds=time.perf_counter() - started)
    return out


def _met(name: str, ratio: float) -> str:
    bound, op = TARGETS[name]
    ok = ratio <= bound if op == "<=" else ratio >= bound
    return f"{op} {bound:g}: {'met' if ok else 'not met'}"


def report(r: dict[str, Any]) -> str:
    """The Markdown report of :func:`run`'s figures (the rows it measured)."""
    rows = []
    notes = []
    times = lambda xs: ", ".join(f"{x:.2f}" for x in xs)  # noqa: E731
    if "sweep_case" in r:
        sc = r["sweep_case"]
        rows.append([f"one sweep case ({sc['steps']} altitudes, {sc['gores']} gores) / its "
                     "design and ascent solves", sc["ours_s"], sc["base_s"], sc["ratio"],
                     _met("sweep_case", sc["ratio"]), sc["spin_s"], ""])
        if "case_times" in sc:
            ms = lambda xs: ", ".join(f"{1e3 * x:.0f}" for x in xs)  # noqa: E731
            notes.append(f"sweep case times: {ms(sc['case_times'])} ms; its solves: "
                         f"{ms(sc['solve_times'])} ms. CPU (this process, medians): case "
                         f"{1e3 * sc['case_cpu_s']:.1f} ms, solves {1e3 * sc['solve_cpu_s']:.1f} "
                         f"ms, ratio {sc['cpu_ratio']:.2f}.")
    if "design" in r:
        d = r["design"]
        rows.append(["balloon design (built-in) / bare import of its libraries", d["ours_s"],
                     d["base_s"], d["ratio"], _met("design", d["ratio"]), d["spin_s"], ""])
    if "design_no_html" in r:
        dn = r["design_no_html"]
        rows.append(["balloon design --no-html / bare import", dn["ours_s"], dn["base_s"],
                     dn["ratio"], _met("design_no_html", dn["ratio"]), dn["spin_s"], ""])
    if "figure_worker" in r:
        fw = r["figure_worker"]
        rows.append(["job in-process (warm): figures drawn here / in the worker (speed-up)",
                     fw["ours_s"], fw["base_s"], fw["ratio"], "", fw["spin_s"], ""])
    if "sweep_jobs" in r:
        sj = r["sweep_jobs"]
        rows.append([f"sweep {sj['cases']} cases: --jobs 1 / --jobs 2 (speed-up)", sj["ours_s"],
                     sj["base_s"], sj["ratio"], _met("sweep_jobs", sj["ratio"]), sj["spin_s"],
                     f"{sj['control']:.2f}"])
    if "design" in r and "design_no_html" in r:
        d, dn = r["design"], r["design_no_html"]
        notes.append(
            f"CPU seconds (user + sys, medians): design {d['job_cpu_s']:.2f}, its imports "
            f"{d['import_cpu_s']:.2f} (ratio {d['job_cpu_s'] / d['import_cpu_s']:.2f}); "
            f"--no-html {dn['job_cpu_s']:.2f}, imports {dn['import_cpu_s']:.2f} (ratio "
            f"{dn['job_cpu_s'] / dn['import_cpu_s']:.2f}); the design's CPU includes its "
            "figure worker's.")
        notes.append(f"design times: {times(d['job_times'])} s; imports: "
                     f"{times(d['import_times'])} s. --no-html: {times(dn['job_times'])} s; "
                     f"imports: {times(dn['import_times'])} s.")
    if "sweep_jobs" in r:
        sj = r["sweep_jobs"]
        notes.append(f"sweep jobs 1: {times(sj['jobs1_times'])} s; jobs 2: "
                     f"{times(sj['jobs2_times'])} s; pool controls: {times(sj['controls'])}.")
    if "design" in r or "design_no_html" in r:
        notes.append(f"Bare import: `import {', '.join(LIBRARIES)}`.")
    load = " ".join(f"{x:.2f}" for x in r["load_after"]) if r["load_after"] else "n/a"
    return "\n".join([
        "## What users run: ratios in one run",
        "",
        f"{environment_line(r['environment'])}; load after: {load}; "
        f"run {r['seconds']:.0f} s.",
        "",
        markdown_table(["what", "ours (s)", "baseline (s)", "ratio", "target",
                        f"control: spin 10^{len(str(r['spin_n'])) - 1} (s)",
                        "control: pool of 2"], rows),
        "",
        *notes,
    ])


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="small loops, one repeat")
    parser.add_argument("--out", type=Path, help="also write the report to this file")
    parser.add_argument("--only", nargs="+", choices=ROWS, metavar="ROW",
                        help=f"measure only these rows, of {', '.join(ROWS)}")
    args = parser.parse_args(argv)
    result = run(repeat=1 if args.quick else args.repeat, quick=args.quick,
                 only=tuple(args.only) if args.only else None)
    text = report(result)
    print(text)
    if args.out:
        from balloon.atomic import write_text

        write_text(args.out, text + "\n")
    return result


if __name__ == "__main__":
    main()

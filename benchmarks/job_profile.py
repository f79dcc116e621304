"""Where the time of ``balloon design`` goes: imports, solves and each product's share.

Runs the job on the built-in example mission in this process, once cold, and
times (CPU seconds of this process and of the children it reaped, so a busy
machine does not inflate the figures the way wall time is inflated) the
imports of the job's libraries (but matplotlib, which the figure worker
imports), :func:`balloon.pipeline.design_mission`, and every ``serialise``
call of :mod:`balloon.job` by product (``report_page`` is report.html but
its figures, made while the worker draws them; putting their SVG in is in
the rest of run_job). Figures drawn in the background
worker, its matplotlib import included, are counted in the children's CPU
time (the row ``background figures``).

Usage::

    python -m benchmarks.job_profile [--no-html] [--repeat N]
"""

from __future__ import annotations

import argparse
import collections
import resource
import tempfile
import time
from typing import Any

from .common import environment, environment_line, markdown_table

#: Modules the job does not import in this process: the figures' (the figure worker,
#: balloon.figures, imports them) and the flight's files (matplotlib, only with ``--fly``).
FIGURE_MODULES = ("export.plots:", "export.flight_files:")


def _cpu() -> float:
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def _kids() -> float:
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return kids.ru_utime + kids.ru_stime


def profile_job(html: bool = True) -> dict[str, Any]:
    """One cold job in this process: CPU seconds by stage and by product."""
    shares: dict[str, float] = collections.defaultdict(float)
    c0, w0 = _cpu(), time.perf_counter()
    import balloon.job as job
    from balloon import pipeline
    from balloon.mission import example_mission
    from export import EXPORTERS, exporter

    for name, where in EXPORTERS.items():  # every serialiser's module (ezdxf, usd-core, ...)
        if not where.startswith(FIGURE_MODULES):  # matplotlib: the figure worker imports it
            exporter(name)
    shares["imports"] = _cpu() - c0

    real_serialise, real_design = job.serialise, job.design_mission

    def timed_serialise(product, /, *args, **options):
        t = _cpu()
        try:
            return real_serialise(product, *args, **options)
        finally:
            shares[product] += _cpu() - t

    def timed_design(*args, **kwargs):
        t = _cpu()
        try:
            return real_design(*args, **kwargs)
        finally:
            shares["design_mission (solves, gores, load tables)"] += _cpu() - t

    job.serialise, job.design_mission = timed_serialise, timed_design
    try:
        kids0 = _kids()
        with tempfile.TemporaryDirectory() as tmp:
            t = _cpu()
            result = job.run_job(example_mission(), tmp, html=html)
            job_cpu = _cpu() - t
    finally:
        job.serialise, job.design_mission = real_serialise, real_design
    background = _kids() - kids0
    if background > 0:
        shares["background figures (children)"] = background
    shares["rest of run_job (meshes, film stress, report.html's figures, write)"] = job_cpu - sum(
        v for k, v in shares.items() if k != "imports")
    del pipeline
    return {"shares": dict(shares), "cpu_s": _cpu() - c0, "wall_s": time.perf_counter() - w0,
            "files": len(result.files), "environment": environment()}


def report(r: dict[str, Any]) -> str:
    total = r["cpu_s"]
    rows = sorted(r["shares"].items(), key=lambda kv: -kv[1])
    return "\n".join([
        f"{environment_line(r['environment'])}; {r['files']} files, CPU {total:.2f} s, "
        f"wall {r['wall_s']:.2f} s.",
        "",
        markdown_table(["stage or product", "CPU s", "share"],
                       [[k, v, f"{100 * v / total:.1f} %"] for k, v in rows]),
    ])


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-html", action="store_true")
    args = parser.parse_args(argv)
    result = profile_job(html=not args.no_html)
    print(report(result))
    return result


if __name__ == "__main__":
    main()

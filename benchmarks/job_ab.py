"""The job before and after a change, against a bare import, alternated in one run.

``balloon design`` (built-in mission, ``--quiet``) run from another checkout
of the project (``BEFORE``, e.g. ``git archive COMMIT | tar -x -C DIR``) and
from this one, each beside the bare import of :data:`benchmarks.speed.LIBRARIES`;
one of each per repeat, in turn, with the spin control (a pure-Python loop of
10^7 additions) timed before each repeat. Medians of wall seconds and of CPU
seconds (user + sys of the subprocess and its children: the figure worker's
counted). With and without ``--no-html``.

Usage::

    python -m benchmarks.job_ab BEFORE_DIR [--repeat 5]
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
from .speed import LIBRARIES
from .sweep import _spin

HERE = Path(__file__).resolve().parent.parent


def _kids() -> float:
    k = resource.getrusage(resource.RUSAGE_CHILDREN)
    return k.ru_utime + k.ru_stime


def _run(cmd: list[str], root: Path) -> tuple[float, float]:
    """(wall s, CPU s) of ``cmd`` run in ``root`` with ``root`` first on the path."""
    env = dict(os.environ, PYTHONPATH=str(root), OMP_NUM_THREADS="1")
    c, t = _kids(), time.perf_counter()
    subprocess.run(cmd, check=True, cwd=root, env=env, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t, _kids() - c


def run(before: Path, repeat: int = 5) -> dict[str, Any]:
    roots = {"before": before.resolve(), "after": HERE}
    imports = [sys.executable, "-c", "import " + ", ".join(LIBRARIES)]
    out: dict[str, Any] = {"environment": environment()}
    with tempfile.TemporaryDirectory() as tmp:
        for flag in ((), ("--no-html",)):
            job = [sys.executable, "-m", "balloon.cli", "design", "--out", tmp, "--quiet", *flag]
            for root in roots.values():  # warm the file cache
                _run(job, root)
            got: dict[str, list[tuple[float, float]]] = {"import": [], "before": [], "after": []}
            spins = []
            for _ in range(repeat):
                t = time.perf_counter()
                _spin(10_000_000)
                spins.append(time.perf_counter() - t)
                got["import"].append(_run(imports, HERE))
                for name, root in roots.items():
                    got[name].append(_run(job, root))
            out[" ".join(flag) or "html"] = {
                k: {"wall": statistics.median(w for w, _ in v),
                    "cpu": statistics.median(c for _, c in v), "walls": [w for w, _ in v]}
                for k, v in got.items()} | {"spin": statistics.median(spins)}
    out["load_after"] = load_average()
    return out


def report(r: dict[str, Any]) -> str:
    rows = []
    for mode in ("html", "--no-html"):
        m = r[mode]
        name = "balloon design" + ("" if mode == "html" else " --no-html")
        for key in ("wall", "cpu"):
            b, a, i = m["before"][key], m["after"][key], m["import"][key]
            rows.append([f"{name}, {key} s (spin {m['spin']:.2f} s)", b, a, i, b / i, a / i])
    load = " ".join(f"{x:.2f}" for x in r["load_after"]) if r["load_after"] else "n/a"
    return "\n".join([
        f"{environment_line(r['environment'])}; load after: {load}.", "",
        markdown_table(["what", "before", "after", "bare import", "ratio before",
                        "ratio after"], rows)])


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="the other checkout (the job before)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    result = run(args.before, args.repeat)
    print(report(result))
    return result


if __name__ == "__main__":
    main()

"""CPU seconds of each figure of ``balloon design`` as its worker draws it, before and after.

The figures' arguments are those of the built-in example job (captured from a
run of the job in this process, without drawing them twice). Each checkout
(``BEFORE``, e.g. ``git archive COMMIT | tar -x -C DIR``, and this one) then
draws every figure in a fresh process, as the job's worker does: matplotlib
imported, each figure once, cold, as PNG and SVG (``report.html``) or as PNG
alone (``--no-html``); process CPU seconds per figure, medians over the
repeats, the two checkouts alternated, with the spin control (a pure-Python
loop of 10^7 additions) timed before each repeat. The arguments are pickled
for the other checkout: it must read this checkout's shapes, gores and tables.

Usage::

    python -m benchmarks.figure_cpu BEFORE_DIR [--repeat 5]
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from .common import environment, environment_line, load_average, markdown_table
from .sweep import _spin

HERE = Path(__file__).resolve().parent.parent

#: What a drawing process runs: argv = requests pickle, formats ("both" or "png").
_DRAW = r"""
import json, pickle, sys, time
t0 = time.process_time()
from export import exporter, serialise
for n in ("profiles_png", "ascent_png"):
    exporter(n)  # as the worker's warm-up: matplotlib and the figure modules
out = {"imports (numpy, export, matplotlib)": time.process_time() - t0}
with open(sys.argv[1], "rb") as f:
    requests = pickle.load(f)
for name, (product, args, options) in requests.items():
    options = dict(options, fmt=("png", "svg") if sys.argv[2] == "both" else "png")
    t = time.process_time()
    serialise(product, *args, **options)
    out[name] = time.process_time() - t
print(json.dumps(out))
"""


def capture_requests(path: Path) -> list[str]:
    """Run the built-in job here (figures drawn in this process) and pickle its figure requests."""
    from balloon import figures
    from balloon.job import run_job
    from balloon.mission import example_mission

    got: dict[str, Any] = {}
    real = figures.FigureDrawer.submit

    def recording(self: figures.FigureDrawer, requests: Any) -> None:
        got.update(requests)
        real(self, requests)

    figures.FigureDrawer.submit = recording  # type: ignore[method-assign]
    try:
        with tempfile.TemporaryDirectory() as tmp:
            run_job(example_mission(), tmp, background_figures=False)
    finally:
        figures.FigureDrawer.submit = real  # type: ignore[method-assign]
    with open(path, "wb") as f:
        pickle.dump(got, f)
    return list(got)


def _draw(root: Path, requests: Path, formats: str) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(root), OMP_NUM_THREADS="1")
    done = subprocess.run([sys.executable, "-c", _DRAW, str(requests), formats], cwd=root,
                          env=env, check=True, capture_output=True, text=True)
    out: dict[str, float] = json.loads(done.stdout.splitlines()[-1])
    return out


def run(before: Path, repeat: int = 5) -> dict[str, Any]:
    roots = {"before": before.resolve(), "after": HERE}
    out: dict[str, Any] = {"environment": environment()}
    with tempfile.TemporaryDirectory() as tmp:
        requests = Path(tmp) / "requests.pickle"
        capture_requests(requests)
        for formats in ("both", "png"):
            got: dict[str, list[dict[str, float]]] = {k: [] for k in roots}
            spins = []
            for _ in range(repeat):
                t = time.perf_counter()
                _spin(10_000_000)
                spins.append(time.perf_counter() - t)
                for name, root in roots.items():
                    got[name].append(_draw(root, requests, formats))
            out[formats] = {k: {fig: statistics.median(r[fig] for r in runs) for fig in runs[0]}
                            for k, runs in got.items()} | {"spin": statistics.median(spins)}
    out["load_after"] = load_average()
    return out


def report(r: dict[str, Any]) -> str:
    load = " ".join(f"{x:.2f}" for x in r["load_after"]) if r["load_after"] else "n/a"
    lines = [f"{environment_line(r['environment'])}; load after: {load}.", ""]
    for formats, title in (("both", "PNG and SVG (report.html)"), ("png", "PNG (--no-html)")):
        m = r[formats]
        b, a = m["before"], m["after"]
        rows: list[list[Any]] = [[fig, b[fig], a[fig], a[fig] / b[fig]] for fig in b]
        sb, sa = (sum(v for k, v in m.items() if not k.startswith("imports")) for m in (b, a))
        rows.append(["all figures (no import)", sb, sa, sa / sb])
        lines += [f"{title}, CPU s (spin {m['spin']:.2f} s):", "",
                  markdown_table(["figure", "before", "after", "after / before"], rows), ""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="the other checkout (the figures before)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    result = run(args.before, args.repeat)
    print(report(result))
    return result


if __name__ == "__main__":
    main()

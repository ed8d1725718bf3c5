"""Threads against jobs for a study's grid: one job of two threads at a time, or two jobs of one
thread side by side. Times a window of steps of a real column (the template at e0 = 0.95, gate
removed) in each arrangement on this machine and prints the grid throughput of each (columns
per hour for a grid of such columns) and their ratio.

    python benchmarks/threads_vs_jobs.py [--aspect-ratio 7] [--spacing 0.002] [--steps 1500] [--repeats 2]

Run it on an otherwise idle machine: it measures how the cores are shared.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys

CHILD = r"""
import sys, time, json
from sphsand import Simulation, _core
a, dx, steps, threads = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
_core.set_num_threads(threads)
sim = Simulation({"scene": "column", "spacing": dx, "column": {"aspect_ratio": a},
                  "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}})
for _ in range(20):
    sim.step()
t0 = time.perf_counter()
for _ in range(steps):
    sim.step()
print(json.dumps({"seconds": time.perf_counter() - t0, "particles": sim.n_material}))
"""


def child(a: float, dx: float, steps: int, threads: int) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", CHILD, str(a), str(dx), str(steps), str(threads)],
                            stdout=subprocess.PIPE, text=True)


def result(p: subprocess.Popen) -> dict:
    out, _ = p.communicate()
    if p.returncode != 0:
        raise SystemExit(f"a timing run failed (exit {p.returncode})")
    return json.loads(out.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aspect-ratio", type=float, default=7.0)
    ap.add_argument("--spacing", type=float, default=0.002)
    ap.add_argument("--steps", type=int, default=1500)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args(argv)
    one_job, two_jobs = [], []
    for _ in range(args.repeats):  # interleaved, so that a drift of the machine falls on both
        r = result(child(args.aspect_ratio, args.spacing, args.steps, 2))
        one_job.append(r["seconds"])  # the window of one column; the next column follows it
        pair = [child(args.aspect_ratio, args.spacing, args.steps, 1) for _ in range(2)]
        two_jobs.append(max(result(p)["seconds"] for p in pair))  # two columns' windows at once
    particles = r["particles"]
    t2, t1 = statistics.median(one_job), statistics.median(two_jobs)
    # columns' windows done per second: one 2-thread job does 1 per t2, two 1-thread jobs 2 per t1
    rate_threads, rate_jobs = 1.0 / t2, 2.0 / t1
    print(f"a = {args.aspect_ratio:g}, {args.spacing * 1000:g} mm ({particles} particles), {args.steps} steps a window, "
          f"{args.repeats} interleaved repeats")
    print(f"  one job of 2 threads: {t2:.1f} s a window (runs {', '.join(f'{x:.1f}' for x in one_job)})")
    print(f"  two jobs of 1 thread: {t1:.1f} s for two windows side by side (runs {', '.join(f'{x:.1f}' for x in two_jobs)})")
    print(f"  grid throughput, two 1-thread jobs over one 2-thread job: {rate_jobs / rate_threads:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

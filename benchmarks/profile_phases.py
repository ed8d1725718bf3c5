"""Milliseconds a step by phase for the bench's 2D SIMSAND column (benchmarks/bench_engine.py's
scene), the best of three windows of 100 steps after 20 warm-up steps. For profiling work
between full `make bench` runs; docs/performance.md's "Where the time goes" figures come from it.

    python benchmarks/profile_phases.py [--threads 1] [--particles 10000] [--model simsand]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_engine import column_scene  # noqa: E402

from sphsand import Simulation, _core  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--particles", type=int, default=10_000)
    ap.add_argument("--model", choices=("simsand", "drucker_prager"), default="simsand")
    args = ap.parse_args()
    _core.set_num_threads(args.threads)
    sim = Simulation(column_scene(args.model, args.particles))
    for _ in range(20):
        sim.step()
    best = None
    for _ in range(3):
        sim.engine.reset_phase_times()
        t0 = time.perf_counter()
        for _ in range(100):
            sim.step()
        per_step = (time.perf_counter() - t0) / 100
        phases = {k: v / 100 for k, v in sim.engine.phase_times().items() if k != "steps"}
        if best is None or per_step < best[0]:
            best = (per_step, phases)
    per_step, phases = best
    print(f"{args.model} column, {sim.n_material} particles, {args.threads} thread(s): "
          f"{1e3 * per_step:.2f} ms a step, {sim.n_material / per_step / 1e6:.3f} x 10^6 particle-steps/s")
    for k, v in phases.items():
        print(f"  {k:<18} {1e3 * v:7.3f} ms")


if __name__ == "__main__":
    main()

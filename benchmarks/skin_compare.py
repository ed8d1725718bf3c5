"""The Verlet skin's cost on a real collapse. The skin changes no bit of a run (neighbours.hpp), so
simulations that differ only in `numerics.neighbour_skin` follow the same trajectory: they are
built side by side and stepped in turn, a window of steps each, from the release to `--until`
(in tc), and the CPU time of every window is compared with the first skin's. Checks after each
round that the positions are still identical. Prints the windows and, per skin, the total CPU
time, the neighbour-list rebuilds and the median and range of the window ratios (the first
skin's time over this skin's: above 1 means this skin is faster); writes
results/bench/skin_compare.json.

    python benchmarks/skin_compare.py [--aspect-ratio 7] [--spacing 0.005] [--cfl 0.4]
        [--skins 0.05 0.1 0.2 0.3] [--window 500] [--until 1.0]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_engine import write_results  # noqa: E402

from sphsand import Simulation, _core  # noqa: E402
from sphsand.record import characteristic_time  # noqa: E402


def column(a: float, dx: float, cfl: float, skin: float) -> dict:
    return {"scene": "column", "spacing": dx, "column": {"aspect_ratio": a},
            "numerics": {"cfl": cfl, "neighbour_skin": skin},
            "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aspect-ratio", type=float, default=7.0)
    ap.add_argument("--spacing", type=float, default=0.005)
    ap.add_argument("--cfl", type=float, default=0.4)
    ap.add_argument("--skins", type=float, nargs="+", default=[0.05, 0.1, 0.2, 0.3])
    ap.add_argument("--window", type=int, default=500)
    ap.add_argument("--until", type=float, default=1.0, help="in tc = sqrt(hi / g)")
    args = ap.parse_args(argv)
    _core.set_num_threads(1)
    sims = [Simulation(column(args.aspect_ratio, args.spacing, args.cfl, s)) for s in args.skins]
    tc = characteristic_time(sims[0].scene)
    cpu = [[] for _ in sims]
    builds = [0 for _ in sims]
    while sims[0].time < args.until * tc:
        for k, sim in enumerate(sims):
            b0, c0 = sim.engine.neighbour_builds, time.process_time()
            for _ in range(args.window):
                sim.step()
            cpu[k].append(time.process_time() - c0)
            builds[k] += sim.engine.neighbour_builds - b0
        reference = np.asarray(sims[0].engine.position)
        if not all(np.array_equal(reference, np.asarray(s.engine.position)) for s in sims[1:]):
            raise SystemExit("the skins' trajectories differ: the skin changed a result")
        print(f"t/tc {sims[0].time / tc:.2f}: " + ", ".join(
            f"skin {s:g} {c[-1]:.2f} s" for s, c in zip(args.skins, cpu)), flush=True)
    rows = []
    for s, c, b in zip(args.skins, cpu, builds):
        ratios = [first / this for first, this in zip(cpu[0], c)]
        rows.append({"skin": s, "cpu_s": sum(c), "rebuilds": b, "ratio_median": statistics.median(ratios),
                     "ratio_min": min(ratios), "ratio_max": max(ratios)})
        print(f"skin {s:g}: {sum(c):.1f} s of CPU, {b} rebuilds in {sims[0].steps} steps, "
              f"throughput against skin {args.skins[0]:g}: {statistics.median(ratios):.3f} "
              f"({min(ratios):.3f}-{max(ratios):.3f})")
    write_results("skin_compare.json", {"args": vars(args), "particles": int(sims[0].n_material),
                                        "windows": len(cpu[0]), "skins": rows})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

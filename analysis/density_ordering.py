"""Does the looser column run out farther? (Yin et al. 2018: above a = 1.15 the denser column
runs out less and stands higher.) Runs the a = 3 SIMSAND column at the given initial void ratios
and storage orders (`numerics.sort_interval`: the same scheme, a different order of every sum,
so the spread over them is the round-off spread of one run) and records, per run, the final
runout and height and the deposit's critical-state volume change: its area sum(m / rho) over
the column's di x hi and the void ratios it ends with.

    python -m analysis.density_ordering --spacing 0.005 --e0 0.75 1.05 --sort 50 10 20 100 0 \\
        --out results/density/a3_5mm.json

One thread per run, runs one after another; the JSON is written atomically at the end (a
partial set is never left behind). docs/validation.md quotes the figures.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from sphsand import _core, io, record, resolve, runner


def column(a: float, spacing: float, e0: float, sort_interval: int) -> dict:
    return {"scene": "column", "spacing": spacing,
            "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": e0}},
            "column": {"aspect_ratio": a}, "numerics": {"sort_interval": sort_interval}}


def deposit(out) -> dict:
    """Area of the deposit over the column's, and its void ratios."""
    sim = out.sim
    config = sim.scene.config
    di = config["column"]["base_length"]
    hi = config["column"]["aspect_ratio"] * di
    area = float(np.sum(sim.field("mass") / sim.field("density")))
    e = sim.field("void_ratio")
    return {"area_ratio": area / (di * hi), "void_ratio_mean": float(np.mean(e)),
            "void_ratio_p10": float(np.percentile(e, 10)), "void_ratio_p90": float(np.percentile(e, 90))}


def run_one(a: float, spacing: float, e0: float, sort_interval: int) -> dict:
    t0 = time.perf_counter()
    out = runner.run(resolve(column(a, spacing, e0, sort_interval)))
    ds = record.build(out)
    row = {"aspect_ratio": a, "spacing": spacing, "e0": e0, "sort_interval": sort_interval,
           "runout": float(ds.runout_final), "height": float(ds.height_final),
           "stop_reason": str(ds.attrs.get("stop_reason")), "steps": int(ds.attrs["steps"]),
           "wall_time_s": time.perf_counter() - t0, "engine": _core.git_revision}
    row.update(deposit(out))
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aspect-ratio", type=float, default=3.0)
    ap.add_argument("--spacing", type=float, required=True, help="particle spacing (m)")
    ap.add_argument("--e0", type=float, nargs="+", default=[0.75, 1.05])
    ap.add_argument("--sort", type=int, nargs="+", default=[50], help="sort_interval values")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    _core.set_num_threads(1)
    rows = []
    for sort_interval in args.sort:
        for e0 in args.e0:
            rows.append(run_one(args.aspect_ratio, args.spacing, e0, sort_interval))
            r = rows[-1]
            print(f"e0 = {e0:.2f}, sort {sort_interval:>3}: runout {r['runout']:.3f}, height {r['height']:.3f}, "
                  f"deposit area {r['area_ratio']:.3f}, mean e {r['void_ratio_mean']:.3f} ({r['wall_time_s']:.0f} s)",
                  flush=True)
    io.write_json({"command": " ".join(sys.argv), "runs": rows}, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The final deposit's body and toe against the spacing: where the deposit of a column is
still a given thickness thick, and where its front is (docs/validation.md, *Convergence*).

    python -m analysis.deposit_toe --aspect-ratio 0.5 --spacing 0.005 0.004 0.0025 0.002

Runs each column (the template at e0 = 0.95, one thread) and prints, per spacing, the front d
(the record's gap-based definition, docs/outputs.md) and, for each thickness, the first x
beyond the column's base length at which the free surface (the highest particle + dx/2 in each
column of width dx) lies below it. `--records` reads existing run records instead (a single
run's, or a study's from results/<study>/runs/).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from sphsand import io, record, resolve, runner
from sphsand.plotting import free_surface
from sphsand.study import point_record


def toe(ds, thicknesses=(0.02, 0.01, 0.005)) -> dict:
    scene = json.loads(ds.attrs["scene"])
    dx, di = scene["spacing"], scene["column"]["base_length"]
    pos = ds.position.isel(snapshot=-1).values
    xs, zs = free_surface(pos[:, 0], pos[:, -1], dx)
    row = {"spacing_mm": dx * 1000, "front_m": float(ds.front.values[-1]), "runout": float(ds.runout_final)}
    for h in thicknesses:
        beyond = xs[(zs < h) & (xs > 0.5 * di)]
        row[f"x_at_{h * 1000:g}mm"] = float(beyond.min()) if beyond.size else np.nan
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aspect-ratio", type=float, default=0.5)
    ap.add_argument("--spacing", type=float, nargs="*", default=[0.005, 0.004, 0.0025, 0.002])
    ap.add_argument("--e0", type=float, default=0.95)
    ap.add_argument("--records", nargs="*", default=None, help="run records to read instead of running")
    args = ap.parse_args(argv)
    if args.records:
        runs = [point_record(io.open_record(p)) for p in args.records]  # a study's records too
    else:
        runs = [record.build(runner.run(resolve({
            "scene": "column", "spacing": dx, "column": {"aspect_ratio": args.aspect_ratio},
            "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": args.e0}}}),
            threads=1)) for dx in args.spacing]
    for ds in runs:
        print("  ".join(f"{k} {v:.4g}" for k, v in toe(ds).items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

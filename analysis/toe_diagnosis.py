"""The toe of a deposit at rest: the particles beyond its resolved front, and what the model does
with them (docs/validation.md, *The toe*).

    python -m analysis.toe_diagnosis results/runout_convergence/runs/a1.5_e0.95_dx*_m0.nc [--thickness 0.01]

Per record, from its final snapshot: the toe (the particles beyond the thickness front at h_c,
sphsand.fronts.thickness_front) as a share of the material, and its length to the connected
front in millimetres and in spacings; in the
toe, the share whose mean effective stress p' lies below SIMSAND's stiffness floor p_min, the
share at the apex of the tension cut-off (p' and q both zero to 1 mPa: no stress at all), the
share whose kernel support (radius 2h) is cut by both the base and the free surface, and the
median p'; the same shares of the whole deposit for comparison. The share of the energy each
term dissipates in the toe is not in a record (the engine's ledger is summed over the
material), so it is not given here.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from sphsand import fronts, io
from sphsand.resolve import resolve
from sphsand.study import point_record

APEX = 1e-3  # Pa: p' and q below this are the apex's zero stress


def diagnose(ds, thickness: float) -> dict:
    scene = resolve(json.loads(ds.attrs["scene"]))
    geo, config = scene.extras["geometry"], scene.config
    dx = float(config["spacing"])
    support = 2.0 * float(config["numerics"]["h_over_dx"]) * dx
    params = config["material"]["parameters"]
    p_min = float(params.get("min_pressure", 0.0))
    x = ds.position.isel(snapshot=-1).values
    p = ds.p.isel(snapshot=-1).values
    q = ds.q.isel(snapshot=-1).values
    along = geo["sign"] * x[:, geo["axis"]] - geo["back_x"]
    up = x[:, -1] - geo["base_z"]
    front = fronts.thickness_front(along, up, dx, thickness)
    centres, heights = fronts.surface_profile(along, up, dx)
    column = np.clip(np.floor(np.maximum(along, 0.0) / dx).astype(int), 0, max(len(heights) - 1, 0))
    below_surface = heights[column] - up if len(heights) else np.zeros_like(up)
    cut_twice = (up < support) & (below_surface < support)

    def shares(mask):
        n = int(mask.sum())
        if n == 0:
            return {"n": 0, "below_p_min": np.nan, "at_apex": np.nan, "support_cut_twice": np.nan, "median_p": np.nan}
        return {"n": n, "below_p_min": float(np.mean(p[mask] < p_min)),
                "at_apex": float(np.mean((np.abs(p[mask]) < APEX) & (q[mask] < APEX))),
                "support_cut_twice": float(np.mean(cut_twice[mask])), "median_p": float(np.median(p[mask]))}

    toe = along > front
    tip = fronts.connected_extent(along, 0.0, dx, fronts.GAP)  # the toe ends at the connected front
    return {"spacing_mm": dx * 1000, "p_min": p_min, "front_m": front, "toe_length_mm": 1000 * (tip - front),
            "toe_length_spacings": (tip - front) / dx,
            "toe_share": float(toe.mean()),
            **{f"toe_{k}": v for k, v in shares(toe).items()},
            **{f"all_{k}": v for k, v in shares(np.ones_like(toe)).items()}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", nargs="+")
    ap.add_argument("--thickness", type=float, default=0.01, help="h_c of the resolved front (m)")
    args = ap.parse_args(argv)
    keys = None
    for path in args.records:
        ds = point_record(io.open_record(path))
        row = diagnose(ds, args.thickness)
        if keys is None:
            keys = list(row)
            print("| record | " + " | ".join(keys) + " |")
            print("|---|" + "---|" * len(keys))
        print(f"| {path.rsplit('/', 1)[-1]} | " + " | ".join(f"{row[k]:.3g}" for k in keys) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

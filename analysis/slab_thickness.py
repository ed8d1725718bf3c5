"""Why does the paper's 3D slab run out shorter than 2D plane strain? Runs the SIMSAND column
(e0 = 0.95) in 2D and as 3D slabs of the given thicknesses between the two free-slip symmetry
planes (the walls `symmetry_front` / `symmetry_back` of the column scene), and records per run
the final runout and height and where the released potential energy went: the plastic
(internal) work, the artificial viscosity between material particles, the base friction, and
the work of the wall forces (the dummy particles' stress and viscosity: base, back wall and,
in 3D, the symmetry planes), as fractions of the energy released.

    python -m analysis.slab_thickness --spacing 0.01 --thickness 0.05 0.10 \\
        --out results/slab/a1.5_10mm.json

One thread per run, runs one after another; the JSON is written atomically at the end.
docs/validation.md (*Open questions*) quotes the figures.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from sphsand import _core, io, record, resolve, runner

LEDGER = tuple(f"work_{name}" for name in _core.ledger_terms)  # the engine's list


def column(a: float, spacing: float, thickness: float | None) -> dict:
    scene = {"scene": "column", "spacing": spacing,
             "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}},
             "column": {"aspect_ratio": a}}
    if thickness is not None:
        scene["dimension"] = 3
        scene["column"]["slab_thickness"] = thickness
    return scene


def run_one(a: float, spacing: float, thickness: float | None) -> dict:
    t0 = time.perf_counter()
    out = runner.run(resolve(column(a, spacing, thickness)))
    ds = record.build(out)
    pe = np.asarray(ds.potential_energy).ravel()
    released = float(pe[0] - pe[-1])
    row = {"aspect_ratio": a, "spacing": spacing, "dimension": 2 if thickness is None else 3,
           "slab_thickness": thickness, "particles": int(out.sim.n_material),
           "runout": float(ds.runout_final), "height": float(ds.height_final),
           "stop_reason": str(ds.attrs.get("stop_reason")), "steps": int(ds.attrs["steps"]),
           "wall_time_s": time.perf_counter() - t0, "engine": _core.git_revision}
    # work_wall is the work of the wall forces on the material: negative when the walls take energy
    row.update({k: float(np.asarray(ds[k]).ravel()[-1]) / released for k in LEDGER})
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aspect-ratio", type=float, default=1.5)
    ap.add_argument("--spacing", type=float, required=True, help="particle spacing (m)")
    ap.add_argument("--thickness", type=float, nargs="+", default=[0.05], help="slab thicknesses (m)")
    ap.add_argument("--no-2d", action="store_true", help="skip the 2D plane-strain run")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    _core.set_num_threads(1)
    rows = []
    for thickness in ([] if args.no_2d else [None]) + list(args.thickness):
        rows.append(run_one(args.aspect_ratio, args.spacing, thickness))
        r = rows[-1]
        label = "2D" if thickness is None else f"3D slab {100 * thickness:g} cm"
        print(f"{label}: {r['particles']} particles, runout {r['runout']:.3f}, height {r['height']:.3f}; "
              + ", ".join(f"{k[5:]} {100 * r[k]:.1f} %" for k in LEDGER) + f" ({r['wall_time_s']:.0f} s)",
              flush=True)
    io.write_json({"command": " ".join(sys.argv), "runs": rows}, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

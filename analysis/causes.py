"""Variants of a study (studies/convergence.yaml by default) at one aspect ratio, one after
another on one thread: per run the final runout by the record's front (gaps of 3 spacings) and
by gaps of 6 and 12 (sphsand.probes), the height, and the shares of the released potential
energy taken by the stress work, the artificial viscosity and the walls' friction.

    python -m analysis.causes --aspect-ratio 1.5 --variants dx5 dx5_viscosity_floor \\
        --out results/causes/a1.5.json

docs/validation.md (*Causes*, *The runout measure*) quotes the figures. The JSON is written
atomically at the end (a partial set is never left behind); each run is also printed as it ends.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from sphsand import _core, io, probes, record, resolve, runner, study

GAPS = (probes.GAP, probes.WIDE_GAP, 12.0)


def run_variant(spec: dict, a: float, e0: float, variant: str) -> dict:
    t0 = time.perf_counter()
    out = runner.run(resolve(study.grid_scene(spec, a, e0, variant)), threads=1)
    ds = record.build(out)
    probe = probes.for_scene(out.sim.scene)
    positions = np.asarray(out.sim.position)
    released = float(ds.potential_energy.values[0] - ds.potential_energy.values[-1])
    return {
        "aspect_ratio": a, "e0": e0, "variant": variant, "stop_reason": out.stop_reason,
        "runout": float(ds.runout_final), "runout_connected": float(ds.runout_connected_final),
        "height": float(ds.height_final),
        **{f"runout_gap{g:g}": probe.connected_runout(positions, g) for g in GAPS},
        **{f"share_{k}": float(ds[f"work_{k}"].values[-1]) / released for k in ("stress", "viscous", "friction")},
        "steps": int(out.sim.steps), "wall_time_s": time.perf_counter() - t0, "engine": _core.git_revision,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", type=Path, default=Path("studies/convergence.yaml"))
    ap.add_argument("--aspect-ratio", type=float, required=True)
    ap.add_argument("--e0", type=float, default=0.95)
    ap.add_argument("--variants", nargs="+", required=True)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    _core.set_num_threads(1)
    spec = study.load_study(args.study)
    rows = []
    for variant in args.variants:
        r = run_variant(spec, args.aspect_ratio, args.e0, variant)
        rows.append(r)
        print(f"{variant}: runout {r['runout']:.3f} (gaps 6 / 12: {r['runout_gap6']:.3f} / {r['runout_gap12']:.3f}), "
              f"height {r['height']:.3f}, viscosity {r['share_viscous']:.1%}, {r['wall_time_s']:.0f} s", flush=True)
    io.write_json({"command": " ".join(sys.argv), "runs": rows}, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

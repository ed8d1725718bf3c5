"""CPU time of a particle-step in the 3D slab against the 2D column (the column template,
studies/convergence.yaml's variants dx10, dx10_3d and dx10_3d_side_walls at a = 1.5, e0 = 0.95):
each run takes the geostatic stage, then 200 steps of the release are timed by CPU time on one
thread; the three scenes interleaved round by round. sphsand.study's cost model takes the ratio
(PARTICLE_STEP_COST_3D); docs/performance.md quotes it.

    python benchmarks/cost_3d.py [--rounds 3] [--steps 200]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from sphsand import _core, resolve, runner, study

ROOT = Path(__file__).resolve().parents[1]
SCENES = (("2d", "dx10"), ("3d", "dx10_3d"), ("3d_side_walls", "dx10_3d_side_walls"))


def cost(spec: dict, variant: str, steps: int) -> tuple[float, int]:
    raw = study.grid_scene(spec, 1.5, 0.95, variant)
    raw.setdefault("run", {})["t_end"] = 1e-9  # the geostatic stage, then stop at the release
    sim = runner.run(resolve(raw), threads=1).sim
    t0 = time.process_time()
    for _ in range(steps):
        sim.step()
    return (time.process_time() - t0) / (steps * sim.n_material), sim.n_material


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=200)
    args = ap.parse_args()
    _core.set_num_threads(1)
    spec = study.load_study(ROOT / "studies/convergence.yaml")
    per = {name: [] for name, _ in SCENES}
    for k in range(args.rounds):
        for name, variant in SCENES:
            seconds, n = cost(spec, variant, args.steps)
            per[name].append(seconds)
            print(f"round {k + 1}: {name:14s} {n:5d} particles, {seconds * 1e6:.2f} us CPU a particle-step", flush=True)
    for name, values in per.items():
        ratios = [v / b for v, b in zip(values, per["2d"])]
        print(f"{name:14s} median {np.median(values) * 1e6:.2f} us; over 2d: median {np.median(values) / np.median(per['2d']):.1f}, "
              f"rounds {min(ratios):.1f}-{max(ratios):.1f}")


if __name__ == "__main__":
    main()

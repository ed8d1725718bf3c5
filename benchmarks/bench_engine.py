"""Engine throughput benchmark (`make bench`): particle-steps per second of 2D collapse columns
on 1 and 2 threads, median of repeated runs. Prints a table and writes results/bench/bench.json.

    python benchmarks/bench_engine.py [--repeats 5] [--steps 200] [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from sphsand import Simulation, _core

ROOT = Path(__file__).resolve().parents[1]


def column_scene(model: str, n_target: int) -> dict:
    """A column of basal length 0.2 m and height 0.1 m (a = 0.5) with about n_target particles,
    against a back wall on a rough base (Coulomb, mu = 0.28)."""
    dx = float(np.sqrt(0.2 * 0.1 / n_target))
    material = ({"model": "drucker_prager", "set": "bui2008_aluminium"} if model == "drucker_prager"
                else {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}})
    return {
        "spacing": dx, "material": material,
        "domain": {"lower": [-0.05, -0.05], "upper": [0.8, 0.3]},
        "bodies": [{"box": {"lower": [0.0, 0.0], "upper": [0.2, 0.1]}}],
        "walls": [
            {"name": "base", "normal": [0, 1], "span": [[-0.02, 0.0], [0.75, 0.0]], "friction": 0.28},
            {"name": "back", "normal": [1, 0], "span": [[0.0, 0.0], [0.0, 0.2]], "friction": 0.28},
        ],
    }


def measure(scene: dict, threads: int, steps: int, repeats: int) -> dict:
    _core.set_num_threads(threads)
    sim = Simulation(scene)
    for _ in range(20):  # warm-up: first neighbour lists, caches, the collapse starts
        sim.step()
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        rates.append(sim.n_material * steps / (time.perf_counter() - t0))
    return {"threads": threads, "particles": sim.n_material, "pairs": sim.engine.n_pairs,
            "steps_per_repeat": steps, "repeats": repeats,
            "particle_steps_per_s_median": statistics.median(rates),
            "particle_steps_per_s_all": rates}


def machine() -> dict:
    cpu = ""
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "engine": _core.version, "git_revision": _core.git_revision}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--quick", action="store_true", help="small sizes (smoke test)")
    args = ap.parse_args(argv)
    cases = ([("drucker_prager", 10_000), ("simsand", 10_000)] if not args.quick
             else [("drucker_prager", 1_000)])
    results = []
    for model, n in cases:
        for threads in (1, 2):
            r = measure(column_scene(model, n), threads, args.steps, args.repeats)
            r.update({"case": f"2D {model} column", "model": model})
            results.append(r)
            print(f"{r['case']:<28} N={r['particles']:>6} threads={threads}  "
                  f"{r['particle_steps_per_s_median'] / 1e6:6.3f} M particle-steps/s (median of {args.repeats})",
                  flush=True)
    out = ROOT / "results" / "bench" / "bench.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    payload = {"command": " ".join([Path(sys.executable).name] + sys.argv), "machine": machine(), "results": results}
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(payload, indent=2))
    tmp.replace(out)
    print(f"written {out.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

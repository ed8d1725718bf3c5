"""Engine throughput benchmark (`make bench`): particle-steps and pair visits per second of the
2D SIMSAND column (e0 = 0.95) at about 2,500 / 10,000 / 40,000 particles and the 2D
Drucker-Prager column at 10,000, on 1 and 2 threads, median of repeated runs, with the wall time
split by phase (neighbour search, velocity gradient, stress update, forces, integration; timed
inside the engine's step). Prints a table and writes results/bench/bench.json.

    python benchmarks/bench_engine.py [--repeats 5] [--steps 100] [--quick]
        [--case simsand:10000 ...] [--threads 1 2] [--json PATH]

`make bench REF=<revision>` times this build against another, side by side (bench_compare.py).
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
    """The 2D column template (a = 2, di = 0.1 m: back wall, rough base, gate removed at t = 0,
    K0 geostatic stresses) with about n_target particles; SIMSAND at e0 = 0.95 or the
    Drucker-Prager aluminium bars of Bui et al. (2008)."""
    # a spacing that divides the column's width and height (the template fills whole rows)
    dx = 0.1 / max(1, round(float(np.sqrt(n_target / 2.0))))
    material = ({"model": "drucker_prager", "set": "bui2008_aluminium"} if model == "drucker_prager"
                else {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}})
    return {"scene": "column", "spacing": dx, "material": material, "column": {"aspect_ratio": 2.0}}


PHASES = ("neighbours", "velocity_gradient", "stress_update", "forces", "integration")
SUB_PHASES = ("neighbour_rebuild",)  # part of "neighbours": re-sort, cell grid, candidate list


def measure(scene: dict, threads: int, steps: int, repeats: int) -> dict:
    _core.set_num_threads(threads)
    sim = Simulation(scene)
    for _ in range(20):  # warm-up: first neighbour lists, caches, the collapse starts
        sim.step()
    rates, pair_rates, phases = [], [], []
    builds0 = sim.engine.neighbour_builds
    for _ in range(repeats):
        sim.engine.reset_phase_times()
        pairs = 0
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
            pairs += sim.engine.n_pairs
        elapsed = time.perf_counter() - t0
        rates.append(sim.n_material * steps / elapsed)
        pair_rates.append(pairs / elapsed)
        pt = sim.engine.phase_times()
        phases.append({k: pt[k] / elapsed for k in PHASES + SUB_PHASES})
    k_med = int(np.argsort(rates)[len(rates) // 2])
    return {"threads": threads, "particles": sim.n_material, "pairs": sim.engine.n_pairs,
            "spacing": scene["spacing"], "steps_per_repeat": steps, "repeats": repeats,
            "particle_steps_per_s_median": statistics.median(rates),
            "pair_visits_per_s_median": statistics.median(pair_rates),
            "particle_steps_per_s_all": rates,
            "neighbour_skin": sim.scene.config["numerics"]["neighbour_skin"],
            "sort_interval": sim.scene.config["numerics"]["sort_interval"],
            "candidates_per_pair": sim.engine.n_candidates / sim.engine.n_pairs,
            "neighbour_builds_per_step": (sim.engine.neighbour_builds - builds0) / (steps * repeats),
            "phase_fractions_of_median_repeat": phases[k_med]}


def machine() -> dict:
    cpu = ""
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "engine": _core.version, "git_revision": _core.git_revision,
            "package": str(Path(_core.__file__).resolve().parent)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--quick", action="store_true", help="small sizes (smoke test)")
    ap.add_argument("--case", action="append", default=[], metavar="MODEL:N",
                    help="only this case (simsand or drucker_prager, about N particles); repeatable")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--json", type=Path, help="write the results here instead of results/bench/bench.json")
    args = ap.parse_args(argv)
    cases = ([("simsand", 2_500), ("simsand", 10_000), ("simsand", 40_000), ("drucker_prager", 10_000)]
             if not args.quick else [("simsand", 1_000)])
    if args.case:
        cases = []
        for c in args.case:
            model, _, n = c.partition(":")
            if model not in ("simsand", "drucker_prager") or not n.isdigit():
                ap.error(f"--case {c!r}: allowed MODEL:N with MODEL simsand or drucker_prager, N an integer")
            cases.append((model, int(n)))
    results = []
    print(f"{'case':<24} {'N':>6} {'thr':>3} {'Mps/s':>7} {'Mpairs/s':>8}  "
          + " ".join(f"{p[:10]:>10}" for p in PHASES) + f" {'(rebuild)':>10}")
    for model, n in cases:
        for threads in args.threads:
            r = measure(column_scene(model, n), threads, args.steps, args.repeats)
            r.update({"case": f"2D {model} column", "model": model})
            results.append(r)
            ph = r["phase_fractions_of_median_repeat"]
            print(f"{r['case']:<24} {r['particles']:>6} {threads:>3} {r['particle_steps_per_s_median'] / 1e6:7.3f} "
                  f"{r['pair_visits_per_s_median'] / 1e6:8.2f}  " + " ".join(f"{100 * ph[p]:9.1f}%" for p in PHASES + SUB_PHASES),
                  flush=True)
    print(f"Mps/s: 10^6 particle-steps per second, median of {args.repeats} repeats of {args.steps} steps; "
          "Mpairs/s: 10^6 pair visits (pair-list entries per step) per second; phases: share of the wall time; "
          "(rebuild): the part of neighbours spent re-sorting and rebuilding the candidate list")
    write_results(args.json or "bench.json", {"results": results})
    return 0


def write_results(name, payload: dict) -> None:
    """results/bench/<name> (or the path given), with the command and the machine, written
    atomically."""
    out = name if isinstance(name, Path) else ROOT / "results" / "bench" / name
    out.parent.mkdir(parents=True, exist_ok=True)
    payload = {"command": " ".join([Path(sys.executable).name] + sys.argv), "machine": machine(), **payload}
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(payload, indent=2))
    tmp.replace(out)
    print(f"written {out}")


if __name__ == "__main__":
    sys.exit(main())

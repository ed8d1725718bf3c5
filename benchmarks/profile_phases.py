"""Milliseconds a step by phase for the bench's 2D SIMSAND column (benchmarks/bench_engine.py's
scene), the best of three windows of 100 steps after 20 warm-up steps. For profiling work
between full `make bench` runs; docs/performance.md's "Where the time goes" figures come from it.

A window later in a collapse, at another spacing or time-step factor: `--aspect-ratio` and
`--spacing` give the column template's own (instead of the bench's a = 2 at about `--particles`),
`--cfl` the time-step factor, `--advance` the time in tc = sqrt(hi / g) to run before the
windows, `--window` their number of steps, `--max-substep-strain` SIMSAND's sub-step bound.

`--scene rings`: the peer benchmark's colliding rings instead (benchmarks/bench_peer.py, linear
elastic, cubic spline, artificial stress), `--skip-steps` steps before the windows (the rings
touch after about 250). `--json` also writes the result there (benchmarks/phase_compare.py).

    python benchmarks/profile_phases.py [--threads 1] [--particles 10000] [--model simsand]
        [--aspect-ratio 1.5 --spacing 0.002] [--cfl 0.8] [--advance 1.0] [--window 200] [--max-substep-strain 4e-4]
    python benchmarks/profile_phases.py --scene rings [--skip-steps 300]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_engine import column_scene  # noqa: E402
from bench_peer import rings_scene  # noqa: E402

from sphsand import Simulation, _core  # noqa: E402
from sphsand.record import characteristic_time  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", choices=("column", "rings"), default="column")
    ap.add_argument("--skip-steps", type=int, default=0, help="steps before the windows (after --advance)")
    ap.add_argument("--json", type=Path, help="also write the result here")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--particles", type=int, default=10_000)
    ap.add_argument("--model", choices=("simsand", "drucker_prager"), default="simsand")
    ap.add_argument("--aspect-ratio", type=float, help="the column's a (with --spacing)")
    ap.add_argument("--spacing", type=float, help="m (with --aspect-ratio)")
    ap.add_argument("--cfl", type=float, help="the time-step factor (default: the scene's)")
    ap.add_argument("--advance", type=float, default=0.0, help="t / tc to run before the windows")
    ap.add_argument("--window", type=int, default=100, help="steps a window")
    ap.add_argument("--max-substep-strain", type=float, help="SIMSAND's sub-step bound (default: the set's)")
    args = ap.parse_args()
    if (args.aspect_ratio is None) != (args.spacing is None):
        ap.error("--aspect-ratio and --spacing go together")
    if args.scene == "rings" and (args.aspect_ratio is not None or args.cfl is not None or args.advance > 0
                                  or args.max_substep_strain is not None):
        ap.error("--scene rings takes none of the column's options (--aspect-ratio, --cfl, --advance, ...)")
    _core.set_num_threads(args.threads)
    scene = column_scene(args.model, args.particles) if args.scene == "column" else rings_scene()
    if args.aspect_ratio is not None:
        scene.update(spacing=args.spacing, column={"aspect_ratio": args.aspect_ratio})
    if args.cfl is not None:
        scene["numerics"] = {"cfl": args.cfl}
    if args.max_substep_strain is not None:
        if args.model != "simsand":
            ap.error("--max-substep-strain is a SIMSAND parameter")
        scene["material"]["parameters"]["max_substep_strain"] = args.max_substep_strain
    sim = Simulation(scene)
    for _ in range(20):
        sim.step()
    if args.advance > 0:
        sim.advance(args.advance * characteristic_time(sim.scene))
    for _ in range(args.skip_steps):
        sim.step()
    best = None
    for _ in range(3):
        sim.engine.reset_phase_times()
        t0 = time.perf_counter()
        for _ in range(args.window):
            sim.step()
        per_step = (time.perf_counter() - t0) / args.window
        phases = {k: v / args.window for k, v in sim.engine.phase_times().items() if k != "steps"}
        if best is None or per_step < best[0]:
            best = (per_step, phases)
    per_step, phases = best
    what = f"{args.model} column" if args.scene == "column" else "rings"
    print(f"{what}, {sim.n_material} particles, {args.threads} thread(s): "
          f"{1e3 * per_step:.2f} ms a step, {sim.n_material / per_step / 1e6:.3f} x 10^6 particle-steps/s")
    for k, v in phases.items():
        print(f"  {k:<18} {1e3 * v:7.3f} ms")
    if args.json:
        args.json.write_text(json.dumps({"particles": sim.n_material, "threads": args.threads,
                                         "ms": {"step": 1e3 * per_step, **{k: 1e3 * v for k, v in phases.items()}}}))


if __name__ == "__main__":
    main()

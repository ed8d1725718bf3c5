"""SIMSAND's stress-update paths counted over a collapsing column: how many point updates end at
the apex, elastic or in a Newton return, how many sub-steps they take, how many strength
evaluations a return needs, and how often the lanes hand a point to the point update, its
cutting plane and its last resort. The counts of docs/performance.md, *Where a step at cfl 0.8
goes*; they say where a long time step's extra cost lies, not how long anything takes.

Needs an engine built with the counters (each an increment in the inner loops, so never a
release): configure a build directory of its own with

    cmake -S . -B build/counters -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKBUILD_PROJECT_VERSION=0.2.0 \\
        -DSPHSAND_RETURN_COUNTERS=ON -Dpybind11_DIR=$(.venv/bin/python -m pybind11 --cmakedir) \\
        -DEigen3_DIR=$(.venv/bin/python -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")/cmeel.prefix/share/eigen3/cmake
    ninja -C build/counters

and pass it as --build (the package is taken from this tree, the engine from there). The column
is the template's on the fixed base at e0 = 0.95, from the release (K0 stresses) to --until tc,
the counts per window of t / tc.

    python benchmarks/count_returns.py --build build/counters [--aspect-ratio 1.5] [--spacing 0.002]
        [--cfl 0.8] [--windows 0.5 1 2 3.5] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def load_counting_engine(build: Path):
    """The sphsand package of this tree with the engine of `build` (a build with the counters)."""
    engines = sorted(build.glob("_core*.so"))
    if not engines:
        sys.exit(f"no _core*.so in {build}: build it first (this script's docstring)")
    root = Path(tempfile.mkdtemp(prefix="sphsand-counters-"))
    shutil.copytree(REPO / "bindings" / "sphsand", root / "sphsand",
                    ignore=shutil.ignore_patterns("_core*.so", "__pycache__"))
    shutil.copy(engines[0], root / "sphsand")
    # an editable install's finder would hand out its own package first
    sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in type(f).__module__]
    sys.path.insert(0, str(root))
    import sphsand
    from sphsand import _core

    if not hasattr(_core.testing, "simsand_return_counters"):
        sys.exit(f"{engines[0]} was built without -DSPHSAND_RETURN_COUNTERS=ON")
    return sphsand, _core


def shares(c: dict) -> dict:
    """The counts of a window as the shares and means the docs quote."""
    substeps = max(c["substeps"], 1)
    plastic = c["substep_plastic"] + c["newton_to_apex"]
    evaluations = c["evaluations_per_solve"]
    multi = sum(c["substeps_per_point"][1:])
    return {
        "point updates": c["points"],
        "sub-steps a point (mean)": c["substeps"] / max(c["points"], 1),
        "points with more than one sub-step": multi / max(c["points"], 1),
        "sub-steps at the apex (trial in tension)": c["substep_apex"] / substeps,
        "sub-steps elastic": c["substep_elastic"] / substeps,
        "sub-steps plastic (a Newton return)": plastic / substeps,
        "of them ending at the apex": c["newton_to_apex"] / max(plastic, 1),
        "strength evaluations a return (mean)": c["newton_evaluations"] / max(plastic, 1),
        "returns of 2 / 3 / 4 / 5+ evaluations": [evaluations[k] / max(plastic, 1) for k in (1, 2, 3)]
                                                 + [sum(evaluations[4:]) / max(plastic, 1)],
        "points whose largest increment is a shear": c["largest_shear"] / max(c["points"], 1),
        "points to the point update (failed / too large)": [c["by_point_failed"], c["by_point_large"]],
        "point update's finer levels / last resorts": [c["point_substep_levels"], c["point_last_resort"]],
        "cutting-plane sub-steps / failed": [c["cutting_plane_calls"], c["cutting_plane_failures"]],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", type=Path, required=True, help="a build directory with the counters")
    ap.add_argument("--aspect-ratio", type=float, default=1.5)
    ap.add_argument("--spacing", type=float, default=0.002)
    ap.add_argument("--cfl", type=float, default=0.8)
    ap.add_argument("--max-substep-strain", type=float, help="SIMSAND's sub-step bound (default: the set's)")
    ap.add_argument("--windows", type=float, nargs="+", default=[0.5, 1.0, 2.0, 3.5],
                    help="the windows' ends in t / tc")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    sphsand, _core = load_counting_engine(args.build.resolve())
    from sphsand.record import characteristic_time

    _core.set_num_threads(1)
    material = {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}
    if args.max_substep_strain is not None:
        material["parameters"]["max_substep_strain"] = args.max_substep_strain
    scene = {"scene": "column", "spacing": args.spacing, "material": material,
             "column": {"aspect_ratio": args.aspect_ratio}, "numerics": {"cfl": args.cfl}}
    sim = sphsand.Simulation(scene)
    tc = characteristic_time(sim.scene)
    print(f"a = {args.aspect_ratio:g}, {args.spacing * 1e3:g} mm, cfl {args.cfl:g}, {sim.n_material} particles, "
          f"one thread; engine {args.build}")
    rows, start = [], 0.0
    for end in args.windows:
        _core.testing.simsand_reset_return_counters()
        steps0 = sim.engine.steps if hasattr(sim.engine, "steps") else None
        sim.advance(end * tc)  # to the window's end
        counts = _core.testing.simsand_return_counters()
        row = {"window": f"{start:g}-{end:g} tc", **shares(counts), "counts": counts}
        if steps0 is not None:
            row["steps"] = sim.engine.steps - steps0
        rows.append(row)
        start = end
    for row in rows:
        print(f"\n{row['window']}" + (f", {row['steps']} steps" if "steps" in row else ""))
        for key, value in row.items():
            if key in ("window", "counts", "steps"):
                continue
            text = (", ".join(f"{v:.3f}" if isinstance(v, float) else str(v) for v in value)
                    if isinstance(value, list) else f"{value:.3f}" if isinstance(value, float) else str(value))
            print(f"  {key:<50} {text}")
    if args.json:
        args.json.write_text(json.dumps({"scene": scene, "windows": rows}, indent=1))


if __name__ == "__main__":
    main()

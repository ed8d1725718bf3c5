"""Whole columns, this build against a reference revision, side by side on one machine
(`make bench-whole REF=v0.1.0`).

The bench window of `make bench` is the first 520 steps of a collapse; a whole run to rest also
pays for what the collapse brings later (a spread deposit, more neighbour-list rebuilds, more
free-surface points, wall dummies under the whole deposit) and for its number of steps. Here
both builds (the reference built once in a git worktree, as `make bench REF=` does) run the same
column to rest, each run in its own process on one thread, interleaved round by round (this,
reference, this, ...) so that a drift of the machine's speed falls on both. Printed per run:
the steps to rest, the wall and CPU seconds, the throughput; per round the ratio of the CPU
times (reference over this: above 1 means this build takes less core time); then the ratio's
median and range. Writes results/bench/whole_compare.json. `--side-by-side` starts a round's two
runs at once, each in its own process on its own core (a 2-core machine then takes one run's time a
round, and both runs meet the same load at the same time); the ratio is still of CPU times.

The scene: the column template at a given aspect ratio, spacing and e0 (SIMSAND, Toyoura sand).
`--base coulomb` (the default) runs both revisions on the Coulomb 0.28 floor, the only base
0.1.0 has (`column.base: {condition: coulomb}` here); `--base default` runs each revision's
default base (this one's fixed base against 0.1.0's Coulomb floor: the cost of the release as
shipped). `--cfl` sets the time-step factor of this build's runs (a study that runs at another
factor than the default, as `studies/paper.yaml` at 0.8), `--ref-cfl` the reference's (by
default it keeps its own; the same factor on both times the engine alone, e.g. a change of this
tree against its last commit).
Results differ between revisions where the physics changed; the steps are printed.

    python benchmarks/whole_compare.py --ref v0.1.0 [--aspect-ratio 1.5] [--spacing 0.002]
        [--e0 0.95] [--base coulomb|default] [--cfl 0.8] [--ref-cfl 0.8] [--rounds 3] [--side-by-side]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
from bench_compare import build_reference, build_this, site_env  # noqa: E402

# The child: runs one column to rest with the sphsand on its path and prints one JSON line.
CHILD = r"""
import json, sys, time
import sphsand
from sphsand import resolve, runner
from sphsand.config import ConfigError
a, dx, e0, base, cfl = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], sys.argv[5]
scene = {"scene": "column", "spacing": dx, "column": {"aspect_ratio": a},
         "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": e0}}}
if cfl != "default":
    scene["numerics"] = {"cfl": float(cfl)}
if base == "coulomb":
    try:
        resolved = resolve({**scene, "column": {**scene["column"], "base": {"condition": "coulomb"}}})
    except ConfigError as exc:  # 0.1.0 has no base option: its floor is the Coulomb one
        if "'base'" not in str(exc):
            raise
        resolved = resolve(scene)
else:
    resolved = resolve(scene)
cpu0, t0 = time.process_time(), time.perf_counter()
out = runner.run(resolved, threads=1)
wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
n = int(out.sim.n_material)
print(json.dumps({"location": sphsand.__file__, "stop": out.stop_reason, "steps": int(out.sim.steps),
                  "particles": n, "wall": wall, "cpu": cpu, "rate": n * out.sim.steps / wall,
                  "runout": float(out.series.values["runout"][-1]) if "runout" in out.series.values else None}))
"""


def start_run(site: Path, a: float, dx: float, e0: float, base: str, cfl: str, tmp: str) -> subprocess.Popen:
    """One whole column started in its own process, importing sphsand from `site` only (as
    bench_compare)."""
    env = {**site_env(site), "OMP_NUM_THREADS": "1"}
    # the output goes to files, not pipes: a side-by-side run waited for second cannot stall on
    # a full pipe while the first is waited for
    with open(Path(tmp) / "stdout", "w") as out, open(Path(tmp) / "stderr", "w") as err:
        return subprocess.Popen([sys.executable, "-S", "-c", CHILD, str(a), str(dx), str(e0), base, cfl],
                                env=env, cwd=tmp, stdout=out, stderr=err)


def finish_run(proc: subprocess.Popen, site: Path, tmp: str) -> dict:
    """The JSON line of the run started in `tmp`, once it has ended."""
    proc.wait()
    if proc.returncode != 0:
        err = (Path(tmp) / "stderr").read_text()
        raise SystemExit(f"the run with sphsand from {site} failed (exit {proc.returncode}):\n{err}")
    out = (Path(tmp) / "stdout").read_text()
    row = json.loads(out.strip().splitlines()[-1])
    if not row["location"].startswith(str(site)):
        raise SystemExit(f"the run did not import sphsand from {site}: {row['location']}")
    return row


def one_run(site: Path, a: float, dx: float, e0: float, base: str, cfl: str = "default") -> dict:
    """One whole column in its own process, waited for."""
    with tempfile.TemporaryDirectory() as tmp:
        return finish_run(start_run(site, a, dx, e0, base, cfl, tmp), site, tmp)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ref", required=True, help="a git revision: tag, branch or commit")
    ap.add_argument("--aspect-ratio", type=float, default=1.5)
    ap.add_argument("--spacing", type=float, default=0.002)
    ap.add_argument("--e0", type=float, default=0.95)
    ap.add_argument("--base", choices=("coulomb", "default"), default="coulomb")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cfl", type=float, default=None,
                    help="time-step factor of this build's runs (e.g. the paper study's 0.8); default: the build's own")
    ap.add_argument("--ref-cfl", type=float, default=None,
                    help="time-step factor of the reference's runs; default: the reference's own")
    ap.add_argument("--side-by-side", action="store_true",
                    help="start a round's two runs at once, one core each (needs two idle cores)")
    args = ap.parse_args(argv)
    if args.rounds < 1:
        raise SystemExit(f"--rounds is {args.rounds}; allowed: 1 or more")
    ref_site = build_reference(args.ref)
    this_site = build_this()
    cur, ref = [], []
    this_cfl = "default" if args.cfl is None else str(args.cfl)
    ref_cfl = "default" if args.ref_cfl is None else str(args.ref_cfl)
    sides = (("this", this_site, cur, this_cfl), (args.ref, ref_site, ref, ref_cfl))
    scene = (args.aspect_ratio, args.spacing, args.e0, args.base)

    def show(k: int, side: str, r: dict) -> None:
        print(f"  round {k + 1}, {side}: {r['stop']} after {r['steps']:,} steps, {r['particles']:,} particles, "
              f"{r['wall']:.0f} s wall, {r['cpu']:.0f} s CPU, {r['rate'] / 1e6:.3f} Mps/s", flush=True)

    for k in range(args.rounds):
        if args.side_by_side:
            with tempfile.TemporaryDirectory() as tmp_this, tempfile.TemporaryDirectory() as tmp_ref:
                tmps = (tmp_this, tmp_ref)
                procs = [start_run(site, *scene, cfl, tmp) for (_, site, _, cfl), tmp in zip(sides, tmps)]
                try:
                    for (side, site, rows, _), proc, tmp in zip(sides, procs, tmps):
                        rows.append(finish_run(proc, site, tmp))
                        show(k, side, rows[-1])
                finally:  # one run failed: the other is not left running
                    for proc in procs:
                        if proc.poll() is None:
                            proc.kill()
                            proc.wait()
        else:
            for side, site, rows, cfl in sides:
                rows.append(one_run(site, *scene, cfl))
                show(k, side, rows[-1])
    ratios = [r["cpu"] / c["cpu"] for c, r in zip(cur, ref)]
    report = {"ref": args.ref, "aspect_ratio": args.aspect_ratio, "spacing": args.spacing, "e0": args.e0,
              "base": args.base, "cfl_this": this_cfl, "cfl_reference": ref_cfl, "rounds": args.rounds, "side_by_side": args.side_by_side,
              "this": cur, "reference": ref,
              "cpu_ratio_median": statistics.median(ratios), "cpu_ratio_min": min(ratios),
              "cpu_ratio_max": max(ratios), "cpu_ratios": ratios}
    print(f"a = {args.aspect_ratio:g}, {1000 * args.spacing:g} mm, e0 = {args.e0:g}, base {args.base}, cfl of this "
          f"{this_cfl}, of {args.ref} {ref_cfl}, one thread: "
          f"CPU time this {statistics.median(c['cpu'] for c in cur):.0f} s, {args.ref} "
          f"{statistics.median(r['cpu'] for r in ref):.0f} s (medians); {args.ref} over this "
          f"{report['cpu_ratio_median']:.2f} (rounds {min(ratios):.2f}-{max(ratios):.2f})", flush=True)
    from bench_engine import write_results
    write_results("whole_compare.json", report)
    return 0


if __name__ == "__main__":
    sys.exit(main())

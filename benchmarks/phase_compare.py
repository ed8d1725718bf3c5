"""The phases of a step in this build against a reference revision, on one machine in one run.

Each round runs benchmarks/profile_phases.py (this tree's copy, with the options after `--`)
once in each build, in separate processes: by default the two at once, one thread each, each
pinned to a core of its own (the cores swapped from round to round), so that both see the
same machine; `--sequential` runs them one after the other instead (alternating which goes
first), for thread counts above one. A shared machine's speed drifts by tens of percent
between rounds and moves every phase of a run together, so the ratio of a phase is taken
within a round, and its median and range over the rounds are printed. Builds as
benchmarks/bench_compare.py does (the reference in a git worktree under build/bench-ref/).
Writes results/bench/phase_compare.json.

    python benchmarks/phase_compare.py --ref HEAD [--rounds 6] [--sequential --threads 2]
        [-- --scene rings --skip-steps 300 | -- --aspect-ratio 1.5 --spacing 0.002 --cfl 0.8 --advance 1.0]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_compare import ROOT, build_reference, build_this, git, site_env  # noqa: E402

PROFILE = ROOT / "benchmarks" / "profile_phases.py"


def start(site: Path, threads: int, core: int | None, options: list[str], out: Path) -> subprocess.Popen:
    command = [sys.executable, "-S", str(PROFILE), "--threads", str(threads), "--json", str(out), *options]
    if core is not None:
        command = ["taskset", "-c", str(core), *command]
    env = dict(site_env(site), OMP_NUM_THREADS=str(threads))
    return subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.DEVNULL)


def one_round(sites: dict, k: int, args, options: list[str], tmp: Path) -> dict:
    out = {name: tmp / f"{name}{k}.json" for name in sites}
    if args.sequential:
        order = list(sites) if k % 2 == 0 else list(sites)[::-1]
        for name in order:
            if start(sites[name], args.threads, None, options, out[name]).wait() != 0:
                raise SystemExit(f"profile_phases failed in the {name} build")
    else:
        procs = {name: start(site, 1, (k + i) % 2, options, out[name]) for i, (name, site) in enumerate(sites.items())}
        for name, proc in procs.items():
            if proc.wait() != 0:
                raise SystemExit(f"profile_phases failed in the {name} build")
    return {name: json.loads(path.read_text())["ms"] for name, path in out.items()}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    options = argv[argv.index("--") + 1:] if "--" in argv else []
    own = argv[:argv.index("--")] if "--" in argv else argv
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ref", required=True, help="a git revision: tag, branch or commit")
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--sequential", action="store_true", help="one build after the other, not side by side")
    ap.add_argument("--threads", type=int, default=1, help="threads of each run (with --sequential)")
    args = ap.parse_args(own)
    if args.threads != 1 and not args.sequential:
        ap.error(f"--threads {args.threads}: side by side each run has one core; allowed: --threads 1, "
                 "or --sequential")
    if not args.sequential and ((os.cpu_count() or 1) < 2 or shutil.which("taskset") is None):
        ap.error("side by side needs two cores and taskset (util-linux); allowed on this machine: --sequential")
    sites = {"this": build_this(), "ref": build_reference(args.ref)}
    rounds = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            rounds.append(one_round(sites, k, args, options, Path(tmp)))
            r = rounds[-1]
            print(f"round {k + 1}: this {r['this']['step']:.3f} ms a step, {args.ref} {r['ref']['step']:.3f}, "
                  f"ratio {r['this']['step'] / r['ref']['step']:.3f}", flush=True)
    phases = [p for p in rounds[0]["this"] if all(p in r["ref"] and p in r["this"] for r in rounds)]
    summary = {}
    print(f"\nms, medians of {args.rounds} rounds ({'sequential, %d thread(s)' % args.threads if args.sequential else 'side by side, one thread each'}); "
          f"profile_phases.py {' '.join(options)}")
    print(f"{'phase':<20} {'this':>9} {args.ref[:12]:>12} {'this / ref: median (range of rounds)':>40}")
    for p in phases:
        ratios = [r["this"][p] / r["ref"][p] for r in rounds if r["ref"][p] > 0]
        this_median = statistics.median(r["this"][p] for r in rounds)
        ref_median = statistics.median(r["ref"][p] for r in rounds)
        summary[p] = {"this_ms": [r["this"][p] for r in rounds], "ref_ms": [r["ref"][p] for r in rounds],
                      "ratio_median": statistics.median(ratios) if ratios else None,
                      "ratio_range": [min(ratios), max(ratios)] if ratios else None}
        spread = f"{statistics.median(ratios):.3f} ({min(ratios):.3f}-{max(ratios):.3f})" if ratios else "-"
        print(f"{p:<20} {this_median:9.3f} {ref_median:12.3f} {spread:>40}")
    results = ROOT / "results" / "bench"
    results.mkdir(parents=True, exist_ok=True)
    payload = {"ref": args.ref, "ref_commit": git("rev-parse", f"{args.ref}^{{commit}}"),
               "this_revision": git("describe", "--always", "--dirty"), "rounds": args.rounds,
               "arrangement": "sequential" if args.sequential else "side by side", "threads": args.threads,
               "profile_options": options, "phases": summary}
    partial = results / "phase_compare.json.partial"
    partial.write_text(json.dumps(payload, indent=1))
    partial.replace(results / "phase_compare.json")
    print(f"written {results / 'phase_compare.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

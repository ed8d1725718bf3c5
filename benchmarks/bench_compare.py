"""This build against a reference revision, side by side on one machine (`make bench REF=v0.1.0`).

The reference is checked out in a git worktree and built once into build/bench-ref/<commit>/
(its own package directory, not the venv). Both builds then run the same measurement, this
file's copy of benchmarks/bench_engine.py, in separate processes, interleaved round by round
(current, reference, current, ...) so that a drift of the machine's speed during the run falls
on both. Prints the medians, every round's ratio and the ratio's median and range, and writes
results/bench/compare.json.

    python benchmarks/bench_compare.py --ref v0.1.0 [--rounds 5] [--repeats 3] [--steps 100]
        [--particles 10000] [--threads 1 2]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks" / "bench_engine.py"


def git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(ROOT), *args], check=True, capture_output=True,
                          text=True).stdout.strip()


def pip_build(source: Path, home: Path) -> Path:
    """Build the package at `source` into home/site (a plain, non-editable install of the
    package alone, with its own CMake build directory home/cmake, incremental)."""
    site, tmp = home / "site", home / "site.partial"
    subprocess.run(["rm", "-rf", str(tmp)], check=True)
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(tmp),
                    "-Cbuild-dir=" + str(home / "cmake"), str(source)], check=True)
    subprocess.run(["rm", "-rf", str(site)], check=True)
    tmp.rename(site)
    return site


def build_reference(ref: str) -> Path:
    """The reference's package directory (built on first use): a worktree at the commit, built
    into build/bench-ref/<commit>/site."""
    commit = git("rev-parse", "--verify", f"{ref}^{{commit}}")
    home = ROOT / "build" / "bench-ref" / commit
    if (home / "site" / ".complete").exists():
        return home / "site"
    src = home / "src"
    if not src.exists():
        git("worktree", "add", "--detach", str(src), commit)
    print(f"building {ref} ({commit[:12]}) in {src.relative_to(ROOT)} (a few minutes, once)", flush=True)
    site = pip_build(src, home)
    (site / ".complete").write_text(commit + "\n")
    return site


def build_this() -> Path:
    """This working tree, built the same way as the reference (an editable development install
    differs in build options and would be timed instead of the tree)."""
    print("building this working tree into build/bench-this/", flush=True)
    return pip_build(ROOT, ROOT / "build" / "bench-this")


def site_env(site: Path) -> dict:
    """The environment of a child `python -S` that imports sphsand from `site` only: `-S` skips
    the venv's .pth hooks (an editable install's finder would win over PYTHONPATH), the venv's
    packages come after `site` on the path."""
    import sysconfig
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(site), sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]])
    return env


def one_round(site: Path, particles: int, threads: int, repeats: int, steps: int) -> dict:
    """One bench_engine measurement in its own process, importing sphsand from `site` only."""
    env = site_env(site)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "round.json"
        subprocess.run([sys.executable, "-S", str(BENCH), "--case", f"simsand:{particles}", "--threads",
                        str(threads), "--repeats", str(repeats), "--steps", str(steps), "--json", str(out)],
                       check=True, env=env, cwd=tmp, stdout=subprocess.DEVNULL)
        data = json.loads(out.read_text())
    r = data["results"][0]
    return {"revision": data["machine"]["git_revision"], "location": data["machine"].get("package", ""),
            "rates": r["particle_steps_per_s_all"], "median": r["particle_steps_per_s_median"],
            "particles": r["particles"]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ref", required=True, help="a git revision: tag, branch or commit")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=3, help="repeats inside each round")
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--particles", type=int, default=10_000)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args(argv)
    site = build_reference(args.ref)
    this_site = build_this()
    report = {"ref": args.ref, "rounds": args.rounds, "cases": []}
    for threads in args.threads:
        cur, ref = [], []
        for k in range(args.rounds):
            cur.append(one_round(this_site, args.particles, threads, args.repeats, args.steps))
            ref.append(one_round(site, args.particles, threads, args.repeats, args.steps))
            print(f"  {threads} thread(s), round {k + 1}: this {cur[-1]['median'] / 1e6:.3f}, "
                  f"{args.ref} {ref[-1]['median'] / 1e6:.3f} Mps/s", flush=True)
        ratios = [c["median"] / r["median"] for c, r in zip(cur, ref)]
        case = {"threads": threads, "particles": cur[0]["particles"],
                "this": {"revision": cur[0]["revision"], "median": statistics.median(c["median"] for c in cur),
                         "rounds": [c["median"] for c in cur]},
                "reference": {"revision": ref[0]["revision"], "median": statistics.median(r["median"] for r in ref),
                              "rounds": [r["median"] for r in ref]},
                "ratio_median": statistics.median(ratios), "ratio_min": min(ratios), "ratio_max": max(ratios),
                "ratios": ratios}
        for side, rounds, where in (("this", cur, this_site), ("reference", ref, site)):
            if not all(r["location"].startswith(str(where)) for r in rounds):
                raise SystemExit(f"the {side} rounds did not import sphsand from {where}: {rounds[0]['location']}")
        report["cases"].append(case)
        print(f"2D SIMSAND column, {case['particles']} particles, {threads} thread(s): this "
              f"({case['this']['revision']}) {case['this']['median'] / 1e6:.3f}, {args.ref} "
              f"({case['reference']['revision']}) {case['reference']['median'] / 1e6:.3f} Mps/s; ratio "
              f"{case['ratio_median']:.3f} (rounds {case['ratio_min']:.3f}-{case['ratio_max']:.3f})", flush=True)
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from bench_engine import write_results
    write_results("compare.json", report)
    return 0


if __name__ == "__main__":
    sys.exit(main())

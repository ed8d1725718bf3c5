"""Peer benchmark (`make bench-peer`): the colliding elastic rings of Gray, Monaghan & Swift (2001)
run by sphsand and by PySPH 1.0b2 (its example `pysph/examples/solid_mech/rings.py`) in the same
run, on 1 and 2 threads. Writes results/bench/bench_peer.json and prints a table.

Identical work, as PySPH's example sets it up: two rings (inner radius 3 cm, outer 4 cm, centres
8.2 cm apart) on a square lattice of dx = 0.5 mm approaching each other at 0.059 c_s each
(c_s = sqrt(E / (3 (1 - 2 nu) rho))), E = 1e7 Pa, nu = 0.3975, rho = 1; cubic spline, h = 1.5 dx,
fixed dt = 1e-8 s, Gray-Monaghan artificial stress (eps = 0.3, n = 4), Monaghan viscosity
(alpha = beta = 1). sphsand's schema admits densities of 100 kg/m^3 and more, so it runs the
same problem scaled to rho = 1000 and E = 1e10 (stress / rho, wave speeds, velocities and the
time step are unchanged: the same discrete problem). Differences that remain, reported, not
hidden: PySPH integrates with a predictor-corrector (EPEC, two force evaluations per step) and
adds XSPH (eps = 0.5); sphsand uses its leapfrog (one evaluation per step) and its own wall-free
scheme (no XSPH). The comparison is of what each code does per simulated step.

Timing: each code runs the same scene for two step counts; the throughput is the particle-steps
of the difference over the difference of the times, so start-up and first-step costs cancel
(sphsand: wall time of the stepping loop; PySPH: its own "Run took", which excludes its set-up
and code generation). The two codes alternate in rounds (sphsand, PySPH, sphsand, ...; 5 by
default), each round gives one ratio, and the ratio's median and range are printed: a shared
machine's speed drifts, and identical runs have differed by up to 19 %.

    python benchmarks/bench_peer.py [--pysph .venv-pysph/bin/python] [--steps 200 1200] [--rounds 5]
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
E, NU, RHO = 1.0e7, 0.3975, 1.0
SCALE = 1000.0  # sphsand runs rho = 1000, E = 1e10: the same problem
DX, HDX, R_IN, R_OUT, GAP, DT = 0.0005, 1.5, 0.03, 0.04, 0.041, 1.0e-8


def sound_speed() -> float:
    return float(np.sqrt(E / (3.0 * (1.0 - 2.0 * NU) * RHO)))


def rings_scene() -> dict:
    u = 0.059 * sound_speed()
    ring = {"centre": [0.0, 0.0], "radius": R_OUT, "inner_radius": R_IN}
    return {
        "name": "rings_gray2001", "spacing": DX, "gravity": [0.0, 0.0],
        "material": {"model": "linear_elastic", "density": RHO * SCALE,
                     "parameters": {"youngs_modulus": E * SCALE, "poisson_ratio": NU}},
        "bodies": [{"disc": ring, "velocity": [u, 0.0]},
                   {"disc": {**ring, "centre": [2 * GAP, 0.0]}, "velocity": [-u, 0.0]}],
        "numerics": {"kernel": "cubic_spline", "h_over_dx": HDX, "time_step": DT,
                     "artificial_stress": True, "artificial_stress_epsilon": 0.3,
                     "artificial_stress_exponent": 4.0, "viscosity_alpha": 1.0, "viscosity_beta": 1.0,
                     "gradient_correction": False},
    }


def time_sphsand(threads: int, steps: tuple[int, int], repeats: int) -> dict:
    from sphsand import Simulation, _core

    _core.set_num_threads(threads)
    rates = []
    for _ in range(repeats):
        walls = []
        for n in steps:
            sim = Simulation(rings_scene())
            t0 = time.perf_counter()
            for _ in range(n):
                sim.step()
            walls.append(time.perf_counter() - t0)
        rates.append(sim.n_material * (steps[1] - steps[0]) / (walls[1] - walls[0]))
    return {"code": "sphsand", "threads": threads, "particles": int(sim.n_material),
            "particle_steps_per_s_median": statistics.median(rates), "all": rates}


def pysph_rings_script(python: str, workdir: Path) -> Path:
    """PySPH's own example file, copied beside the run with its NumPy-2 print fixed."""
    src = subprocess.run([python, "-c", "import pysph.examples.solid_mech.rings as m; print(m.__file__)"],
                         capture_output=True, text=True, check=True).stdout.strip()
    text = Path(src).read_text()
    # NumPy 2: '%d' % x.size works, but pa.G / pa.E / pa.nu are 1-element arrays that '%g' rejects
    text = re.sub(r"% \(pa\.G, pa\.E, pa\.nu\)\)", "% (pa.G[0], pa.E[0], pa.nu[0]))", text)
    out = workdir / "rings.py"
    out.write_text(text)
    return out


def time_pysph(python: str, threads: int, steps: tuple[int, int], repeats: int) -> dict:
    rates, count = [], None
    with tempfile.TemporaryDirectory() as tmp:
        script = pysph_rings_script(python, Path(tmp))
        env = {**os.environ, "OMP_NUM_THREADS": str(threads)}

        def run(n: int) -> float:
            """PySPH's own 'Run took' (the solver loop; set-up and compilation excluded)."""
            nonlocal count
            cmd = [python, str(script), "--openmp", "--max-steps", str(n), "--disable-output",
                   "-d", str(Path(tmp) / f"out{n}")]
            r = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=tmp)
            text = r.stdout + r.stderr
            took = re.search(r"Run took: ([0-9.eE+-]+) secs", text)
            if r.returncode != 0 or took is None:
                raise RuntimeError(f"PySPH failed ({' '.join(cmd)}):\n{text[-3000:]}")
            m = re.search(r"with (\d+) particles", text)
            if m:
                count = int(m.group(1))
            return float(took.group(1))

        run(steps[0])  # compiles the generated code once (cached in ~/.pysph)
        for _ in range(repeats):
            w0, w1 = run(steps[0]), run(steps[1])
            rates.append((count or 0) * (steps[1] - steps[0]) / (w1 - w0))
    return {"code": "PySPH 1.0b2", "threads": threads, "particles": count,
            "particle_steps_per_s_median": statistics.median(rates), "all": rates}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pysph", default=str(ROOT / ".venv-pysph/bin/python"), help="python of the PySPH venv")
    ap.add_argument("--steps", type=int, nargs=2, default=(200, 1200))
    ap.add_argument("--rounds", type=int, default=5,
                    help="interleaved rounds (sphsand, PySPH, sphsand, ...), each one measurement of each code")
    args = ap.parse_args(argv)
    if args.rounds < 1:
        ap.error(f"--rounds {args.rounds}: allowed >= 1")
    steps = tuple(args.steps)
    # Absolute, because PySPH runs in a temporary directory; not resolved, because the venv's
    # python is a symlink to the base interpreter and must keep its venv path.
    pysph_python = os.path.abspath(args.pysph)
    results = []
    for threads in (1, 2):
        # a machine's speed drifts (identical runs differed by up to 19 %): the two codes
        # alternate, round by round, and each round gives one ratio
        ours, peer = [], []
        for k in range(args.rounds):
            ours.append(time_sphsand(threads, steps, 1))
            peer.append(time_pysph(pysph_python, threads, steps, 1))
            print(f"  threads={threads}, round {k + 1}: sphsand {ours[-1]['particle_steps_per_s_median'] / 1e6:.3f}, "
                  f"PySPH {peer[-1]['particle_steps_per_s_median'] / 1e6:.3f} M particle-steps/s", flush=True)
        ratios = [o["particle_steps_per_s_median"] / p["particle_steps_per_s_median"] for o, p in zip(ours, peer)]
        med = {name: statistics.median(r["particle_steps_per_s_median"] for r in rows)
               for name, rows in (("sphsand", ours), ("pysph", peer))}
        print(f"threads={threads}: sphsand {med['sphsand'] / 1e6:.3f} M particle-steps/s (N={ours[0]['particles']}), "
              f"PySPH {med['pysph'] / 1e6:.3f} M (N={peer[0]['particles']}): ratio {statistics.median(ratios):.1f} "
              f"(rounds {min(ratios):.1f}-{max(ratios):.1f})", flush=True)
        results.append({"threads": threads, "sphsand_median": med["sphsand"], "pysph_median": med["pysph"],
                        "sphsand_rounds": [o["particle_steps_per_s_median"] for o in ours],
                        "pysph_rounds": [p["particle_steps_per_s_median"] for p in peer],
                        "ratios": ratios, "ratio_sphsand_over_pysph": statistics.median(ratios),
                        "ratio_min": min(ratios), "ratio_max": max(ratios)})
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from bench_engine import write_results

    write_results("bench_peer.json", {"steps": steps, "rounds": args.rounds, "scene": rings_scene(),
                                      "results": results})
    return 0


if __name__ == "__main__":
    sys.exit(main())

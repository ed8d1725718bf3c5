"""The state hash that shows a refactor or an optimisation to be bitwise neutral.

Runs the bench's 2D SIMSAND column (a = 2, e0 = 0.95, about 2,500 particles; gate removed,
collapsing) for a number of steps on each thread count asked for, and prints the SHA-256 of the
engine's particle arrays (positions, velocities, stresses, densities, the model's state entries,
wave speeds, in storage order) and of the energy ledger. Run it before and after a change: the same hashes
mean the same bits; different hashes on 1 and 2 threads mean a loop whose result depends on the
thread count.

    python benchmarks/state_hash.py [--steps 300] [--particles 2500] [--threads 1 2]
"""

from __future__ import annotations

import argparse
import hashlib
import sys

import numpy as np

from sphsand import Simulation, _core

sys.path.insert(0, __file__.rsplit("/", 1)[0])
from bench_engine import column_scene  # noqa: E402

FIELDS = ("position", "velocity", "stress", "density", "state", "wave_speed")


def state_hash(particles: int, steps: int, threads: int) -> str:
    _core.set_num_threads(threads)
    sim = Simulation(column_scene("simsand", particles))
    for _ in range(steps):
        sim.step()
    h = hashlib.sha256()
    for name in FIELDS:
        values = np.asarray(getattr(sim.engine, name))
        if name == "state":  # the model's entries only: the hash does not depend on kMaxState
            assert not values[:, len(sim.state_names):].any(), "a state column the model does not name is set"
            values = values[:, : len(sim.state_names)]
        h.update(np.ascontiguousarray(values).tobytes())
    h.update(repr(sorted(sim.ledger().items())).encode())
    return h.hexdigest()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--particles", type=int, default=2_500)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args(argv)
    hashes = {t: state_hash(args.particles, args.steps, t) for t in args.threads}
    for t, h in hashes.items():
        print(f"engine {getattr(_core, 'engine_identity', _core.git_revision)}, {args.particles} particles, {args.steps} steps, {t} thread(s): {h}")
    same = len(set(hashes.values())) == 1
    print("the same on every thread count" if same else "DIFFERENT between thread counts")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

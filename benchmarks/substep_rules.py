"""Sub-step rules for SIMSAND at the strain increments of a collapse: how many Newton solves a
point each rule takes, and its error.

The points are those of benchmarks/substep_accuracy.py (a column at the given cfl; at a few
times every material point's stress, state and strain increment), the reference the same
increment at `max_substep_strain` = 1e-6, the error the stress difference over max(|sigma_ii|,
200 Pa). Each point's increment is integrated again, by the model alone, under three kinds of
rule for its number n of equal sub-steps:

- fixed strain bounds (today's rule, `max_substep_strain`, 1e-4 by default): n = ceil(largest
  component / bound);
- an a priori stress rule that costs nothing: n = ceil(2 K |deps|_max / (tol |sigma|)), the
  elastic stress change the increment would make (K at the start, as the return has it) over
  the stress level;
- an a posteriori rule: one solve of the whole increment, then, where its stress change
  |dsigma| / |sigma| exceeds tol, n = ceil(that ratio / tol) sub-steps from the start again
  (the first solve counted as spent).

"Solves a point" is the mean n (plus the spent solve); a solve's cost in strength evaluations
is not counted here (benchmarks/count_returns.py counts those in a run). Nothing here changes
the engine: it tells which rule would be worth building.

    python benchmarks/substep_rules.py [--aspect-ratio 1.5] [--spacing 0.0025] [--cfl 0.8]
        [--times 0.3 0.6 1.0 1.5] [--tolerances 0.1 0.2 0.4]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from substep_accuracy import FLOOR, add_sample_arguments, samples  # noqa: E402

from sphsand import _core, element  # noqa: E402
from sphsand._core import testing  # noqa: E402

REFERENCE = 1e-6
ONE_SOLVE = 1e-1  # the schema's largest bound: one sub-step at these increments
FIXED = (1e-4, 2e-4, 4e-4)


def substepped(model, stress, increment, state, n):
    """Each point's increment in n[i] equal sub-steps (one model call per sub-step)."""
    stress, state = stress.copy(), state.copy()
    for k in range(1, int(n.max()) + 1):
        rows = np.flatnonzero(n >= k)
        stress[rows], state[rows] = model.update_many(stress[rows], increment[rows] / n[rows, None], state[rows])
    return stress


def relative_error(result, reference):
    return np.linalg.norm(result - reference, axis=1) / np.maximum(np.linalg.norm(reference[:, :3], axis=1), FLOOR)


def bulk_modulus(model, stress, state):
    """SIMSAND's K at the start of each point's increment (Pa), as the model evaluates it."""
    return np.array([testing.simsand_evaluate(model, -s, st[0], st[1])["bulk"] for s, st in zip(stress, state)])


def rules(stress, increment, state, models, tolerances):
    """(name, solves of each point, result of each point) of every rule."""
    largest = np.abs(increment).max(axis=1)
    level = np.maximum(np.linalg.norm(stress[:, :3], axis=1), FLOOR)
    out = []
    for bound in FIXED:
        result, _ = models[bound].update_many(stress, increment, state)
        out.append((f"fixed strain bound {bound:g}", np.maximum(1, np.ceil(largest / bound)), result))
    bulk = bulk_modulus(models[ONE_SOLVE], stress, state)
    for tol in tolerances:
        n = np.maximum(1, np.ceil(2 * bulk * largest / (tol * level)))
        out.append((f"a priori 2K|deps|/|sigma| {tol:g}", n,
                    substepped(models[ONE_SOLVE], stress, increment, state, n)))
    first, _ = models[ONE_SOLVE].update_many(stress, increment, state)
    change = np.linalg.norm(first - stress, axis=1) / level
    for tol in tolerances:
        n = np.maximum(1, np.ceil(change / tol))
        out.append((f"one solve, then |dsigma|/|sigma| {tol:g}", n + (n > 1),
                    substepped(models[ONE_SOLVE], stress, increment, state, n)))
    return out


def line(name, solves, error):
    return (f"| {name} | {solves:.2f} | {np.median(error):.1e} | {np.percentile(error, 90):.1e} | "
            f"{np.percentile(error, 99):.1e} | {error.max():.1e} |")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_sample_arguments(ap, spacing=0.0025)
    ap.add_argument("--tolerances", type=float, nargs="+", default=[0.1, 0.2, 0.4])
    args = ap.parse_args(argv)
    _core.set_num_threads(1)
    models = {b: element.model("toyoura", e0=args.e0, parameters={"max_substep_strain": b})
              for b in (REFERENCE, ONE_SOLVE, *FIXED)}
    header = "| rule | solves a point | error, median | 90 % | 99 % | largest |\n|---|---|---|---|---|---|"
    print(f"a = {args.aspect_ratio:g}, {args.spacing * 1e3:g} mm, cfl {args.cfl:g}, e0 = {args.e0:g}; errors "
          f"against max_substep_strain = {REFERENCE:g} over max(|sigma_ii|, {FLOOR:g} Pa)")
    pooled: dict[str, tuple[list, list]] = {}
    for t, stress, state, increment in samples(args.aspect_ratio, args.spacing, args.cfl, args.e0, args.times):
        reference, _ = models[REFERENCE].update_many(stress, increment, state)
        print(f"\nt = {t:g} tc, {len(increment)} points\n\n{header}")
        for name, solves, result in rules(stress, increment, state, models, args.tolerances):
            error = relative_error(result, reference)
            print(line(name, solves.mean(), error))
            pooled.setdefault(name, ([], []))
            pooled[name][0].append(solves)
            pooled[name][1].append(error)
    print(f"\nall times\n\n{header}")
    for name, (solves, errors) in pooled.items():
        print(line(name, np.concatenate(solves).mean(), np.concatenate(errors)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

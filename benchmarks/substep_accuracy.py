"""What SIMSAND's fixed sub-step bound buys at the strain increments of a collapse, and what an
error-controlled rule could save at most.

A column (the template's, fixed base, e0 = 0.95) runs at the given cfl; at a few times of the
collapse every material point's stress, state and strain increment (the symmetric velocity
gradient times the step) are taken, and each point's increment is integrated again from that
state by the model alone with sub-step bounds from `max_substep_strain` = 1e-6 (the reference)
to a single step. Printed per time: how many points the default bound (1e-4) sub-steps, the
error of each bound against the reference (the stress difference over max(|sigma_ii|, 200 Pa):
median, 95th percentile, largest), and how often a bound's return ends at the apex where the
reference's does (and not where it does not); then the sub-steps a point takes at 1e-4 and the
fewest an oracle would take (per point the loosest bound whose error is within the larger of the
default's error and --tolerance): a bound no error-controlled rule can beat, since a real rule
pays for its error estimate with extra returns.

    python benchmarks/substep_accuracy.py [--aspect-ratio 1.5] [--spacing 0.005] [--cfl 0.8]
        [--times 0.3 0.6 1.0 1.5] [--tolerance 1e-3]
"""

from __future__ import annotations

import argparse

import numpy as np

from sphsand import Simulation, _core, element
from sphsand.record import characteristic_time

BOUNDS = (1e-5, 1e-4, 2e-4, 4e-4, 8e-4, 1.6e-3, 3.2e-3, 1e-1)  # 1e-1: the schema's largest, one step here
REFERENCE = 1e-6
DEFAULT = 1e-4
FLOOR = 200.0  # Pa: the error's scale at the free surface, where the stress goes to zero


def samples(a: float, dx: float, cfl: float, e0: float, times: list[float]):
    """(t / tc, stress, state, strain increment) of every material point at each time."""
    scene = {"scene": "column", "spacing": dx, "column": {"aspect_ratio": a}, "numerics": {"cfl": cfl},
             "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": e0}}}
    sim = Simulation(scene)
    if np.asarray(sim.engine.velocity_gradient()).shape[1] != 4:
        raise SystemExit("a 2D column is expected")
    tc = characteristic_time(sim.scene)
    out = []
    for t in times:
        sim.advance(t * tc)
        n = sim.n_material
        grad = np.asarray(sim.engine.velocity_gradient())[:n]  # rows (L_xx, L_xy, L_yx, L_yy)
        dt = sim.engine.dt
        increment = np.zeros((n, 6))  # Voigt (xx, yy, zz, xy, yz, zx), tensor shear, plane strain
        increment[:, 0], increment[:, 1] = grad[:, 0] * dt, grad[:, 3] * dt
        increment[:, 3] = 0.5 * (grad[:, 1] + grad[:, 2]) * dt
        out.append((t, np.asarray(sim.engine.stress)[:n].copy(), np.asarray(sim.engine.state)[:n].copy(), increment))
    return out


def add_sample_arguments(ap: argparse.ArgumentParser, spacing: float) -> None:
    """The options of samples(): the column, its cfl and e0, and the times (also substep_rules.py)."""
    ap.add_argument("--aspect-ratio", type=float, default=1.5)
    ap.add_argument("--spacing", type=float, default=spacing)
    ap.add_argument("--cfl", type=float, default=0.8)
    ap.add_argument("--e0", type=float, default=0.95)
    ap.add_argument("--times", type=float, nargs="+", default=[0.3, 0.6, 1.0, 1.5], help="in t / tc")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_sample_arguments(ap, spacing=0.005)
    ap.add_argument("--tolerance", type=float, default=1e-3)
    args = ap.parse_args(argv)
    _core.set_num_threads(1)
    models = {b: element.model("toyoura", e0=args.e0, parameters={"max_substep_strain": b})
              for b in (REFERENCE, *BOUNDS)}
    print(f"a = {args.aspect_ratio:g}, {args.spacing * 1e3:g} mm, cfl {args.cfl:g}, e0 = {args.e0:g}; "
          f"errors against max_substep_strain = {REFERENCE:g}")
    now_total = oracle_total = points = 0
    for t, stress, state, increment in samples(args.aspect_ratio, args.spacing, args.cfl, args.e0, args.times):
        largest = np.abs(increment).max(axis=1)
        reference, _ = models[REFERENCE].update_many(stress, increment, state)
        scale = np.maximum(np.linalg.norm(reference[:, :3], axis=1), FLOOR)
        at_apex = np.all(reference == 0, axis=1)
        sub_stepped = largest > DEFAULT
        errors = {}
        for b in BOUNDS:
            result, _ = models[b].update_many(stress, increment, state)
            errors[b] = (np.linalg.norm(result - reference, axis=1) / scale, np.all(result == 0, axis=1))
        print(f"\nt = {t:g} tc: {sub_stepped.sum()} of {len(largest)} points sub-stepped at {DEFAULT:g} "
              f"(largest component {largest.max():.2g}); the reference at the apex for "
              f"{at_apex[sub_stepped].mean():.0%} of them")
        for b in BOUNDS:
            err, apex = errors[b][0][sub_stepped], errors[b][1][sub_stepped]
            print(f"  bound {b:<7g} error median {np.median(err):.1e}, 95 % {np.percentile(err, 95):.1e}, "
                  f"largest {err.max():.1e}; the apex as the reference's {np.mean(apex == at_apex[sub_stepped]):.3f}")
        now = np.maximum(1, np.ceil(largest / DEFAULT))
        allowed = np.maximum(errors[DEFAULT][0], args.tolerance)
        oracle = now.copy()
        for b in BOUNDS[2:]:
            oracle = np.where(errors[b][0] <= allowed, np.minimum(oracle, np.maximum(1, np.ceil(largest / b))), oracle)
        print(f"  sub-steps a point: {now.mean():.2f} at {DEFAULT:g}, at least {oracle.mean():.2f} for an oracle "
              f"within max(the default's error, {args.tolerance:g})")
        now_total, oracle_total, points = now_total + now.sum(), oracle_total + oracle.sum(), points + len(largest)
    print(f"\nall times: {now_total / points:.2f} sub-steps a point at {DEFAULT:g}, "
          f"an oracle {oracle_total / points:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

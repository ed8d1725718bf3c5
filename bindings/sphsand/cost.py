"""The cost model of a column or channel run: how many steps it takes to rest and how many
seconds of one core they cost. It orders a study's jobs (longest first), sizes their cluster
runtime, and gives `sphsand check` and `sphsand status` their estimates.

Steps: fitted to the paper grid at 2 mm (sphsand 0.1.0, 24 columns): the steps to rest grow as
a^0.64 (40,000 at a = 0.5 to 255,000 at a = 9 at cfl 0.2), with di/dx and as sqrt(di), and as
1/cfl. The runout-convergence runs (cfl 0.8, 10 to 2 mm) took 0.82 to 1.15 times the estimated steps.

Seconds: startup + steps x (per-step overhead + particles x cost of a particle-step), fitted to
the quick grid (12.5 mm, cfl 0.2, one thread, 2-core Intel Xeon VM): 1.8 us a particle-step and
0.06 ms a step; a step at cfl 0.8 costs 1.55 times one at cfl 0.2 (the stress update's longer
returns, docs/performance.md). Measured runs took 0.6 to 1.7 times the estimate
(docs/performance.md, The cost model): machines of one kind differ by up to 1.7x, and a job
sharing its core with another takes longer still.
"""

from __future__ import annotations

import math

from . import templates

STEPS_AT_A1 = 62_000  #: steps to rest of an a = 1 column at di/dx = 50 and cfl = 0.2
SECONDS_PER_PARTICLE_STEP = 1.8e-6  #: one core, cfl 0.2
SECONDS_PER_STEP = 0.06e-3  #: the per-step overhead of a small run
STARTUP_SECONDS = 2.0  #: Python, the study's check and the scene's build, per job
STEP_COST_AT_CFL_08 = 1.55  #: a step at cfl 0.8 over one at cfl 0.2 (linear in between)
#: a 3D particle-step costs about six 2D ones (four times the neighbours, dummy layers on four
#: sides of the slab): benchmarks/cost_3d.py, a = 1.5 at 10 mm, CPU time on one thread, three
#: interleaved rounds: 5.6 (4.4-8.1) times the 2D column's, with side walls 5.8
PARTICLE_STEP_COST_3D = 6.0
#: measured wall time over the estimate on this model's machine (min, max): the quick grid and
#: the runout-convergence runs (docs/performance.md)
MEASURED_OVER_ESTIMATE = (0.6, 1.7)
#: what a cluster job asks for over the estimate
SAFETY_FACTOR = 3.0


def _step_cost(cfl: float) -> float:
    """A step's cost at `cfl` over one at cfl 0.2 (1 at or below 0.2, linear to 1.55 at 0.8)."""
    return 1.0 + max(0.0, cfl - 0.2) / 0.6 * (STEP_COST_AT_CFL_08 - 1.0)


def estimate(scene: dict, cfl: float, aspect: float | None = None) -> dict:
    """{particles, steps, core_seconds} of a template scene (a mapping as a study's grid point
    gives it, `scene` = column or channel); `cfl` the scene's factor (its default filled)."""
    dx = float(scene.get("spacing", 0.005))
    dimension = int(scene.get("dimension", 2))
    template = templates.get(scene.get("scene", templates.column.NAME))
    particles, base, aspect = template.cost_shape(scene.get(template.NAME, {}), dx, aspect)
    cost_particles = particles
    if dimension == 3:
        across = float(scene.get(template.NAME, {}).get("slab_thickness", 0.05)) / dx
        particles *= across
        cost_particles = particles * PARTICLE_STEP_COST_3D
    steps = STEPS_AT_A1 * aspect ** 0.64 * (base / dx) / 50.0 * (0.2 / cfl) * math.sqrt(base / 0.1)
    seconds = STARTUP_SECONDS + steps * _step_cost(cfl) * (SECONDS_PER_STEP + cost_particles * SECONDS_PER_PARTICLE_STEP)
    return {"particles": int(round(particles)), "steps": int(round(steps)), "core_seconds": seconds}


def wall_seconds(core_seconds: float, threads: int) -> float:
    """The wall time of a run of `core_seconds` on `threads` threads (a second thread gives about
    1.6-1.65x, docs/performance.md: t^0.9 as a rule)."""
    return core_seconds / max(1, threads) ** 0.9


def runtime_minutes(core_seconds: float, threads: int) -> int:
    """What a cluster job asks for: SAFETY_FACTOR times the wall estimate, at least 10 minutes."""
    return max(10, math.ceil(SAFETY_FACTOR * wall_seconds(core_seconds, threads) / 60.0))

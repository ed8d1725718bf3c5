"""What a study's jobs cost and in which order they run: the estimated core and wall seconds of
a grid point (sphsand.cost), the run time a cluster job asks for, and the scheduler's priorities."""

from __future__ import annotations

from .. import cost
from ..config import fill_defaults
from .spec import ensemble_size, grid_points, grid_scene, ladder, ladder_variant, members


def estimated_core_seconds(study: dict, a: float, e0: float, variant: str | None = None) -> float:
    """The estimated core-seconds of one grid point (sphsand.cost)."""
    scene = grid_scene(study, a, e0, variant)
    cfl = float(scene.get("numerics", {}).get("cfl", fill_defaults({})["numerics"]["cfl"]))
    return cost.estimate(scene, cfl, a)["core_seconds"]


def estimated_wall_seconds(study: dict, a: float, e0: float, variant: str | None = None) -> float:
    """The estimated wall seconds of one grid point's job on the study's threads (sphsand.cost)."""
    return cost.wall_seconds(estimated_core_seconds(study, a, e0, variant), int(study.get("threads", 1)))


def runtime_minutes(study: dict, a: float, e0: float, variant: str | None = None) -> int:
    """What a grid point's job asks of a cluster: the study's `runtime`, or the cost model's
    (sphsand.cost.runtime_minutes: three times the estimate on the study's threads, at least 10)."""
    if "runtime" in study:
        return int(study["runtime"])
    return cost.runtime_minutes(estimated_core_seconds(study, a, e0, variant), int(study.get("threads", 1)))


def job_priorities(study: dict) -> dict:
    """{label: priority} for the workflow's scheduler (higher first): in an ensemble member 0 of
    every point first, then member 1 and so on; within a member, on a ladder the coarse rungs
    first, so that a partial result is useful early; within a rung (and without a ladder) the
    longest runs first, so that the cores finish together."""
    points = grid_points(study)
    cost = {label: estimated_core_seconds(study, *point) for label, point in points.items()}
    order = sorted(points, key=lambda label: -cost[label])
    n_rungs, n_members = max(1, len(ladder(study))), ensemble_size(study)
    rung_rank = {ladder_variant(dx): k for k, dx in enumerate(ladder(study))}
    # member by member, within a member rung by rung: the earlier the higher the tier
    tier = {name: (n_members - 1 - (k or 0)) * n_rungs + (n_rungs - 1 - rung_rank.get(rung, 0))
            for rung, k, name in members(study)} if "resolution" in study else {}
    n = len(order)
    return {label: tier.get(points[label][2], 0) * n + (n - order.index(label)) for label in points}

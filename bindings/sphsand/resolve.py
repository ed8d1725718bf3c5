"""A scene's way to the engine, stage by stage (resolve): the scene as written and checked
(sphsand.config, sphsand.checks), its material (sphsand.materials), a template's expansion
(sphsand.scenes, sphsand.templates), every default (sphsand.config), the lattice, walls and
domain (here), the initial stress and probe (sphsand.scene_extras); then the resolved config
(JSON-serialisable, kept in every run record) and the typed engine description (with particle
arrays).
"""

from __future__ import annotations

import copy
import logging
import math
from dataclasses import dataclass, field

import numpy as np

from . import _core, checks, config, materials, scene_extras, scenes
from .checks import BUILT
from .config import ConfigError

log = logging.getLogger("sphsand")


@dataclass
class ResolvedScene:
    config: dict                 #: resolved scene, JSON-serialisable
    engine: dict                 #: handed to _core.SimulationND
    dimension: int
    extras: dict = field(default_factory=dict)  #: template data (column geometry, gate, probes)
    derived: dict = field(default_factory=dict)  #: resolved walls, particle count, h


def _check_output_times(config: dict) -> None:
    t_end = config["run"]["t_end"]
    late = [t for t in config["output"]["snapshots"] if t > t_end]
    if late:
        raise ConfigError(f"scene: output.snapshots = {late} lie after run.t_end = {t_end:g} s, so they would "
                          "never be written; allowed: snapshot times in [0, run.t_end]")


def _lattice(lower, upper, dx, where: str, max_particles: int | None = None, warn_partial: bool = True) -> np.ndarray:
    """The lattice points (k + 1/2) dx from `lower`, a whole number of rows along each axis (the
    nearest to the box's side; a side that is not a whole number of spacings is filled to it,
    with a warning: a template refuses such a spacing, sphsand.templates.layout)."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    counts = np.rint((upper - lower) / dx).astype(int)
    if np.any(upper <= lower):
        raise ConfigError(f"scene: {where}: upper {upper.tolist()} must exceed lower {lower.tolist()} in every direction")
    if np.any(counts < 1):
        raise ConfigError(
            f"scene: spacing = {dx} is larger than {where} (size {(upper - lower).tolist()}); "
            "allowed: spacing <= the smallest body size"
        )
    n = int(np.prod(counts.astype(float)))
    if max_particles is not None and n > max_particles:
        raise ConfigError(
            f"scene: spacing = {dx} gives {n:,} particles in {where}, more than numerics.max_particles = "
            f"{max_particles:,} (memory: about 1.5 kB per particle in 2D, 6 kB in 3D); allowed: a coarser "
            "spacing, or raise numerics.max_particles"
        )
    partial = np.abs((upper - lower) / dx - counts) > 1e-3
    if np.any(partial) and warn_partial:
        log.warning("scene: %s: its sides %s are %s spacings: the lattice fills %s m (whole rows)", where,
                    (upper - lower).tolist(), ((upper - lower) / dx).round(3).tolist(), (counts * dx).tolist())
    axes = [lower[d] + (np.arange(counts[d]) + 0.5) * dx for d in range(len(lower))]
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grid], axis=1)


def _vector(value, dim: int, key: str) -> list:
    if len(value) != dim:
        raise ConfigError(f"scene: {key} = {list(value)} must have {dim} components (dimension = {dim})")
    return [float(v) for v in value]


def _walls(config: dict, dim: int) -> list[dict]:
    out = []
    names = set()
    for k, w in enumerate(config.get("walls", [])):
        key = f"walls[{k}]"
        if w["name"] in names:
            raise ConfigError(f"scene: {key}.name = {w['name']!r} is used twice; allowed: unique names")
        names.add(w["name"])
        n = np.array(_vector(w["normal"], dim, key + ".normal"))
        if np.linalg.norm(n) == 0:
            raise ConfigError(f"scene: {key}.normal = {n.tolist()} is zero; allowed: a non-zero vector")
        n = n / np.linalg.norm(n)
        c0 = np.array(_vector(w["span"][0], dim, key + ".span[0]"))
        c1 = np.array(_vector(w["span"][1], dim, key + ".span[1]"))
        if abs(np.dot(c1 - c0, n)) > 1e-9 * max(1.0, np.linalg.norm(c1 - c0)):
            raise ConfigError(f"scene: {key}.span corners are not on one plane normal to {n.tolist()}")
        t = np.asarray(_core.wall_tangents(n)).reshape(dim, dim - 1)
        proj = (c1 - c0) @ t
        velocity = _vector(w.get("velocity", [0.0] * dim), dim, key + ".velocity")
        if w["motion_end"] is not None and w["motion_end"] < w["motion_start"]:
            raise ConfigError(
                f"scene: {key}.motion_end = {w['motion_end']} is before motion_start = {w['motion_start']}"
            )
        out.append({
            "name": w["name"], "point": c0.tolist(), "normal": n.tolist(),
            "lower": np.minimum(0.0, proj).tolist(), "upper": np.maximum(0.0, proj).tolist(),
            "condition": w["condition"], "friction": float(w["friction"]), "velocity": velocity,
            "motion_start": float(w["motion_start"]), "motion_end": w["motion_end"],
            "removal_time": w["removal_time"], "layers": int(w["layers"]), "role": w["role"],
            "span": [c0.tolist(), c1.tolist()],
        })
    return out


def _inside(point, lower, upper, tol) -> bool:
    p = np.asarray(point)
    return bool(np.all(p >= np.asarray(lower) - tol) and np.all(p <= np.asarray(upper) + tol))


def _bodies(config: dict, dim: int, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """The material particles of the bodies, on the lattice of the spacing: positions, velocities."""
    limit = int(config["numerics"]["max_particles"])
    blocks, velocities = [], []
    for k, body in enumerate(config["bodies"]):
        if "disc" in body:
            if dim != 2:
                raise ConfigError(f"scene: bodies[{k}].disc is only allowed in 2D; allowed in 3D: box")
            c = np.array(_vector(body["disc"]["centre"], dim, f"bodies[{k}].disc.centre"))
            r = float(body["disc"]["radius"])
            lo, hi = (c - r).tolist(), (c + r).tolist()
            x = _lattice(lo, hi, dx, f"bodies[{k}].disc", limit, warn_partial=False)  # the disc is cut from it
            r_in = float(body["disc"].get("inner_radius", 0.0))
            if r_in >= r:
                raise ConfigError(f"scene: bodies[{k}].disc.inner_radius = {r_in} must be below radius = {r}")
            d2 = np.sum((x - c) ** 2, axis=1)
            x = x[(d2 <= r * r) & (d2 >= r_in * r_in)]
        else:
            lo = _vector(body["box"]["lower"], dim, f"bodies[{k}].box.lower")
            hi = _vector(body["box"]["upper"], dim, f"bodies[{k}].box.upper")
            x = _lattice(lo, hi, dx, f"bodies[{k}].box", limit)
        v = np.zeros_like(x)
        if "velocity" in body:
            v += np.array(_vector(body["velocity"], dim, f"bodies[{k}].velocity"))
        if "angular_velocity" in body:
            if dim != 2:
                raise ConfigError(f"scene: bodies[{k}].angular_velocity is only allowed in 2D")
            c = 0.5 * (np.array(lo) + np.array(hi))
            w = float(body["angular_velocity"])
            v[:, 0] += -w * (x[:, 1] - c[1])
            v[:, 1] += w * (x[:, 0] - c[0])
        blocks.append(x)
        velocities.append(v)
    if sum(len(b) for b in blocks) > limit:
        raise ConfigError(f"scene: the bodies hold {sum(len(b) for b in blocks):,} particles, more than "
                          f"numerics.max_particles = {limit:,}; allowed: a coarser spacing, or raise numerics.max_particles")
    return np.ascontiguousarray(np.concatenate(blocks)), np.ascontiguousarray(np.concatenate(velocities))


def _domain(config: dict, positions: np.ndarray, walls: list, dim: int) -> tuple[list, list]:
    """The domain (given, or the bodies' and walls' bounding box padded by its size), checked
    to hold the bodies and the walls."""
    if "domain" in config:
        lower = _vector(config["domain"]["lower"], dim, "domain.lower")
        upper = _vector(config["domain"]["upper"], dim, "domain.upper")
        if any(u <= l for l, u in zip(lower, upper)):
            raise ConfigError(f"scene: domain.upper {upper} must exceed domain.lower {lower}")
    else:
        pts = [positions.min(0), positions.max(0)] + [np.array(c) for w in walls for c in w["span"]]
        lo_b, hi_b = np.min(pts, axis=0), np.max(pts, axis=0)
        pad = np.max(hi_b - lo_b)
        lower, upper = (lo_b - pad).tolist(), (hi_b + pad).tolist()
    if not (np.all(positions >= np.array(lower)) and np.all(positions <= np.array(upper))):
        raise ConfigError(f"scene: bodies extend outside domain {lower} .. {upper}")
    for k, w in enumerate(walls):
        for c in w["span"]:
            if not _inside(c, lower, upper, 1e-9):
                raise ConfigError(
                    f"scene: walls[{k}] ({w['name']!r}) span corner {c} lies outside the domain "
                    f"{lower} .. {upper}; allowed: walls inside the domain"
                )
    return lower, upper


def _engine_numerics(config: dict) -> dict:
    """The numerics the engine takes (a fixed time step or the adaptive one's controls, the clash
    refused by sphsand.checks), without the Python-side keys."""
    numerics = dict(config["numerics"])
    if numerics.get("time_step") is None:
        numerics.pop("time_step", None)
    for key in ("threads", "max_particles", "order_seed"):  # Python-side only
        numerics.pop(key, None)
    if not math.isfinite(numerics["h_over_dx"] * float(config["spacing"])):
        raise ConfigError("scene: numerics.h_over_dx * spacing is not finite")
    return numerics


def _storage_order(config: dict, n: int) -> np.ndarray | None:
    """numerics.order_seed's permutation of the n material particles (row k of the engine's input
    is lattice particle order[k]), or None for the lattice order. The engine's periodic re-sort by
    cell is stable, so the order within a cell, hence the order of every neighbour sum, stays
    seeded for the whole run: a round-off ensemble member with the same physics."""
    seed = config["numerics"].get("order_seed")
    if seed is None:
        return None
    return np.random.default_rng(int(seed)).permutation(n)


@dataclass
class Discretised:
    """The lattice stage: the material particles in the engine's storage order, the walls and the
    domain, the gravity and the numerics the engine takes."""

    positions: np.ndarray
    velocities: np.ndarray
    storage_order: np.ndarray | None
    walls: list
    domain: tuple[list, list]
    gravity: list
    numerics: dict


def discretise(config: dict) -> Discretised:
    """A complete scene in custom form -> its particles on the lattice of the spacing (seeded
    into a storage order if asked), its walls and domain, checked against each other."""
    for key in ("spacing", "bodies"):
        if key not in config:
            raise ConfigError(f"scene: {key} is missing; a custom scene needs spacing, bodies and (optionally) walls")
    dim, dx = int(config["dimension"]), float(config["spacing"])
    gravity = _vector(config.get("gravity", [0.0] * (dim - 1) + [-9.81]), dim, "gravity")
    positions, velocities = _bodies(config, dim, dx)
    storage_order = _storage_order(config, len(positions))
    if storage_order is not None:  # the engine's input order; the record maps back through it
        positions, velocities = positions[storage_order], velocities[storage_order]
    _check_output_times(config)
    walls = _walls(config, dim)
    domain = _domain(config, positions, walls, dim)
    return Discretised(positions, velocities, storage_order, walls, domain, gravity, _engine_numerics(config))


def resolve(source) -> ResolvedScene:
    """Scene (path, mapping or loaded config) -> ResolvedScene, in stages, each a function of the
    one before (docs/develop.md, *The data flow*): the scene as written and checked against the
    schema, its contradictions refused, its material resolved, a template expanded into the
    bodies, walls, domain, initial stress and probe a custom scene would give, every default
    filled and the schema checked again, the lattice, and what the scene adds to its bodies."""
    written = checks.refuse_contradictions(config.read_scene(source))
    material = materials.resolve_material(written.raw)
    custom = scenes.expand(written, material)
    complete = config.complete(custom, filled=None if written.kind == "custom" else written.kind)
    lattice = discretise(complete)
    extras = scene_extras.build(complete, lattice.positions, material, lattice.gravity)
    return assemble(complete, material, lattice, extras)


def assemble(complete: dict, material: materials.Material, lattice: Discretised, extras: dict) -> ResolvedScene:
    """The engine's typed input and the record's resolved scene from the stages' results."""
    lower, upper = lattice.domain
    dx = float(complete["spacing"])
    engine = {
        "spacing": dx, "density": material.density, "gravity": lattice.gravity,
        "domain": {"lower": lower, "upper": upper},
        "numerics": lattice.numerics,
        "model": {"name": material.name, **material.parameters},
        "positions": lattice.positions, "velocities": lattice.velocities,
        "walls": lattice.walls,
    }
    if "stresses" in extras:
        engine["stresses"] = np.ascontiguousarray(extras.pop("stresses"))
    resolved = copy.deepcopy(complete)
    resolved["domain"] = {"lower": lower, "upper": upper}
    resolved["material"] = {**complete["material"], "density": material.density, "parameters": material.parameters}
    resolved["material"].pop("specific_gravity", None)  # the density it gave is recorded
    resolved["gravity"] = lattice.gravity
    if complete.get("scene", "custom") != "custom":  # the template rebuilds these: the record's scene re-runnable
        for key in BUILT:
            resolved.pop(key, None)
    if lattice.storage_order is not None:
        extras["storage_order"] = lattice.storage_order
    derived = {"domain": {"lower": lower, "upper": upper}, "walls": lattice.walls,
               "n_particles": int(len(lattice.positions)),
               "smoothing_length": lattice.numerics["h_over_dx"] * dx}
    return ResolvedScene(config=resolved, engine=engine, dimension=int(complete["dimension"]), extras=extras,
                         derived=derived)

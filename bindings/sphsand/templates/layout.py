"""What every template builds from its geometry: the body on the lattice, the walls (base, back
wall, the gate or moving wall, the symmetry planes of a 3D slab), the domain, the run in units
of tc, the geostatic stress and the probe (Yin et al. 2018; docs/scenes.md, *Templates*).

Walls (the back wall, the gate, the channel's walls, the paper's rigid plates) carry Coulomb
friction mu = tan(phi_c / 2) (0.28 for Toyoura sand, as in the paper) unless overridden; the
base is the paper's fixed base unless the template's `base` block says otherwise. The walls
reach past the corners, and the domain past the walls, by the dummy layers of the coarsest
spacing a template allows (4 particles across), in metres: the scene a template expands into
does not depend on its spacing (docs/method.md, *Walls*).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..config import ConfigError
from ..materials import Material

# the run a template sets, in units of tc = sqrt(hi / g) (Lube et al. 2005 find rest by about 3 tc)
T_END_TC, OUTPUT_INTERVAL_TC, REST_HOLD_TC = 8.0, 0.05, 0.25
#: dummy layers of the coarsest allowed spacing the walls reach past the corners
MARGIN_LAYERS = 3

#: what every template sets where the schema's default would not do (docs/scenes.md lists it)
DEFAULTS = {
    "run.t_end": f"{T_END_TC:g} tc",
    "run.output_interval": f"{OUTPUT_INTERVAL_TC:g} tc",
    "run.geostatic": "on, with its defaults",
    "run.rest": f"on, hold_time {REST_HOLD_TC:g} tc",
}


@dataclass(frozen=True)
class MovingWall:
    """The wall at x = length that opens the material at the release: removed at once
    (`remove`), lifted at `speed` until it clears the walls' top (`lift`), or moved away along
    the base at `speed`, removed once it has travelled to the base's far end (`slide`: its
    distance counted from the back wall; `slide_from_body`: from the body's face)."""

    name: str
    mode: str
    speed: float = 0.0

    def motion(self, length: float, height: float, margin: float, x_end: float, normal: Callable) -> dict:
        """The wall's keyword arguments (velocity, removal_time) for a material `length` x `height`
        whose walls reach `margin` past it and whose base ends at `x_end`."""
        if self.mode == "remove":
            return {"removal_time": 0.0}
        if self.mode == "lift":
            return {"velocity": normal(0.0, self.speed), "removal_time": (height + margin) / self.speed}
        if self.mode == "slide":
            return {"velocity": normal(self.speed, 0.0), "removal_time": x_end / self.speed}
        if self.mode == "slide_from_body":
            return {"velocity": normal(self.speed, 0.0), "removal_time": (x_end - length) / self.speed}
        raise ValueError(f"moving wall mode {self.mode!r}")


@dataclass
class Layout:
    """A template's geometry: the material's rectangle `length` x `height` (m) from the corner of
    the back wall and the base, the runout room beyond it (in lengths), the base's and the side
    planes' conditions, the walls' friction, di and hi of the normalisation, and the moving wall."""

    length: float
    height: float
    reference_length: float
    initial_height: float
    runout_room: float
    base: dict
    sides: dict
    wall_friction: float
    moving_wall: MovingWall
    thickness: float = 0.0
    #: {side: f(size) -> the template's keys at the values that give that size}, for the errors
    size_keys: dict = field(default_factory=dict)


def wall(name, normal, a, b, friction, role="fixed", condition="coulomb", **kw) -> dict:
    w = {"name": name, "normal": normal, "span": [a, b], "condition": condition, "role": role, **kw}
    if condition == "coulomb":  # a friction is meaningful for a Coulomb wall only
        w["friction"] = friction
    return w  # the schema's defaults come with the scene's (sphsand.config.complete)


def boundary(block: dict, key: str, kind: str, mu_default: float) -> dict:
    """The condition of the template's `key` boundary, `base` (the paper's fixed base by default)
    or `side_walls` (the paper's symmetry planes by default); a friction is meaningful for a
    Coulomb one only, and defaults to the plates' tan(phi_c / 2)."""
    spec = block[key]  # filled by the template stage (sphsand.scenes.expand)
    if "friction" in spec and spec["condition"] != "coulomb":
        raise ConfigError(f"scene: {kind}.{key}.friction = {spec['friction']} contradicts {kind}.{key}.condition = "
                          f"{spec['condition']!r} (no friction law on that boundary); allowed: friction with "
                          "condition 'coulomb'")
    if spec["condition"] == "coulomb":
        spec.setdefault("friction", mu_default)
    block[key] = spec
    return spec


def run_defaults(run: dict, tc: float) -> None:
    """The template's run, where the scene does not give it: t_end, the output interval and the
    rest hold in units of tc, and the geostatic stage (its keys' defaults are the schema's)."""
    run.setdefault("t_end", T_END_TC * tc)
    run.setdefault("output_interval", OUTPUT_INTERVAL_TC * tc)
    run.setdefault("geostatic", {})
    run.setdefault("rest", {"hold_time": REST_HOLD_TC * tc})


def build(config: dict, layout: Layout, kind: str, material: Material, dim: int) -> None:
    """Writes into `config` what the layout makes: bodies, walls, domain, the run's defaults,
    geostatic_stress and probe (the scene as a custom one would write it)."""
    dx = float(config["spacing"])
    length, height, thickness = layout.length, layout.height, layout.thickness
    if length < 4 * dx or height < 4 * dx:
        raise ConfigError(
            f"scene: spacing = {dx} leaves fewer than 4 particles across the {kind} "
            f"({length} x {height} m); allowed: spacing <= {min(length, height) / 4:.4g}"
        )
    _refuse_partial_rows(layout, kind, dx, dim)
    coarsest = min(length, height) / 4.0
    margin = MARGIN_LAYERS * coarsest
    x_end = length * (1.0 + layout.runout_room)
    top = height * 1.5 + margin
    lower2, upper2 = [-margin - coarsest, -margin - coarsest], [x_end + margin, top + 0.5 * height]
    if dim == 2:
        body = {"box": {"lower": [0.0, 0.0], "upper": [length, height]}}
        domain = {"lower": lower2, "upper": upper2}
    else:
        body = {"box": {"lower": [0.0, 0.0, 0.0], "upper": [length, thickness, height]}}
        domain = {"lower": [lower2[0], -margin - coarsest, lower2[1]],
                  "upper": [upper2[0], thickness + margin + coarsest, upper2[1]]}

    def span(x0, z0, x1, z1):
        if dim == 2:
            return [x0, z0], [x1, z1]
        return [x0, -margin, z0], [x1, thickness + margin, z1]

    def normal(nx, nz):
        return [nx, nz] if dim == 2 else [nx, 0.0, nz]

    base, sides, mu_wall = layout.base, layout.sides, layout.wall_friction
    walls = [
        wall("base", normal(0, 1), *span(-margin, 0.0, x_end, 0.0), base.get("friction", 0.0),
             condition=base["condition"]),
        wall("back", normal(1, 0), *span(0.0, 0.0, 0.0, top), mu_wall),
    ]
    walls.append(wall(layout.moving_wall.name, normal(-1, 0), *span(length, 0.0, length, top), mu_wall, role="gate",
                      **layout.moving_wall.motion(length, height, margin, x_end, normal)))
    if dim == 3:
        for plane, y, ny in (("symmetry_front", 0.0, 1.0), ("symmetry_back", thickness, -1.0)):
            walls.append(wall(plane, [0.0, ny, 0.0], [-margin, y, -margin], [x_end, y, top],
                              sides.get("friction", 0.0), condition=sides["condition"]))
    config["bodies"] = [body]
    config["walls"] = walls
    config["domain"] = domain
    g = float(np.linalg.norm(config["gravity"]))
    hi, di = layout.initial_height, layout.reference_length
    tc = math.sqrt(hi / g) if g > 0 else 1.0
    run_defaults(config.setdefault("run", {}), tc)
    config["geostatic_stress"] = {"surface": height, "k0": material.at_rest_coefficient}
    config["probe"] = {"origin": [0.0] * dim, "flow_axis": "x", "reference_length": di, "initial_height": hi}


#: how far from a whole number of spacings a side of the material may be (in spacings)
ROW_TOLERANCE = 1e-3


def _nearest_spacings(sides: list[float], dx: float) -> list[float]:
    """The two spacings nearest dx (one above, one below) that divide every side a whole number
    of times (the sides' greatest common divisor in micrometres, divided by whole numbers)."""
    common = math.gcd(*(int(round(s * 1e6)) for s in sides))
    k = max(1, math.floor(common * 1e-6 / dx))
    return [common * 1e-6 / n for n in (k, k + 1)]


def _refuse_partial_rows(layout: Layout, kind: str, dx: float, dim: int) -> None:
    """The lattice fills whole rows: a side of the material that is not a whole number of
    spacings would be filled to the nearest whole number, another column than the one asked for
    (a = 1.5 at 4 mm: 37.5 rows filled as 38, a = 1.52). Refused, with the spacings and sizes
    that would do."""
    sides = {"length": layout.length, "height": layout.height}
    if dim == 3:
        sides["thickness"] = layout.thickness
    for side, size in sides.items():
        count = size / dx
        if abs(count - round(count)) > ROW_TOLERANCE:
            below, above = math.floor(count) * dx, math.ceil(count) * dx
            spacings = " or ".join(f"{s:.6g}" for s in _nearest_spacings(list(sides.values()), dx))
            raise ConfigError(
                f"scene: spacing = {dx:g} m fills the {kind}'s {side} of {size:.6g} m with {count:.6g} spacings; "
                f"the lattice needs whole rows (it would fill {round(count) * dx:.6g} m); allowed: a spacing that "
                f"divides every side of the {kind} ({spacings} m), or a {side} of {below:.6g} m "
                f"({layout.size_keys[side](below)}) or {above:.6g} m ({layout.size_keys[side](above)})")

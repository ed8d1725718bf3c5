"""The paper's experiments as scene templates, expanded into bodies, walls and stages.

column (Yin et al. 2018, Figs. 7-14; Lube et al. 2005): basal length di, height hi = a di,
  against a back wall at x = 0 on the fixed base z = 0, held by a gate at x = di. 2D plane
  strain by default; `dimension: 3` gives the paper's slab of thickness `slab_thickness` between
  two free-slip symmetry planes. Vertical axis: the last coordinate.
channel (Yin et al. 2018, Figs. 2-6; Bui et al. 2008): a block length x height between a fixed
  left wall and a right wall that moves away horizontally at `wall_speed` from the release.
Base: the paper's fixed base ("the bottom surface was set as a fixed boundary"): the sand does
  not slip on it and its shear traction is what the adjacent sand carries (no-slip dummies with
  the sand's stress); `base: {condition: coulomb, friction: mu}` makes it a Coulomb plate.
Walls (back wall, gate, the channel's walls, the paper's rigid plates): Coulomb friction
  mu = tan(phi_c / 2) (0.28 for Toyoura sand, as in the paper) unless overridden.
Initial stress: the geostatic K0 state, sigma_v = -rho g (hi - z),
  sigma_h = sigma_out-of-plane = K0 sigma_v with Jaky's K0 = 1 - sin(phi_c), followed by the
  damped geostatic stage of the runner (stresses and model state kept, velocities zeroed).
"""

from __future__ import annotations

import copy
import math

import numpy as np

from . import materials
from .checks import refuse_contradictions
from .config import ConfigError, fill_defaults, scene_schema, validate
from .paper.lube import lube_runout  # the domain's length: room for Lube's runout


def _friction_default(material: dict) -> float:
    """tan(phi_c / 2), the paper's plate friction, of a resolved material (0 without a friction angle)."""
    phi = materials.critical_friction_angle(material)
    return math.tan(math.radians(phi) / 2) if phi > 0 else 0.0


def _wall(name, normal, a, b, friction, role="fixed", condition="coulomb", **kw):
    w = {"name": name, "normal": normal, "span": [a, b], "condition": condition, "role": role, **kw}
    if condition == "coulomb":  # a friction is meaningful for a Coulomb wall only
        w["friction"] = friction
    return fill_defaults(w, scene_schema(), scene_schema()["$defs"]["wall"])


def _boundary(block: dict, key: str, kind: str, mu_default: float) -> dict:
    """The condition of the template's `key` boundary, `base` (the paper's fixed base by default)
    or `side_walls` (the paper's symmetry planes by default); a friction is meaningful for a
    Coulomb one only, and defaults to the plates' tan(phi_c / 2)."""
    spec = fill_defaults(block.get(key, {}), scene_schema(), scene_schema()["$defs"][key])
    if "friction" in spec and spec["condition"] != "coulomb":
        raise ConfigError(f"scene: {kind}.{key}.friction = {spec['friction']} contradicts {kind}.{key}.condition = "
                          f"{spec['condition']!r} (no friction law on that boundary); allowed: friction with "
                          "condition 'coulomb'")
    if spec["condition"] == "coulomb":
        spec.setdefault("friction", mu_default)
    block[key] = spec
    return spec


# the run a template sets, in units of tc = sqrt(hi / g) (Lube et al. 2005 find rest by about 3 tc)
T_END_TC, OUTPUT_INTERVAL_TC, REST_HOLD_TC = 8.0, 0.05, 0.25


#: what a template sets where the schema's default would not do (docs/scenes.md lists it)
TEMPLATE_DEFAULTS = {
    "run.t_end": f"{T_END_TC:g} tc",
    "run.output_interval": f"{OUTPUT_INTERVAL_TC:g} tc",
    "run.geostatic": "on, with its defaults",
    "run.rest": f"on, hold_time {REST_HOLD_TC:g} tc",
    "column.runout_room": "max(2, 2.5 (d - di)/di of Lube et al. 2005 at a, + 1)",
    "column.wall_friction": "tan(phi_c / 2)",
    "channel.wall_friction": "tan(phi_c / 2)",
    "column.base.friction": "tan(phi_c / 2) (condition coulomb)",
    "channel.base.friction": "tan(phi_c / 2) (condition coulomb)",
    "geostatic_stress.k0": "1 - sin(phi_c) (Jaky)",
}


def _run_defaults(run: dict, tc: float) -> None:
    """The template's run, where the scene does not give it: t_end, the output interval and the
    rest hold in units of tc, and the geostatic stage (its keys' defaults are the schema's)."""
    run.setdefault("t_end", T_END_TC * tc)
    run.setdefault("output_interval", OUTPUT_INTERVAL_TC * tc)
    run.setdefault("geostatic", {})
    run.setdefault("rest", {"hold_time": REST_HOLD_TC * tc})


def prepare(raw: dict) -> tuple[dict, dict]:
    """A scene as written -> (the scene in custom form with every default, the resolved material).
    In this order, once: the schema, the checks of what is given (sphsand.checks), the template's
    expansion (it sets what the schema's defaults would not do), the schema's defaults, and the
    schema again on the expanded scene."""
    validate(raw)
    refuse_contradictions(raw)
    material = materials.resolve_material(raw)
    if raw.get("scene", "custom") == "custom":
        return fill_defaults(copy.deepcopy(raw)), material
    expanded = expand(raw, material)
    config = fill_defaults(expanded)
    config[expanded["scene"]] = expanded[expanded["scene"]]  # the template's block as the template filled it
    validate(config)  # what the template wrote is a valid scene too
    return config, material


def expand(raw: dict, material: dict) -> dict:
    """A column or channel template (`raw` as written, validated and checked; `material`
    resolved) -> the scene as a custom one would write it: bodies, walls, domain,
    geostatic_stress and probe, with the template's own block and run defaults (the other
    defaults are filled afterwards, sphsand.scenes.prepare)."""
    config = copy.deepcopy(raw)
    kind = config["scene"]
    if "spacing" not in config:
        raise ConfigError(f"scene: spacing is missing; scene = {kind!r} needs the particle spacing (m)")
    dim = int(config.get("dimension", scene_schema()["properties"]["dimension"]["default"]))
    dx = float(config["spacing"])
    g = 9.81
    config["gravity"] = config.get("gravity", [0.0] * (dim - 1) + [-g])
    g = float(np.linalg.norm(config["gravity"]))
    mu_default = _friction_default(material)
    if kind == "column":
        if "aspect_ratio" not in config.get("column", {}):
            raise ConfigError("scene: column.aspect_ratio is missing; scene = 'column' needs the column's "
                              "aspect ratio a = hi / di (0 < a <= 20)")
        col = fill_defaults(config.get("column", {}), scene_schema(), scene_schema()["$defs"]["column"])
        config["column"] = col
        a, di = float(col["aspect_ratio"]), float(col["base_length"])
        hi = a * di
        length, height = di, hi
        room = col.setdefault("runout_room", max(2.0, 2.5 * lube_runout(a) + 1.0))
        base = _boundary(col, "base", "column", mu_default)
        sides = _boundary(col, "side_walls", "column", mu_default)
        if dim != 3:
            col.pop("side_walls")  # plane strain has none
        mu_wall = col.setdefault("wall_friction", mu_default)
        gate = fill_defaults(col.get("gate", {}), scene_schema(), scene_schema()["$defs"]["gate"])
        col["gate"] = {"mode": "remove"} if gate["mode"] == "remove" else gate
    else:
        ch = fill_defaults(config.get("channel", {}), scene_schema(), scene_schema()["$defs"]["channel"])
        config["channel"] = ch
        length, height = float(ch["length"]), float(ch["height"])
        di, hi = length, height
        room = float(ch["runout_room"])
        base = _boundary(ch, "base", "channel", mu_default)
        sides = {"condition": "free_slip"}
        mu_wall = ch.setdefault("wall_friction", mu_default)
    if length < 4 * dx or height < 4 * dx:
        raise ConfigError(
            f"scene: spacing = {dx} leaves fewer than 4 particles across the {kind} "
            f"({length} x {height} m); allowed: spacing <= {min(length, height) / 4:.4g}"
        )
    thickness = float(config.get("column", {}).get("slab_thickness", 0.05)) if dim == 3 else 0.0
    # The walls reach past the corners and the domain past the walls by the dummy layers of the
    # coarsest spacing the template allows (4 particles across), in metres: the scene it expands
    # into does not depend on its spacing, so its custom form (`sphsand template --custom`) runs
    # at any allowed spacing as the template does
    layers = 3
    coarsest = min(length, height) / 4.0
    margin = layers * coarsest
    x_end = length * (1.0 + room)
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

    walls = [
        _wall("base", normal(0, 1), *span(-margin, 0.0, x_end, 0.0), base.get("friction", 0.0),
              condition=base["condition"]),
        _wall("back", normal(1, 0), *span(0.0, 0.0, 0.0, top), mu_wall),
    ]
    if kind == "column":
        gate_kw = {}
        if gate["mode"] == "remove":
            gate_kw["removal_time"] = 0.0
        elif gate["mode"] == "lift":
            gate_kw.update(velocity=normal(0.0, gate["speed"]), removal_time=(height + margin) / gate["speed"])
        else:
            gate_kw.update(velocity=normal(gate["speed"], 0.0), removal_time=x_end / gate["speed"])
        walls.append(_wall("gate", normal(-1, 0), *span(length, 0.0, length, top), mu_wall, role="gate", **gate_kw))
    else:
        walls.append(_wall("moving_wall", normal(-1, 0), *span(length, 0.0, length, top), mu_wall, role="gate",
                           velocity=normal(float(config["channel"]["wall_speed"]), 0.0),
                           removal_time=(x_end - length) / float(config["channel"]["wall_speed"])))
    if dim == 3:
        for name, y, ny in (("symmetry_front", 0.0, 1.0), ("symmetry_back", thickness, -1.0)):
            walls.append(_wall(name, [0.0, ny, 0.0], [-margin, y, -margin], [x_end, y, top],
                               sides.get("friction", 0.0), condition=sides["condition"]))
    config["bodies"] = [body]
    config["walls"] = walls
    config["domain"] = domain
    tc = math.sqrt(hi / g) if g > 0 else 1.0
    _run_defaults(config.setdefault("run", {}), tc)
    config["geostatic_stress"] = {"surface": height, "k0": materials.at_rest_coefficient(material)}
    config["probe"] = {"origin": [0.0] * dim, "flow_axis": "x", "reference_length": di, "initial_height": hi}
    return config


def as_custom(raw: dict) -> dict:
    """A column or channel scene (as written) as the custom scene it expands into (bodies, walls,
    domain, geostatic_stress and probe given explicitly): the same run, a starting point for one's own."""
    expanded, material = prepare(raw)
    custom = {k: v for k, v in expanded.items() if k not in ("column", "channel", "scene")}
    custom["walls"] = [{k: v for k, v in w.items() if k != "friction" or w["condition"] == "coulomb"}
                       for w in expanded["walls"]]
    custom["scene"] = "custom"
    custom["material"] = {"model": material["name"], "density": material["density"],
                          "parameters": material["parameters"]}
    return custom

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
from .lube import lube_runout
from .config import ConfigError, fill_defaults, scene_schema


def _friction_default(config: dict) -> float:
    from .resolve import resolve_material

    mat = resolve_material(config)
    phi = materials.critical_friction_angle({"name": mat["name"], "parameters": mat["parameters"]})
    return math.tan(math.radians(phi) / 2) if phi > 0 else 0.0


def k0_default(config: dict) -> float:
    """Jaky's K0 = 1 - sin(phi_c) of a frictional model, nu / (1 - nu) of a linear elastic one."""
    from .resolve import resolve_material

    mat = resolve_material(config)
    phi = materials.critical_friction_angle({"name": mat["name"], "parameters": mat["parameters"]})
    if phi > 0:
        return 1.0 - math.sin(math.radians(phi))
    nu = mat["parameters"]["poisson_ratio"]
    return nu / (1 - nu)


def _wall(name, normal, a, b, friction, role="fixed", condition="coulomb", **kw):
    w = {"name": name, "normal": normal, "span": [a, b], "condition": condition, "role": role, **kw}
    if condition == "coulomb":  # a friction is meaningful for a Coulomb wall only
        w["friction"] = friction
    return fill_defaults(w, scene_schema(), scene_schema()["$defs"]["wall"])


def _base(block: dict, kind: str, mu_default: float) -> dict:
    """The floor's condition: the paper's fixed base (no slip) unless `base.condition` says
    otherwise; a friction is meaningful for a Coulomb base only."""
    base = fill_defaults(block.get("base", {}), scene_schema(), scene_schema()["$defs"]["base"])
    if "friction" in base and base["condition"] != "coulomb":
        raise ConfigError(f"scene: {kind}.base.friction = {base['friction']} contradicts {kind}.base.condition = "
                          f"{base['condition']!r} (no friction law on that base); allowed: friction with condition "
                          "'coulomb'")
    if base["condition"] == "coulomb":
        base.setdefault("friction", mu_default)
    block["base"] = base
    return base


def geostatic_stress(positions: np.ndarray, surface: float, rho: float, g: float, k0: float) -> np.ndarray:
    """The K0 state under a free surface at height `surface` (tension positive, six components)."""
    depth = surface - positions[:, -1]
    sv = -rho * g * depth
    stress = np.zeros((len(positions), 6))
    stress[:, :3] = (k0 * sv)[:, None]
    stress[:, positions.shape[1] - 1] = sv  # the vertical axis is the last coordinate
    return stress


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


def _run_defaults(config: dict, raw: dict, tc: float) -> None:
    run = config["run"]
    given = raw.get("run", {})
    schema = scene_schema()["$defs"]["run"]["properties"]
    if "t_end" not in given:
        run["t_end"] = T_END_TC * tc
    if "output_interval" not in given:
        run["output_interval"] = OUTPUT_INTERVAL_TC * tc
    if "geostatic" not in given:
        run["geostatic"] = fill_defaults({}, scene_schema(), schema["geostatic"])
    if "rest" not in given:
        run["rest"] = fill_defaults({"hold_time": REST_HOLD_TC * tc}, scene_schema(), schema["rest"])


def expand(config: dict, raw: dict | None = None) -> tuple[dict, dict]:
    """Column or channel template -> (config with bodies, walls and domain; extras)."""
    raw = raw if raw is not None else config
    config = copy.deepcopy(config)
    kind = config["scene"]
    for key in ("bodies", "walls", "domain", "geostatic_stress", "probe"):
        if key in raw:
            raise ConfigError(f"scene: {key} cannot be given with scene = {kind!r} (the template builds it); "
                              "allowed: use scene = 'custom' to give bodies, walls, domain, geostatic_stress and probe")
    if "spacing" not in config:
        raise ConfigError(f"scene: spacing is missing; scene = {kind!r} needs the particle spacing (m)")
    dim = int(config["dimension"])
    dx = float(config["spacing"])
    g = 9.81
    config["gravity"] = config.get("gravity", [0.0] * (dim - 1) + [-g])
    g = float(np.linalg.norm(config["gravity"]))
    mu_default = _friction_default(config)
    if kind == "column":
        if "channel" in raw:
            raise ConfigError("scene: channel block given with scene = 'column'; allowed: column")
        col = fill_defaults(config.get("column", {}), scene_schema(), scene_schema()["$defs"]["column"])
        config["column"] = col
        a, di = float(col["aspect_ratio"]), float(col["base_length"])
        hi = a * di
        length, height = di, hi
        room = col.setdefault("runout_room", max(2.0, 2.5 * lube_runout(a) + 1.0))
        base = _base(col, "column", mu_default)
        mu_wall = col.setdefault("wall_friction", mu_default)
        gate = fill_defaults(col.get("gate", {}), scene_schema(), scene_schema()["$defs"]["gate"])
        if gate["mode"] == "remove" and "speed" in raw.get("column", {}).get("gate", {}):
            raise ConfigError(f"scene: column.gate.speed = {col['gate']['speed']} contradicts column.gate.mode = "
                              "'remove' (the gate is removed at once); allowed: speed with mode 'lift' or 'slide'")
        col["gate"] = {"mode": "remove"} if gate["mode"] == "remove" else gate
    else:
        if "column" in raw:
            raise ConfigError("scene: column block given with scene = 'channel'; allowed: channel")
        ch = fill_defaults(config.get("channel", {}), scene_schema(), scene_schema()["$defs"]["channel"])
        config["channel"] = ch
        length, height = float(ch["length"]), float(ch["height"])
        di, hi = length, height
        room = float(ch["runout_room"])
        base = _base(ch, "channel", mu_default)
        mu_wall = ch.setdefault("wall_friction", mu_default)
    if length < 4 * dx or height < 4 * dx:
        raise ConfigError(
            f"scene: spacing = {dx} leaves fewer than 4 particles across the {kind} "
            f"({length} x {height} m); allowed: spacing <= {min(length, height) / 4:.4g}"
        )
    thickness = float(config.get("column", {}).get("slab_thickness", 0.05)) if dim == 3 else 0.0
    layers = 3
    margin = layers * dx
    x_end = length * (1.0 + room)
    top = height * 1.5 + margin
    lower2, upper2 = [-margin - dx, -margin - dx], [x_end + margin, top + 0.5 * height]
    if dim == 2:
        body = {"box": {"lower": [0.0, 0.0], "upper": [length, height]}}
        domain = {"lower": lower2, "upper": upper2}
    else:
        body = {"box": {"lower": [0.0, 0.0, 0.0], "upper": [length, thickness, height]}}
        domain = {"lower": [lower2[0], -margin - dx, lower2[1]], "upper": [upper2[0], thickness + margin + dx, upper2[1]]}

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
            walls.append(fill_defaults({"name": name, "normal": [0.0, ny, 0.0], "condition": "free_slip",
                                        "span": [[-margin, y, -margin], [x_end, y, top]]},
                                       scene_schema(), scene_schema()["$defs"]["wall"]))
    config["bodies"] = [body]
    config["walls"] = walls
    config["domain"] = domain
    tc = math.sqrt(hi / g) if g > 0 else 1.0
    _run_defaults(config, raw, tc)

    from .resolve import _lattice, resolve_material

    mat = resolve_material(config)
    box = body["box"]
    positions = _lattice(box["lower"], box["upper"], dx, "the column", config["numerics"]["max_particles"])
    stresses = geostatic_stress(positions, height, mat["density"], g, k0_default(config))
    extras = {"geometry": {"back_x": 0.0, "base_z": 0.0, "di": di, "hi": hi, "kind": kind},
              "stresses": stresses}
    return config, extras


AXES = {"x": (0, 1.0), "-x": (0, -1.0), "y": (1, 1.0), "-y": (1, -1.0)}


def custom_extras(config: dict, positions: np.ndarray, density: float, gravity: list) -> dict:
    """What a custom scene asks of the template machinery: the geostatic initial stress
    (`geostatic_stress`) and the runout/height probe (`probe`)."""
    for block in ("column", "channel"):
        if block in config:
            raise ConfigError(f"scene: {block} block given with scene = 'custom' (it would be ignored); allowed: "
                              f"scene = {block!r} to use the template, or bodies, walls, geostatic_stress and probe")
    extras: dict = {}
    dx, dim = float(config["spacing"]), positions.shape[1]
    top = float(positions[:, -1].max()) + 0.5 * dx
    if "geostatic_stress" in config:
        spec = config["geostatic_stress"]
        g = float(np.linalg.norm(gravity))
        if g == 0 or any(abs(c) > 1e-12 * g for c in gravity[:-1]):
            raise ConfigError(f"scene: geostatic_stress with gravity = {gravity}; allowed: gravity along the last "
                              "(vertical) axis, non-zero")
        k0 = float(spec["k0"]) if "k0" in spec else k0_default(config)
        surface = float(spec.get("surface", top))
        if surface < top - 0.5 * dx - 1e-12:
            raise ConfigError(f"scene: geostatic_stress.surface = {surface} lies below the top of the bodies "
                              f"({top:g} m); allowed: surface >= {top:g}")
        extras["stresses"] = geostatic_stress(positions, surface, density, g, k0)
    if "probe" in config:
        spec = config["probe"]
        axis, sign = AXES[spec["flow_axis"]]
        if axis == 1 and dim == 2:
            raise ConfigError(f"scene: probe.flow_axis = {spec['flow_axis']!r} in 2D; allowed: 'x' or '-x'")
        rear = float((sign * positions[:, axis]).min()) - 0.5 * dx
        bottom = float(positions[:, -1].min()) - 0.5 * dx
        origin = spec.get("origin")
        if origin is not None and len(origin) != dim:
            raise ConfigError(f"scene: probe.origin = {origin} must have {dim} components (dimension = {dim})")
        along = sign * float(origin[axis]) if origin is not None else rear
        base = float(origin[-1]) if origin is not None else bottom
        extras["geometry"] = {"back_x": along, "base_z": base, "di": float(spec["reference_length"]),
                              "hi": top - base, "kind": "custom", "axis": axis, "sign": sign}
    return extras


def as_custom(raw: dict) -> dict:
    """A column or channel scene (as written) as the custom scene it expands into (bodies, walls,
    domain, geostatic_stress and probe given explicitly): the same run, a starting point for one's own."""
    from .config import load
    from .resolve import resolve_material

    expanded, extras = expand(load(raw), raw)
    geo = extras["geometry"]
    custom = {k: v for k, v in expanded.items() if k not in ("column", "channel", "scene")}
    custom["walls"] = [{k: v for k, v in w.items() if k != "friction" or w["condition"] == "coulomb"}
                       for w in expanded["walls"]]
    custom["scene"] = "custom"
    custom["geostatic_stress"] = {"surface": geo["base_z"] + geo["hi"], "k0": k0_default(expanded)}
    custom["probe"] = {"origin": [geo["back_x"]] + [0.0] * (int(expanded["dimension"]) - 2) + [geo["base_z"]],
                       "flow_axis": "x", "reference_length": geo["di"]}
    mat = resolve_material(expanded)
    custom["material"] = {"model": mat["name"], "density": mat["density"], "parameters": mat["parameters"]}
    return custom

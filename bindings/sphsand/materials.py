"""Named parameter sets of the constitutive models, and the models' defaults.

A named set is data: a YAML file with the model, its physical parameters, optionally the
density, a description and its source. The built-in sets are the files of `material_sets/`
(toyoura: SIMSAND Toyoura sand of Yin et al. 2018, Table 2; bui2008_aluminium: the aluminium
bars of Bui et al. 2008); a scene names one by its name or gives the path of a file of its own
(`material.set: my_sand.yaml`). Every set is checked against the scene schema when it is read.

SIMSAND's numerical safeguards (min_pressure, tension_cutoff, the void-ratio bounds, the
tolerances; p_at = 101.3 kPa as in the note of Yin et al.'s Table 1) are defaults of the model,
not of a sand: docs/method.md, "SIMSAND at low pressure".
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

from .config import ConfigError, read_yaml, validate

SIMSAND_NUMERICS = {
    "min_pressure": 100.0,
    "tension_cutoff": 0.0,
    "void_ratio_lower": 0.3,
    "void_ratio_upper": 1.6,
    "yield_tolerance": 1e-9,
    "max_substep_strain": 1e-4,
    "max_iterations": 50,
    "atmospheric_pressure": 101.3e3,
}

#: parameters each model needs in the end (after the set and the defaults)
REQUIRED = {
    "linear_elastic": ["youngs_modulus", "poisson_ratio"],
    "drucker_prager": ["youngs_modulus", "poisson_ratio", "friction_angle", "dilatancy_angle", "cohesion"],
    "simsand": ["bulk_modulus_ref", "poisson_ratio", "elastic_exponent", "friction_angle_cs", "void_ratio_ref",
                "csl_lambda", "csl_xi", "dilatancy_constant", "hardening_constant", "interlocking_peak",
                "interlocking_pt", *SIMSAND_NUMERICS, "initial_void_ratio"],
}

#: defaults applied when a parameter is neither given nor in the chosen set
DEFAULTS = {
    "linear_elastic": {},
    "drucker_prager": {"dilatancy_angle": 0.0, "cohesion": 0.0},
    "simsand": dict(SIMSAND_NUMERICS),
}

WATER_DENSITY = 1000.0  # kg/m^3

SET_KEYS = {"model", "parameters", "density", "description", "source"}


def builtin_names() -> list[str]:
    folder = resources.files("sphsand").joinpath("material_sets")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def _check(data: dict, where: str) -> dict:
    extra = sorted(set(data) - SET_KEYS)
    if extra:
        raise ConfigError(f"material set {where}: unknown key(s) {', '.join(map(repr, extra))}; allowed: "
                          + ", ".join(sorted(SET_KEYS)))
    if "model" not in data:
        raise ConfigError(f"material set {where}: model is missing; allowed: linear_elastic, drucker_prager, simsand")
    material = {k: data[k] for k in ("model", "parameters", "density") if k in data}
    try:
        validate({"material": material})
    except ConfigError as exc:
        raise ConfigError(f"material set {where}: {str(exc).removeprefix('scene: ')}") from None
    return {"model": data["model"], "parameters": dict(data.get("parameters", {})), "density": data.get("density"),
            "description": data.get("description", ""), "source": data.get("source", "")}


@functools.cache
def _builtin(name: str) -> dict:
    text = resources.files("sphsand").joinpath(f"material_sets/{name}.yaml")
    return _check(read_yaml(Path(str(text)), what="material set"), repr(name))


def named_set(name: str) -> dict:
    """The set `name`: a built-in one, or a YAML file when the name ends in .yaml or .yml
    (relative paths from the working directory). Returns {model, parameters, density, ...}."""
    if name.endswith((".yaml", ".yml")):
        return _check(read_yaml(name, what="material set"), f"'{name}'")
    if name not in builtin_names():
        raise ConfigError(f"scene: material.set = {name!r} is not a known set; allowed: "
                          + ", ".join(builtin_names()) + ", or the path of a set file ending in .yaml")
    return dict(_builtin(name), parameters=dict(_builtin(name)["parameters"]))


def resolve_material(config: dict) -> dict:
    """A scene's material block -> {name, density, parameters}: the set, the model's defaults
    and the given parameters merged, checked, and the density (for SIMSAND from G_s and e0)."""
    mat = config["material"]
    name = mat["model"]
    params: dict = {}
    density = mat.get("density")
    if "set" in mat:
        named = named_set(mat["set"])
        if named["model"] != name:
            raise ConfigError(
                f"scene: material.set = {mat['set']!r} is a {named['model']} set and contradicts "
                f"material.model = {name!r}; allowed built-in sets for {name}: "
                + ", ".join(k for k in builtin_names() if named_set(k)["model"] == name)
            )
        params.update(named["parameters"])
        density = density if density is not None else named.get("density")
    for k, v in DEFAULTS[name].items():
        params.setdefault(k, v)
    params.update(mat.get("parameters", {}))
    missing = [k for k in REQUIRED[name] if k not in params]
    if missing:
        raise ConfigError(
            f"scene: material.parameters.{missing[0]} is missing; model {name!r} requires "
            + ", ".join(REQUIRED[name])
        )
    if name == "drucker_prager" and params["dilatancy_angle"] > params["friction_angle"]:
        raise ConfigError(
            f"scene: material.parameters.dilatancy_angle = {params['dilatancy_angle']} exceeds "
            f"friction_angle = {params['friction_angle']}; allowed: 0 <= dilatancy_angle <= friction_angle"
        )
    if name == "simsand":
        lo, hi, e0 = params["void_ratio_lower"], params["void_ratio_upper"], params["initial_void_ratio"]
        if not lo < hi:
            raise ConfigError(f"scene: material.parameters.void_ratio_lower = {lo} must be < void_ratio_upper = {hi}")
        if not lo <= e0 <= hi:
            raise ConfigError(
                f"scene: material.parameters.initial_void_ratio = {e0} outside the bounds [{lo}, {hi}]"
            )
        if density is None:
            density = mat.get("specific_gravity", 2.65) * WATER_DENSITY / (1.0 + e0)
    if density is None:
        raise ConfigError(f"scene: material.density is missing; model {name!r} needs it (kg/m^3, 100-20000)")
    return {"name": name, "density": float(density), "parameters": params}


def critical_friction_angle(model: dict) -> float:
    """The friction angle (deg) that sets the default wall friction tan(phi/2)."""
    params = model["parameters"]
    if model["name"] == "simsand":
        return params["friction_angle_cs"]
    if model["name"] == "drucker_prager":
        return params["friction_angle"]
    return 0.0

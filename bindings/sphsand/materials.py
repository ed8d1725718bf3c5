"""Named parameter sets of the constitutive models, and the models' defaults.

A named set is data: a YAML file with the model, its physical parameters, optionally the
density, a description and its source. The built-in sets are the files of `material_sets/`
(toyoura: SIMSAND Toyoura sand of Yin et al. 2018, Table 2; bui2008_aluminium: the aluminium
bars of Bui et al. 2008); a scene names one by its name or gives the path of a file of its own
(`material.set: my_sand.yaml`). Every set is checked against the scene schema when it is read.

A model's parameters, their ranges and defaults are its schema entry
(`schemas/models/<name>.yaml`; SIMSAND's defaults are its numerical safeguards, docs/method.md,
"SIMSAND at low pressure"); the checks that relate parameters to each other (a dilatancy angle
at most the friction angle, e0 within the void-ratio bounds) are the model's own, made when the
engine builds it. Nothing here knows a model by name.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from . import _core
from .config import ConfigError, model_schemas, read_yaml, scene_schema, validate


def parameter_names(model: str) -> list[str]:
    """The parameters of `model`, in the order of its schema entry (none for an unknown name)."""
    entry = model_schemas().get(model)
    return list(entry["properties"]) if entry else []


def model_defaults(model: str) -> dict:
    """The defaults of `model`'s schema entry: applied when a parameter is neither given nor in the set."""
    return {k: v["default"] for k, v in model_schemas()[model]["properties"].items() if "default" in v}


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
        raise ConfigError(f"material set {where}: model is missing; allowed: " + ", ".join(model_schemas()))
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


@dataclass(frozen=True)
class Material:
    """A scene's material, resolved once (the set, the model's defaults and the given parameters
    merged and checked by the engine's model): what the rest of a scene's way reads of it."""

    name: str                        #: the model
    density: float                   #: kg/m^3 (for a sand from G_s and e0)
    parameters: dict = field(hash=False)  #: every parameter of the model
    critical_friction_angle: float   #: degrees at large strain, 0 without one (the model's)
    at_rest_coefficient: float       #: K0 under its own weight (the model's: Jaky's 1 - sin(phi_c) for a frictional one)
    plate_friction: float            #: tan(phi_c / 2), the paper's plate friction (0 without phi_c): the templates' default


def resolve_material(config: dict) -> Material:
    """A scene's material block -> Material: the set, the model's defaults and the given
    parameters merged, checked, and the density (for SIMSAND from G_s and e0). Refuses a
    specific gravity that would be ignored."""
    mat = config["material"]
    name = mat["model"]
    _refuse_ignored_specific_gravity(mat)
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
    for k, v in model_defaults(name).items():
        params.setdefault(k, v)
    params.update(mat.get("parameters", {}))
    missing = [k for k in parameter_names(name) if k not in params]
    if missing:
        raise ConfigError(
            f"scene: material.parameters.{missing[0]} is missing; model {name!r} requires "
            + ", ".join(parameter_names(name))
        )
    model = build_model(name, params)  # the model's own checks across its parameters
    if density is None and "initial_void_ratio" in params:  # a sand: the density from G_s and e0
        gs = mat.get("specific_gravity", _specific_gravity_default())
        density = gs * WATER_DENSITY / (1.0 + params["initial_void_ratio"])
    if density is None:
        raise ConfigError(f"scene: material.density is missing; model {name!r} needs it (kg/m^3, 100-20000)")
    phi = model.critical_friction_angle
    return Material(name=name, density=float(density), parameters=params, critical_friction_angle=phi,
                    at_rest_coefficient=model.at_rest_coefficient,
                    plate_friction=math.tan(math.radians(phi) / 2) if phi > 0 else 0.0)


def _specific_gravity_default() -> float:
    return scene_schema()["$defs"]["material"]["properties"]["specific_gravity"]["default"]


def _refuse_ignored_specific_gravity(mat: dict) -> None:
    """G_s sets a sand's density from e0 when no density is given: anywhere else it would be ignored."""
    if "specific_gravity" not in mat or mat["specific_gravity"] == _specific_gravity_default():
        return
    if "initial_void_ratio" in parameter_names(mat.get("model", "")) and "density" not in mat:
        return
    raise ConfigError(f"scene: material.specific_gravity = {mat['specific_gravity']} would be ignored (it sets "
                      "the density of a sand from e0 when material.density is not given); allowed: one of "
                      "density and specific_gravity, specific_gravity with a model that has an "
                      "initial_void_ratio (" + ", ".join(m for m in model_schemas() if "initial_void_ratio"
                                                         in parameter_names(m)) + ")")


def build_model(name: str, parameters: dict):
    """The engine's model `name` with `parameters` (a complete set): its own checks raise a
    ConfigError that names the key, the value and what is allowed."""
    try:
        return _core.Model({"name": name, **parameters})
    except ValueError as exc:
        raise ConfigError(f"scene: material.parameters.{exc}") from None

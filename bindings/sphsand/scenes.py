"""The scene templates expanded into the scene a custom one would write (bodies, walls, domain,
stages, initial stress, probe): the dispatch over sphsand.templates, one module a template
(column: Yin et al. 2018, Figs. 7-14, Lube et al. 2005; channel: Yin et al. 2018, Figs. 2-6,
Bui et al. 2008), and the common layout in sphsand.templates.layout.
"""

from __future__ import annotations

import copy


from . import materials, templates
from .checks import refuse_contradictions
from .config import ConfigError, fill_defaults, scene_schema, validate
from .templates import layout

#: what a template sets where the schema's default would not do (docs/scenes.md lists it)
TEMPLATE_DEFAULTS = {
    **layout.DEFAULTS,
    **{key: value for template in templates.TEMPLATES.values() for key, value in template.DEFAULTS.items()},
    "geostatic_stress.k0": "1 - sin(phi_c) (Jaky)",
}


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
    """A template scene (`raw` as written, validated and checked; `material` resolved) -> the
    scene as a custom one would write it: bodies, walls, domain, geostatic_stress and probe, with
    the template's own block and run defaults (the other defaults are filled afterwards,
    sphsand.scenes.prepare)."""
    config = copy.deepcopy(raw)
    kind = config["scene"]
    if "spacing" not in config:
        raise ConfigError(f"scene: spacing is missing; scene = {kind!r} needs the particle spacing (m)")
    dim = int(config.get("dimension", scene_schema()["properties"]["dimension"]["default"]))
    config["gravity"] = config.get("gravity", [0.0] * (dim - 1) + [-9.81])
    geometry = templates.get(kind).expand(config, material, dim)
    layout.build(config, geometry, kind, material, dim)
    return config


def as_custom(raw: dict) -> dict:
    """A template scene (as written) as the custom scene it expands into (bodies, walls, domain,
    geostatic_stress and probe given explicitly): the same run, a starting point for one's own."""
    expanded, material = prepare(raw)
    custom = {k: v for k, v in expanded.items() if k not in (*templates.names(), "scene")}
    custom["walls"] = [{k: v for k, v in w.items() if k != "friction" or w["condition"] == "coulomb"}
                       for w in expanded["walls"]]
    custom["scene"] = "custom"
    custom["material"] = {"model": material["name"], "density": material["density"],
                          "parameters": material["parameters"]}
    return custom

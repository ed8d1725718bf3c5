"""The checks of a scene as written that its schema cannot express (sphsand.config validates the
schema): contradictions between keys, blocks of another scene kind, and keys that would be
ignored. They run once, on the scene as written, before a template is expanded and the defaults
are filled (sphsand.scenes.prepare)."""

from __future__ import annotations

from .config import ConfigError, model_schemas, scene_schema, set_away
from . import templates
from .materials import parameter_names

#: what a template builds itself: a template scene may not give these
BUILT = ("bodies", "walls", "domain", "geostatic_stress", "probe")


def refuse_contradictions(raw: dict) -> None:
    """The checks of a scene as written that the schema cannot express, made once before the
    template is expanded and the defaults are filled (only the scene as written tells what was
    given): keys that contradict each other, blocks that do not belong to the scene kind, and
    keys set away from their default where they would change nothing (refused, not ignored)."""
    kind = raw.get("scene", "custom")
    if kind != "custom":
        for key in BUILT:
            if key in raw:
                raise ConfigError(f"scene: {key} cannot be given with scene = {kind!r} (the template builds it); "
                                  "allowed: use scene = 'custom' to give bodies, walls, domain, geostatic_stress and probe")
    for block in templates.names():
        if block in raw and kind != block:
            if kind == "custom":
                raise ConfigError(f"scene: {block} block given with scene = 'custom' (it would be ignored); allowed: "
                                  f"scene = {block!r} to use the template, or bodies, walls, geostatic_stress and probe")
            raise ConfigError(f"scene: {block} block given with scene = {kind!r}; allowed: {kind}")
    numerics = raw.get("numerics", {})
    if numerics.get("time_step") is not None:
        clash = [k for k in ("cfl", "force_factor", "max_dt") if k in numerics]
        if clash:
            raise ConfigError(f"scene: numerics.time_step = {numerics['time_step']} (a fixed step) contradicts "
                              f"numerics.{clash[0]} = {numerics[clash[0]]} (a control of the adaptive step); "
                              "allowed: one of the two")
    for key, switch, on in (("artificial_stress_epsilon", "artificial_stress", False),
                            ("artificial_stress_exponent", "artificial_stress", False),
                            ("correction_floor", "gradient_correction", True)):
        if set_away(numerics, key, "numerics") and not numerics.get(switch, on):
            raise ConfigError(f"scene: numerics.{key} = {numerics[key]} is given with numerics.{switch} = false (it "
                              f"would be ignored); allowed: {key} with {switch}: true")
    for k, wall in enumerate(raw.get("walls", [])):
        if set_away(wall, "friction", "wall") and wall.get("condition", "coulomb") != "coulomb":
            raise ConfigError(f"scene: walls[{k}].friction = {wall['friction']} with condition = {wall['condition']!r} "
                              "(no friction law on that wall: it would be ignored); allowed: friction with condition "
                              "'coulomb'")
    material = raw.get("material", {})
    has_void_ratio = "initial_void_ratio" in parameter_names(material.get("model", ""))
    if set_away(material, "specific_gravity", "material") and (not has_void_ratio or "density" in material):
        raise ConfigError(f"scene: material.specific_gravity = {material['specific_gravity']} would be ignored (it sets "
                          "the density of a sand from e0 when material.density is not given); allowed: one of "
                          "density and specific_gravity, specific_gravity with a model that has an "
                          "initial_void_ratio (" + ", ".join(m for m in model_schemas() if "initial_void_ratio"
                                                             in parameter_names(m)) + ")")
    template = templates.of_scene(raw)
    if template is not None:
        template.checks(raw)

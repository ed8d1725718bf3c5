"""Bad scenes raise a ValueError (ConfigError) naming the key and what is allowed."""

import copy

import pytest

from sphsand import ConfigError, resolve

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

GOOD = {
    "spacing": 0.01,
    "domain": {"lower": [-0.1, -0.1], "upper": [0.5, 0.3]},
    "material": {"model": "drucker_prager", "set": "bui2008_aluminium"},
    "bodies": [{"box": {"lower": [0, 0], "upper": [0.2, 0.1]}}],
    "walls": [{"name": "base", "normal": [0, 1], "span": [[-0.05, 0], [0.45, 0]]}],
}


def mutate(path, value=None, delete=False):
    scene = copy.deepcopy(GOOD)
    node = scene
    for key in path[:-1]:
        node = node[key]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return scene


CASES = [
    ("negative spacing", mutate(["spacing"], -0.01), ["spacing", "-0.01", "> 0"]),
    ("unknown model", mutate(["material", "model"], "mohr_coulomb"), ["material.model", "mohr_coulomb", "linear_elastic", "drucker_prager", "simsand"]),
    ("unknown kernel", {**GOOD, "numerics": {"kernel": "gaussian"}}, ["numerics.kernel", "gaussian", "wendland_c2", "cubic_spline"]),
    ("missing parameter", {**GOOD, "material": {"model": "linear_elastic", "density": 2000, "parameters": {"youngs_modulus": 1e6}}},
     ["material.parameters.poisson_ratio", "missing", "youngs_modulus"]),
    ("wall outside the domain", mutate(["walls", 0, "span"], [[-0.05, 0], [0.9, 0]]), ["walls[0]", "outside the domain"]),
    ("unknown key", {**GOOD, "viscosity": 1.0}, ["viscosity", "allowed", "spacing"]),
    ("unknown nested key", mutate(["walls", 0, "mu"], 0.3), ["mu", "walls[0]", "friction"]),
    ("wrong type", mutate(["spacing"], "fine"), ["spacing", "fine", "number"]),
    ("spacing larger than the body", mutate(["spacing"], 0.5), ["spacing", "0.5", "larger than bodies[0].box"]),
    ("contradictory set and model", mutate(["material", "model"], "simsand"), ["material.set", "bui2008_aluminium", "contradicts"]),
    ("dilatancy above friction", {**GOOD, "material": {"model": "drucker_prager", "set": "bui2008_aluminium", "parameters": {"dilatancy_angle": 30}}},
     ["dilatancy_angle", "30", "friction_angle"]),
    ("a column without its aspect ratio", {"scene": "column", "spacing": 0.01, "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}}},
     ["column.aspect_ratio", "missing", "a = hi / di"]),
    # keys that would change nothing are refused, not ignored
    ("side walls in 2D", {"scene": "column", "spacing": 0.01, "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}},
                          "column": {"aspect_ratio": 1.0, "side_walls": {"condition": "coulomb"}}},
     ["column.side_walls", "2D", "dimension: 3"]),
    ("artificial stress factor without it", {**GOOD, "numerics": {"artificial_stress_epsilon": 0.2}},
     ["numerics.artificial_stress_epsilon", "artificial_stress = false", "ignored"]),
    ("correction floor without the correction", {**GOOD, "numerics": {"gradient_correction": False, "correction_floor": 0.1}},
     ["numerics.correction_floor", "gradient_correction"]),
    ("friction on a no-slip wall", mutate(["walls", 0], {**GOOD["walls"][0], "condition": "no_slip", "friction": 0.3}),
     ["walls[0].friction", "no_slip", "ignored"]),
    ("specific gravity of a non-sand", mutate(["material", "specific_gravity"], 2.7), ["specific_gravity", "ignored", "simsand"]),
    ("slab thickness in 2D", {"scene": "column", "spacing": 0.02, "column": {"aspect_ratio": 1, "slab_thickness": 0.04},
                              "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}}},
     ["column.slab_thickness", "2D", "dimension: 3"]),
]


@pytest.mark.parametrize("label,scene,words", CASES, ids=[c[0] for c in CASES])
def test_bad_scene_names_key_and_allowed(label, scene, words):
    with pytest.raises(ValueError) as info:
        resolve(scene)
    assert isinstance(info.value, ConfigError)
    text = str(info.value)
    for word in words:
        assert word in text, (word, text)


def test_good_scene_resolves():
    s = resolve(GOOD)
    assert s.derived["n_particles"] == 20 * 10
    assert s.config["numerics"]["kernel"] == "wendland_c2"


def test_every_scene_key_has_a_description_and_a_quantity_its_unit():
    """A user reads the schema as the reference of the scene: no key without its description,
    no number or vector without its unit ('-' when dimensionless)."""
    from sphsand.config import scene_schema

    missing = []

    def walk(node, path):
        if not isinstance(node, dict):
            return
        for key, sub in node.get("properties", {}).items():
            if not isinstance(sub, dict):
                continue
            ref = sub.get("$ref", "")
            if "description" not in sub and (not ref or ref.endswith("point")):
                missing.append(".".join(path + [key]))
            kind = sub.get("type", [])
            quantity = {"number", "integer"} & set([kind] if isinstance(kind, str) else kind) or ref.endswith("point") \
                or (kind == "array" and isinstance(sub.get("items"), dict) and sub["items"].get("type") == "number")
            if quantity and "unit" not in sub:
                missing.append(".".join(path + [key]) + " (unit)")
            walk(sub, path + [key])
        for name, sub in node.get("$defs", {}).items():
            walk(sub, [name])
        for key in ("items", "oneOf", "anyOf"):
            subs = node.get(key, [])
            for sub in subs if isinstance(subs, list) else [subs]:
                walk(sub, path)

    walk(scene_schema(), [])
    assert not missing, missing


STUDY = {"name": "s", "scene": {"scene": "column", "spacing": 0.0125, "material": {"model": "simsand", "set": "toyoura"}},
         "grid": {"aspect_ratio": [0.5], "e0": [0.95]}}


@pytest.mark.parametrize("label, changes, words", [
    ("a grid axis by its dotted path", {"grid": {**STUDY["grid"], "column.aspect_ratio": [1.0]}},
     ["column.aspect_ratio", "grid's own axes"]),
    ("a misspelt dotted key", {"grid": {**STUDY["grid"], "column.gate.sped": [1.0]}}, ["'sped'", "mode, speed"]),
    ("dotted axes and variants", {"grid": {**STUDY["grid"], "column.gate.speed": [1.0]},
                                  "variants": [{"name": "v", "spacing": 0.01}]}, ["column.gate.speed", "variants"]),
    ("a variant setting e0", {"variants": [{"name": "v", "set": {"material.parameters.initial_void_ratio": 0.8}}]},
     ["initial_void_ratio", "grid's own axes"]),
])
def test_bad_dotted_study_keys(label, changes, words):
    from sphsand.study import load_study

    with pytest.raises(ConfigError) as err:
        load_study({**copy.deepcopy(STUDY), **changes})
    for w in words:
        assert w in str(err.value), (label, str(err.value))


def test_dotted_keys_make_one_variant_per_combination():
    from sphsand.study import grid_points, grid_scene, load_study

    study = load_study({**STUDY, "grid": {**STUDY["grid"], "column.base.condition": ["coulomb"],
                                          "column.base.friction": [0.2, 0.4]}})
    names = [v["name"] for v in study["variants"]]
    assert names == ["column.base.condition-coulomb_column.base.friction-0.2",
                     "column.base.condition-coulomb_column.base.friction-0.4"]
    assert len(grid_points(study)) == 2
    assert grid_scene(study, 0.5, 0.95, names[1])["column"]["base"] == {"condition": "coulomb", "friction": 0.4}


def test_the_scene_reference_page_is_current():
    """docs/scenes.md is what docs/make_scenes.py writes from the schema and the templates."""
    import sys
    from pathlib import Path

    docs = Path(__file__).resolve().parents[1] / "docs"
    sys.path.insert(0, str(docs))
    try:
        import make_scenes
    finally:
        sys.path.pop(0)
    assert make_scenes.PAGE.read_text() == make_scenes.render(), "stale: run python docs/make_scenes.py"


def test_every_shipped_scene_resolves():
    from pathlib import Path

    for path in sorted((Path(__file__).resolve().parents[1] / "studies" / "scenes").glob("*.yaml")):
        scene = resolve(path)
        assert scene.derived["n_particles"] > 0, path


def test_the_schemas_wall_conditions_are_the_engines():
    """Every condition a scene may name is a policy type of the engine (wall_conditions.hpp), and a
    custom wall may name every one of them: a condition added on one side only fails here."""
    from sphsand import _core
    from sphsand.config import scene_schema

    defs = scene_schema()["$defs"]
    assert sorted(defs["wall"]["properties"]["condition"]["enum"]) == sorted(_core.wall_conditions)
    for boundary in ("base", "side_walls"):  # the templates' boundaries: the engine's conditions
        assert sorted(defs[boundary]["properties"]["condition"]["enum"]) == sorted(_core.wall_conditions)

"""docs/develop.md's recipes for extending the package, followed with throwaway extensions: an
output variable is one entry of sphsand.outputs and its probe, a scene template one module with
its registry entry and its schema block, a study axis a dotted key. Each is added here for the
test alone (monkeypatched, undone afterwards) and touches nothing else; if a recipe needs one
more file, the test fails. (A model and a wall condition are C++: tests/test_extending_engine.py
follows their recipes in a copy of the tree that it builds, under `make test-slow`.)"""

import copy
import types

import numpy as np
import pytest

import sphsand
from sphsand import config, outputs, probes, templates
from sphsand.templates import layout

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

MATERIAL = {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}


def test_an_output_variable_is_one_entry_and_its_probe(monkeypatch, tmp_path):
    speed = outputs.Variable("mean_speed", "m/s", "mean speed of the material", "series", "t_axis")
    monkeypatch.setitem(outputs.VARIABLES, speed.name, speed)
    base_probe = probes.BaseProbe.__call__

    def probe(self, sim):
        out = base_probe(self, sim)
        out["mean_speed"] = float(np.linalg.norm(np.asarray(sim.velocity), axis=1).mean())
        return out

    monkeypatch.setattr(probes.BaseProbe, "__call__", probe)
    scene = {"scene": "column", "spacing": 0.0125, "material": MATERIAL, "column": {"aspect_ratio": 1.0},
             "run": {"t_end": 0.02, "output_interval": 0.01, "geostatic": {"max_time": 0.02}}}
    ds = sphsand.run(scene, out=tmp_path / "run.nc")
    assert ds.mean_speed.dims == ("t",)
    assert ds.mean_speed.attrs["units"] == "m/s" and ds.mean_speed.attrs["long_name"] == speed.long_name
    assert float(ds.mean_speed[-1]) > 0  # the column is moving at 0.02 s
    assert "mean_speed" in outputs.on_t_axis()  # collapse.nc takes it onto its common t axis


def _pond_template():
    """A throwaway template: a block of sand `length` x `height` on the base, between the back wall
    and a gate removed at the release (the column's geometry by other keys)."""

    def expand(config_, material, dim):
        block = config_["pond"]
        base = layout.boundary(block, "base", "pond", material.plate_friction)
        return layout.Layout(length=block["length"], height=block["height"], reference_length=block["length"],
                             initial_height=block["height"], runout_room=1.0, base=base,
                             sides={"condition": "free_slip"}, wall_friction=material.plate_friction,
                             moving_wall=layout.MovingWall("gate", "remove"))

    return types.SimpleNamespace(
        NAME="pond", GRID_KEY="height", FINAL_FIGURE="fig11_final_runout_height", DEFAULTS={},
        checks=lambda raw: None, expand=expand,
        set_grid_point=lambda scene, a: scene.setdefault("pond", {}).update(height=0.1 * a),
        grid_point=lambda scene: scene["pond"]["height"] / scene["pond"]["length"],
        reference_length=lambda block: block["length"],
        cost_shape=lambda block, dx, aspect=None: (block["length"] * block["height"] / dx**2, block["length"], 1.0),
        cli_block=lambda a: {"height": 0.1 * a})


def test_a_template_is_one_module_its_registry_entry_and_its_schema_block(monkeypatch):
    schema = config.scene_schema()
    monkeypatch.setitem(templates.TEMPLATES, "pond", _pond_template())
    monkeypatch.setitem(schema["properties"], "scene", {**schema["properties"]["scene"],
                                                        "enum": [*schema["properties"]["scene"]["enum"], "pond"]})
    monkeypatch.setitem(schema["properties"], "pond", {"$ref": "#/$defs/pond"})
    monkeypatch.setitem(schema["$defs"], "pond", {
        "type": "object", "additionalProperties": False,
        "properties": {"length": {"type": "number", "exclusiveMinimum": 0, "default": 0.1},
                       "height": {"type": "number", "exclusiveMinimum": 0, "default": 0.05},
                       "base": {"$ref": "#/$defs/base"}}})
    scene = sphsand.resolve({"scene": "pond", "spacing": 0.01, "material": MATERIAL, "pond": {"height": 0.04}})
    assert scene.derived["n_particles"] == 10 * 4
    assert [w["name"] for w in scene.derived["walls"]] == ["base", "back", "gate"]
    assert scene.extras["geometry"]["di"] == 0.1 and scene.extras["geometry"]["hi"] == pytest.approx(0.04)
    assert scene.config["pond"] == {"height": 0.04, "length": 0.1, "base": {"condition": "no_slip"}}
    with pytest.raises(config.ConfigError, match="depth.*in pond"):  # its block is checked like any other
        sphsand.resolve({"scene": "pond", "spacing": 0.01, "material": MATERIAL, "pond": {"depth": 0.04}})


def test_a_study_axis_is_a_dotted_key():
    from sphsand.study import grid_points, grid_scene, load_study

    study = load_study({"name": "axis", "scene": {"scene": "column", "spacing": 0.0125, "material": copy.deepcopy(MATERIAL)},
                        "grid": {"aspect_ratio": [1.0], "e0": [0.95], "column.gate.speed": [0.5, 2.0],
                                 "column.gate.mode": ["lift"]}, "threads": 1})
    variants = [name for *_, name in grid_points(study).values()]
    speeds = {grid_scene(study, 1.0, 0.95, v)["column"]["gate"]["speed"] for v in variants}
    assert speeds == {0.5, 2.0}

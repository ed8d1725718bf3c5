"""A constitutive model is one header plus its schema entry (core/include/sphsand/models/model.hpp,
docs/models.md): the engine's list of models and parameters and the schema entries agree, and
the model's own checks and properties reach the scene through that one path."""

import math
from pathlib import Path

import pytest

from sphsand import _core
from sphsand.config import ConfigError, model_schemas
from sphsand.materials import model_defaults, resolve_material

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "core" / "include" / "sphsand" / "models"


def test_the_engine_builds_every_model_header_and_each_has_its_schema_entry():
    headers = sorted(p.stem for p in MODELS.glob("*.hpp") if p.stem not in ("model", "registry"))
    assert sorted(_core.model_parameters()) == headers
    assert sorted(model_schemas()) == headers


@pytest.mark.parametrize("name", sorted(_core.model_parameters()))
def test_the_schema_entry_names_exactly_the_parameters_of_the_struct(name):
    entry = model_schemas()[name]
    assert entry.get("additionalProperties") is False
    assert list(entry["properties"]) == list(_core.model_parameters()[name])
    for key, spec in entry["properties"].items():
        assert spec.get("description") and spec.get("unit"), f"{name}.{key}: a description and a unit"


def _material(model, parameters, density=2000.0):
    return resolve_material({"material": {"model": model, "parameters": parameters, "density": density}})


def test_the_defaults_come_from_the_schema_entry_and_a_set_or_the_scene_overrides_them():
    assert model_defaults("simsand")["min_pressure"] == 100.0
    mat = resolve_material({"material": {"model": "simsand", "set": "toyoura", "parameters": {"min_pressure": 50.0, "initial_void_ratio": 0.9}}})
    assert mat.parameters["min_pressure"] == 50.0
    assert mat.parameters["max_iterations"] == model_defaults("simsand")["max_iterations"]


def test_the_model_owns_k0_and_its_friction_angle():
    elastic = _material("linear_elastic", {"youngs_modulus": 1e7, "poisson_ratio": 0.25})
    assert elastic.critical_friction_angle == 0.0
    assert elastic.at_rest_coefficient == pytest.approx(0.25 / 0.75, rel=1e-15)
    dp = _material("drucker_prager", {"youngs_modulus": 1e7, "poisson_ratio": 0.3, "friction_angle": 30.0})
    assert dp.critical_friction_angle == 30.0
    assert dp.at_rest_coefficient == pytest.approx(0.5, rel=1e-14)
    sand = resolve_material({"material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}}})
    phi = sand.parameters["friction_angle_cs"]
    assert sand.at_rest_coefficient == 1.0 - math.sin(math.radians(phi))  # the same bits as Jaky in Python


@pytest.mark.parametrize("model, parameters, words", [
    ("drucker_prager", {"youngs_modulus": 1e7, "poisson_ratio": 0.3, "friction_angle": 20.0, "dilatancy_angle": 25.0},
     ["material.parameters.dilatancy_angle = 25", "friction_angle = 20"]),
    ("simsand", {"initial_void_ratio": 1.7}, ["material.parameters.initial_void_ratio = 1.7", "[0.3, 1.6]"]),
])
def test_a_models_own_check_names_the_key_the_value_and_what_is_allowed(model, parameters, words):
    block = {"model": model, "parameters": parameters, "density": 2000.0}
    if model == "simsand":
        block = {"model": model, "set": "toyoura", "parameters": parameters}
    with pytest.raises(ConfigError) as info:
        resolve_material({"material": block})
    for word in words:
        assert word in str(info.value)

"""A custom scene is first-class: it can ask for the geostatic initial stress, the geostatic
stage, the rest stop and a runout/height probe, and a template written out as the custom scene it
expands into (`sphsand template column --custom`) runs exactly as the template does."""

import copy

import numpy as np
import pytest

from sphsand import ConfigError, record, resolve, runner
from sphsand.scenes import as_custom

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

COLUMN = {"scene": "column", "spacing": 0.0125, "column": {"aspect_ratio": 1.0},
          "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.85}},
          "run": {"t_end": 0.1, "output_interval": 0.01, "geostatic": {"max_time": 0.2}}}


def _run(scene):
    return record.build(runner.run(resolve(scene), threads=1))


def test_a_template_as_its_custom_scene_runs_bitwise_the_same():
    custom = as_custom(COLUMN)
    assert custom["scene"] == "custom" and {"bodies", "walls", "geostatic_stress", "probe"} <= set(custom)
    assert custom["run"]["rest"]["hold_time"] > 0 and custom["run"]["geostatic"]["max_time"] == 0.2
    a, b = _run(COLUMN), _run(custom)
    assert a.sizes["t"] == b.sizes["t"] > 5
    for name in ("runout", "height", "kinetic_energy", "work_friction"):
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    assert float(b.runout_final) > 0.05 and float(b.height_final) < 1.0  # it moved


def test_a_mirrored_custom_column_runs_out_to_minus_x():
    """The column flowing towards -x (walls, gate and probe mirrored) gives the same runout and
    height as the original up to round-off: the probe's flow axis and origin are honoured."""
    custom = as_custom(COLUMN)
    mirror = copy.deepcopy(custom)
    for body in mirror["bodies"]:
        lo, hi = body["box"]["lower"], body["box"]["upper"]
        body["box"] = {"lower": [-hi[0], lo[1]], "upper": [-lo[0], hi[1]]}
    for wall in mirror["walls"]:
        wall["normal"][0] *= -1
        wall["span"] = [[-wall["span"][0][0], wall["span"][0][1]], [-wall["span"][1][0], wall["span"][1][1]]]
        wall["velocity"] = [-wall.get("velocity", [0.0, 0.0])[0], wall.get("velocity", [0.0, 0.0])[1]]
    lo, hi = mirror["domain"]["lower"], mirror["domain"]["upper"]
    mirror["domain"] = {"lower": [-hi[0], lo[1]], "upper": [-lo[0], hi[1]]}
    mirror["probe"].update(flow_axis="-x", origin=[0.0, 0.0])
    a, b = _run(custom), _run(mirror)
    np.testing.assert_allclose(b.runout.values, a.runout.values, rtol=0, atol=0.02)
    np.testing.assert_allclose(b.height.values, a.height.values, rtol=0, atol=0.02)
    assert float(b.runout_final) > 0.05


def test_custom_geostatic_stress_is_the_k0_state():
    custom = as_custom(COLUMN)
    custom["geostatic_stress"] = {"k0": 0.4}  # the surface defaults to the top of the body
    scene = resolve(custom)
    z = scene.engine["positions"][:, 1]
    rho, g = scene.engine["density"], 9.81
    sv = -rho * g * (0.1 - z)
    np.testing.assert_allclose(scene.engine["stresses"][:, 1], sv, rtol=1e-12)
    np.testing.assert_allclose(scene.engine["stresses"][:, 0], 0.4 * sv, rtol=1e-12)
    np.testing.assert_allclose(scene.engine["stresses"][:, 2], 0.4 * sv, rtol=1e-12)
    assert np.all(scene.engine["stresses"][:, 3:] == 0)


@pytest.mark.parametrize("change, words", [
    (lambda s: s.update(column={"aspect_ratio": 2.0}), ["column block", "ignored"]),
    (lambda s: s["probe"].update(flow_axis="y"), ["flow_axis", "2D"]),
    (lambda s: s["geostatic_stress"].update(surface=0.05), ["surface", "below the top"]),
    (lambda s: s.update(gravity=[-9.81, 0.0]), ["gravity", "vertical"]),
    (lambda s: s["probe"].pop("reference_length"), ["reference_length"]),
])
def test_custom_scene_refusals(change, words):
    custom = as_custom(COLUMN)
    change(custom)
    with pytest.raises(ConfigError) as err:
        resolve(custom)
    for w in words:
        assert w in str(err.value), str(err.value)


def test_template_refuses_custom_only_blocks():
    with pytest.raises(ConfigError, match="probe cannot be given with scene = 'column'"):
        resolve({**COLUMN, "probe": {"reference_length": 0.1}})


def test_a_template_is_checked_before_it_is_expanded_also_as_a_custom_scene():
    """One path for every scene: the checks of what is given run before the expansion, so
    `as_custom` refuses what `resolve` refuses."""
    scene = {**COLUMN, "numerics": {"time_step": 1e-6, "cfl": 0.3}}
    for build in (as_custom, resolve):
        with pytest.raises(ConfigError, match="numerics.time_step = 1e-06 .* contradicts numerics.cfl"):
            build(scene)


def test_a_material_set_of_ones_own_from_yaml(tmp_path, monkeypatch):
    """A named sand is data: a set file with the same keys as the built-in ones gives the same
    scene as the built-in set it copies; a bad set file is refused with its key."""
    from importlib import resources

    text = resources.files("sphsand").joinpath("material_sets/toyoura.yaml").read_text()
    (tmp_path / "my_sand.yaml").write_text(text)
    (tmp_path / "bad_sand.yaml").write_text(text.replace("csl_xi: 0.365", "csl_ksi: 0.365"))
    monkeypatch.chdir(tmp_path)
    mine = resolve({**COLUMN, "material": {**COLUMN["material"], "set": "my_sand.yaml"}})
    builtin = resolve(COLUMN)
    assert mine.engine["model"] == builtin.engine["model"]
    with pytest.raises(ConfigError, match="material set 'bad_sand.yaml': unknown key.*'csl_ksi'"):
        resolve({**COLUMN, "material": {**COLUMN["material"], "set": "bad_sand.yaml"}})
    with pytest.raises(ConfigError, match="not a known set; allowed: bui2008_aluminium, toyoura"):
        resolve({**COLUMN, "material": {**COLUMN["material"], "set": "toyora"}})
    with pytest.raises(ConfigError, match="does not exist"):
        resolve({**COLUMN, "material": {**COLUMN["material"], "set": "missing.yaml"}})

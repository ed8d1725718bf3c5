"""The table of output variables (sphsand.outputs) against what the probes measure, what a record
holds and what docs/outputs.md says."""

from pathlib import Path

import pytest

from sphsand import outputs, record, resolve, runner
from sphsand.probes import for_scene
from sphsand.simulation import Simulation

pytestmark = pytest.mark.unit

COLUMN = {"scene": "column", "spacing": 0.01, "column": {"aspect_ratio": 0.5},
          "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}},
          "run": {"t_end": 0.01, "output_interval": 0.005}, "output": {"snapshots": [0.0]}}


def test_the_docs_table_is_the_tables():
    page = Path(__file__).resolve().parents[1] / "docs" / "outputs.md"
    text = page.read_text()
    written = text.split(outputs.BEGIN, 1)[1].split(outputs.END, 1)[0]
    assert written == "\n" + outputs.markdown(), "stale: run python -m sphsand.outputs docs/outputs.md"


def test_the_probe_measures_the_tables_series_and_nothing_else():
    scene = resolve(COLUMN)
    measured = set(for_scene(scene)(Simulation(scene)))
    assert measured == {v.name for v in outputs.of_kind("series")}
    assert set(outputs.on_t_axis()) <= measured
    assert {f"{name}_final" for name in outputs.FINAL_OF} == set(outputs.finals())


def test_every_variable_of_a_record_comes_from_the_table():
    ds = record.build(runner.run(resolve(COLUMN)))
    extras = {"snapshot_t"}  # a coordinate of the snapshots, described in the prose below the table
    for name, var in ds.data_vars.items():
        if name in extras:
            continue
        assert name in outputs.VARIABLES, f"{name} is not in sphsand.outputs"
        want = outputs.attrs(name)
        assert (var.attrs["units"], var.attrs["long_name"]) == (want["units"], want["long_name"]), name
    assert set(outputs.finals()) <= set(ds.data_vars)

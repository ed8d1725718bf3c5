"""The runner's state and its stop rule, without the engine (sphsand.run_state)."""

import json

import pytest

from sphsand.run_state import RunState, Series, stop_reason

pytestmark = pytest.mark.unit

RUN = {"max_steps": 1000, "t_end": 2.0, "rest": {"fraction": 1e-4, "hold_time": 0.1}}


def at(time, kinetic, potential=50.0, steps=10):
    return {"time": time, "steps": steps, "kinetic_energy": kinetic, "potential_energy": potential}


def walk(samples, run=RUN, release=100.0):
    """Feeds samples to the rule as the runner does; returns (reason, the time it stopped)."""
    state = RunState(release_potential_energy=release)
    for values in samples:
        reason, state.quiet_since = stop_reason(state, values, run)
        if reason is not None:
            return reason, values["time"]
    return None, None


def test_rest_needs_the_hold_time_below_the_threshold():
    # released 50 J: the threshold is 5e-3 J
    quiet = [at(0.05 * k, 1e-3) for k in range(1, 10)]
    assert walk(quiet) == ("rest", pytest.approx(0.15))  # quiet from 0.05 s, held 0.1 s at 0.15 s


def test_a_burst_of_motion_restarts_the_hold():
    samples = [at(0.05, 1e-3), at(0.10, 1e-3), at(0.12, 1.0)] + [at(0.15 + 0.05 * k, 1e-3) for k in range(4)]
    assert walk(samples) == ("rest", pytest.approx(0.25))


def test_no_rest_before_any_energy_is_released():
    """A column at rest before it falls (potential energy at or above its release value) is not
    at rest: the rule waits, and the timer is not started."""
    state = RunState(release_potential_energy=100.0)
    reason, quiet = stop_reason(state, at(0.5, 0.0, potential=100.0), RUN)
    assert (reason, quiet) == (None, None)
    assert walk([at(0.05 * k, 0.0, potential=100.0) for k in range(1, 30)]) == (None, None)


def test_the_step_budget_and_t_end_stop_the_run():
    assert stop_reason(RunState(release_potential_energy=100.0), at(0.1, 1.0, steps=1000), RUN)[0] == "max_steps"
    assert stop_reason(RunState(release_potential_energy=100.0), at(2.0 - 1e-13, 1.0), RUN)[0] == "t_end"
    # at rest on the last output time: rest wins over t_end
    state = RunState(release_potential_energy=100.0, quiet_since=1.8)
    assert stop_reason(state, at(2.0, 1e-3), RUN)[0] == "rest"
    # without a rest block only the budget and t_end stop a run
    still = {k: v for k, v in RUN.items() if k != "rest"}
    assert walk([at(0.05 * k, 0.0) for k in range(1, 41)], run=still) == ("t_end", pytest.approx(2.0))


def test_the_rule_does_not_change_the_state():
    state = RunState(release_potential_energy=100.0, quiet_since=None, outputs_done=4)
    before = json.dumps(state.to_json())
    stop_reason(state, at(0.3, 1e-3), RUN)
    assert json.dumps(state.to_json()) == before


def test_the_state_survives_its_json_form_and_reads_the_older_form():
    series = Series()
    series.add(0.0, kinetic_energy=0.0, potential_energy=3.5)
    series.add(0.01, kinetic_energy=0.25, potential_energy=3.25)
    state = RunState(series=series, geostatic={"converged": True, "steps": 12}, outputs_done=1,
                     quiet_since=None, release_potential_energy=3.5, wall_time=1.5)
    again = RunState.from_json(json.loads(json.dumps(state.to_json())))
    assert again == state
    older = {"series_t": [0.0], "series": {"kinetic_energy": [0.0]}, "geostatic": {}, "k": 7,
             "quiet_since": 0.4, "release_pe": 2.0, "wall_time": 3.0}
    read = RunState.from_json(older, snapshots=[{"time": 0.0}])
    assert (read.outputs_done, read.quiet_since, read.release_potential_energy, read.stopped) == (7, 0.4, 2.0, None)
    assert read.snapshots == [{"time": 0.0}] and read.series.t == [0.0]

"""Property tests (Hypothesis): whatever the input, a failure is a ValueError or our own error.

Fuzzed: the config loader (a TOML text, a parsed mapping, a run's ``config.json``), the
``--param NAME=VALUE`` parser with the spec's checks behind it, and the simulator's inputs
(time steps, reset states, torque commands, step counts). An input may be accepted; what may
not happen is a TypeError, KeyError, OverflowError, MemoryError or a hang.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from biped.dynamics.simulator import SimulationDiverged, Simulator
from biped.experiments.config_file import config_from_mapping, read_config_file
from biped.experiments.replay import parse_run_config
from biped.robots import M2Spec, SpringFlamingoSpec, parse_params, vary
from biped.tasks.twrl_config import TWRLConfig

FIELDS = [f.name for f in dataclasses.fields(TWRLConfig)]
# Derandomized: the same examples every run, so a test that passes today passes in CI (a new
# failure is found by raising max_examples or changing the strategies, on purpose).
PROFILE = settings(
    max_examples=150,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)

numbers = st.one_of(
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 1, -1, 0.5, 2**63, 1e308, -0.0]),
)
scalars = st.one_of(numbers, st.booleans(), st.none(), st.text(max_size=12))
values = st.one_of(
    scalars,
    st.lists(scalars, max_size=4),
    st.lists(st.integers(min_value=0, max_value=10**6), min_size=3, max_size=3),
    st.dictionaries(st.text(max_size=5), scalars, max_size=2),
)
# Mostly the config's own keys (so the values reach the checks), sometimes another.
keys = st.one_of(st.sampled_from([*FIELDS, "seed"]), st.text(max_size=10))
mappings = st.dictionaries(keys, values, max_size=6)


def _accepted_or_value_error(call, *args) -> None:
    try:
        call(*args)
    except ValueError:
        pass


@PROFILE
@given(mappings)
def test_the_config_loader_fails_only_with_value_errors(data):
    _accepted_or_value_error(config_from_mapping, data, "fuzz.toml")


@PROFILE
@given(st.one_of(mappings, values, st.dictionaries(st.sampled_from(["seed", "config"]), values)))
def test_a_runs_config_json_fails_only_with_value_errors(data):
    _accepted_or_value_error(parse_run_config, data, "config.json")
    _accepted_or_value_error(parse_run_config, {"seed": 0, "config": data}, "config.json")


@PROFILE
@given(st.one_of(st.text(max_size=80), st.binary(max_size=80).map(lambda b: b.decode("latin-1"))))
def test_any_toml_text_fails_only_with_value_errors(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("toml") / "fuzz.toml"
    path.write_text(text, encoding="utf-8", errors="surrogateescape")
    _accepted_or_value_error(read_config_file, path)


def _value_texts():
    plain = st.one_of(
        numbers.map(str), st.text(max_size=8), st.sampled_from(["", "nan", "inf", "1e999", "0x1"])
    )
    triple = st.lists(plain, min_size=1, max_size=4).map(",".join)
    return st.one_of(plain, triple)


assignments = st.one_of(
    st.tuples(
        st.sampled_from([f.name for f in dataclasses.fields(M2Spec)]), _value_texts()
    ).map("=".join),
    st.text(max_size=20),
)


@PROFILE
@given(st.sampled_from([SpringFlamingoSpec(), M2Spec()]), st.lists(assignments, max_size=4))
def test_param_parsing_and_the_specs_fail_only_with_value_errors(spec, texts):
    try:
        changed = vary(spec, **parse_params(spec, texts))
    except ValueError:
        return
    # An accepted spec is a physical one: finite, positive masses and lengths.
    assert changed.thigh_mass_kg > 0 and math.isfinite(changed.thigh_length_m)


@pytest.fixture(scope="module")
def simulators(spring_flamingo, m2):
    return {"spring-flamingo": Simulator(spring_flamingo), "m2": Simulator(m2)}


arrays = st.one_of(
    st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), max_size=20),
    st.lists(st.floats(min_value=-3.0, max_value=3.0), min_size=6, max_size=19),
    st.text(max_size=5),
    st.none(),
)


@PROFILE
@given(
    st.sampled_from(["spring-flamingo", "m2"]),
    st.one_of(numbers, st.text(max_size=3)),
    st.one_of(numbers, st.text(max_size=3)),
    st.one_of(numbers, st.text(max_size=3)),
)
def test_the_simulators_time_steps_fail_only_with_value_errors(
    simulators, name, dt_s, control_period_s, actuator_lag_s
):
    robot = simulators[name].robot
    _accepted_or_value_error(
        lambda: Simulator(
            robot, dt_s=dt_s, control_period_s=control_period_s, actuator_lag_s=actuator_lag_s
        )
    )


def _near_neutral(sim, offsets):
    """A reset state near the neutral posture (so some examples pass the checks and step)."""
    q = sim.robot.neutral_configuration()
    n = min(len(offsets), q.size)
    q[:n] += np.asarray(offsets[:n]) * 0.1
    return q


@PROFILE
@given(
    st.sampled_from(["spring-flamingo", "m2"]),
    arrays,
    arrays,
    st.lists(st.floats(min_value=-3.0, max_value=3.0), max_size=9),
    st.one_of(arrays, st.lists(st.floats(width=64), min_size=3, max_size=12)),
    st.one_of(
        st.none(),
        st.integers(min_value=-3, max_value=40),
        st.sampled_from([10**7, 2**63, 2.0, float("nan"), "3"]),
        st.booleans(),
    ),
)
def test_the_simulators_inputs_fail_only_with_value_errors_or_divergence(
    simulators, name, q, v, offsets, tau, n_steps
):
    sim = simulators[name]
    for state in (q, _near_neutral(sim, offsets)):
        try:
            sim.reset(state, v if state is q else None)
        except ValueError:
            continue
        tau_cmd = np.zeros(len(sim.robot.actuated_joints)) if tau is None else tau
        try:
            for _ in range(3):
                sim.step(tau_cmd, n_steps)
        except (ValueError, SimulationDiverged):
            pass
        else:
            assert np.all(np.isfinite(sim.q)) and np.all(np.isfinite(sim.v))


@PROFILE
@given(
    st.sampled_from(["spring-flamingo", "m2"]),
    st.one_of(st.sampled_from(["body", "left_thigh", "right_foot"]), st.text(max_size=6)),
    st.one_of(arrays, st.lists(st.floats(min_value=-1e3, max_value=1e3), min_size=3, max_size=3)),
    st.one_of(numbers, st.text(max_size=3)),
    st.one_of(numbers, st.sampled_from([0.1, 0.0005, 1e-3]), st.text(max_size=3)),
)
def test_external_forces_fail_only_with_value_errors_or_divergence(
    simulators, name, body, force_n, start_s, duration_s
):
    sim = simulators[name]
    sim.reset(sim.robot.neutral_configuration())
    try:
        sim.add_external_force(body, force_n, start_s, duration_s)
        for _ in range(3):
            sim.step(np.zeros(len(sim.robot.actuated_joints)))
    except (ValueError, SimulationDiverged):
        pass

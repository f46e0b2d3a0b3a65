"""TOML config files: the shipped protocols load, round trips are exact, bad files say why."""

from pathlib import Path

import pytest

from biped.experiments.config_file import config_to_toml, read_config_file
from biped.experiments.protocols import heavy_legged_params, protocol_variants
from biped.tasks.twrl_config import TWRLConfig

CONFIGS = Path(__file__).parent.parent.parent / "examples" / "configs"


def test_every_shipped_config_loads():
    files = sorted(CONFIGS.glob("*.toml"))
    assert len(files) >= 8
    for path in files:
        config, seed = read_config_file(path)
        assert isinstance(config, TWRLConfig) and seed == 0


def test_shipped_configs_are_the_protocols():
    assert (
        read_config_file(CONFIGS / "fig4_no_ankle_control.toml")[0]
        == dict(protocol_variants("ankle"))["no ankle control"]
    )
    assert read_config_file(CONFIGS / "fig5_random_start.toml")[0].random_start
    heavy = read_config_file(CONFIGS / "generality_heavy_legs.toml")[0]
    assert heavy.robot_params == heavy_legged_params()
    assert (
        read_config_file(CONFIGS / "random_slopes_local_slope.toml")[0]
        == dict(protocol_variants("terrain-knowledge-slopes"))["local slope"]
    )


def test_round_trip_is_exact(tmp_path):
    config = TWRLConfig(approximator="grbf", learn="both", alpha=0.3, robot_params=("a=1",))
    path = tmp_path / "run.toml"
    path.write_text(config_to_toml(config, seed=7, comment="a test"))
    assert read_config_file(path) == (config, 7)


@pytest.mark.parametrize(
    "text, message",
    [
        ('aproximator = "cmac"\n', "unknown key 'aproximator'"),
        ('approximator = "svm"\n', "approximator"),
        ("alpha = -1.0\n", "alpha"),
        ('engine = "bullet"\n', "engine must be one of ours, mujoco, got 'bullet'"),
        ("seed = -3\n", "seed must be a non-negative integer"),
        ("alpha = = 1\n", "not valid TOML"),
    ],
)
def test_bad_files_name_the_problem(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=message) as info:
        read_config_file(path)
    assert str(path) in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        read_config_file(tmp_path / "nope.toml")

"""Every command through a table of bad inputs: one line naming the culprit, never a traceback.

Bad input (an option, a parameter, a config field, a corrupt or foreign file, a robot whose
simulation diverges) exits with status 2; a file that cannot be written, with status 1. Each row
is ``(argv, code, words)``: ``argv`` may hold ``{tmp}`` for the table's directory of bad files,
and every one of ``words`` must appear in the error line.
"""

import json
import shutil

import numpy as np
import pytest

from biped.cli import main

SF = "spring-flamingo"
# A foot of 1 g with a tiny inertia: legal parameters, refused by every Simulator (its feet would
# chatter on the ground) and, with that guard lifted, a simulation that blows up within ms.
DIVERGING = ["--param", "foot_mass_kg=0.001", "--param", "foot_inertia_kgm2=1e-7"]
DIVERGING_M2 = ["--param", "foot_mass_kg=0.001", "--param", "foot_inertia_kgm2=1e-8,1e-8,1e-8"]

TABLE = [
    # -- robot parameters (info builds the robot; every robot command shares the checks)
    (["info", SF, "--param", "thigh_mass_kg=1", "--param", "thigh_mass_kg=2"], 2,
     ["thigh_mass_kg", "twice"]),
    (["info", SF, "--param", "wing_m=1"], 2, ["'wing_m'"]),
    (["info", SF, "--param", "thigh_mass_kg=nan"], 2, ["thigh_mass_kg"]),
    (["info", SF, "--param", "thigh_mass_kg=inf"], 2, ["thigh_mass_kg"]),
    (["info", SF, "--param", "thigh_mass_kg=1e-9"], 2, ["thigh_mass_kg", "[0.001, 100] kg"]),
    (["info", SF, "--param", "body_mass_kg=1e-9"], 2, ["body_mass_kg", "[0.5, 500] kg"]),
    (["info", SF, "--param", "thigh_length_m=1e6"], 2, ["thigh_length_m", "[0.05, 2] m"]),
    (["info", SF, "--param", "thigh_com_below_hip_m=1.5"], 2,
     ["thigh_com_below_hip_m", "outside its link", "thigh_length_m"]),
    (["info", SF, "--param", "foot_com_ahead_of_ankle_m=0.3"], 2,
     ["foot_com_ahead_of_ankle_m", "toe_ahead_of_ankle_m"]),
    (["info", SF, "--param", "foot_inertia_kgm2=10"], 2, ["foot_inertia_kgm2", "foot_mass_kg"]),
    (["info", SF, "--param", "body_inertia_kgm2=1e-12"], 2, ["body_inertia_kgm2"]),
    (["info", SF, "--param", "hip_torque_limit_nm=1e9"], 2, ["hip_torque_limit_nm"]),
    (["info", SF, "--param", "knee_stop_stiffness_nm_per_rad=-1"], 2,
     ["knee_stop_stiffness_nm_per_rad"]),
    (["info", SF, "--param", "leg_lateral_offset_m=50"], 2, ["leg_lateral_offset_m"]),
    (["info", SF, "--param", "thigh_mass_kg"], 2, ["NAME=VALUE"]),
    (["info", SF, "--param", "=3"], 2, ["NAME=VALUE"]),
    (["info", "m2", "--param", "thigh_inertia_kgm2=0.01,0.01"], 2, ["thigh_inertia_kgm2"]),
    (["info", "m2", "--param", "thigh_inertia_kgm2=0.01,0.01,0.05"], 2,
     ["thigh_inertia_kgm2", "triangle"]),
    (["info", "m2", "--param", "thigh_com_lateral_m=0.3"], 2, ["thigh_com_lateral_m"]),
    (["info", "m2", "--param", "gimbal_inertia_kgm2=1,1,1"], 2, ["gimbal_inertia_kgm2"]),
    (["info", "atlas"], 2, ["'atlas'"]),
    # -- export
    (["export", "m2", "--format", "mjcf", "-o", "{tmp}/x.urdf"], 2, ["--output", ".xml"]),
    (["export", "m2", "--format", "urdf", "-o", "{tmp}/x.xml"], 2, ["--output", ".urdf"]),
    (["export", "m2", "--format", "urdf", "-o", "{tmp}/x"], 2, ["--output", ".urdf"]),
    (["export", "m2", "--format", "urdf", "-o", "/no/such/dir/m2.urdf"], 1, ["/no/such/dir"]),
    (["export", "m2", "--format", "sdf", "-o", "{tmp}/x.sdf"], 2, ["--format"]),
    # -- simulate
    (["simulate", SF, "--duration", "inf"], 2, ["--duration", "(0, 3600] s"]),
    (["simulate", SF, "--duration", "nan"], 2, ["--duration"]),
    (["simulate", SF, "--duration", "-1"], 2, ["--duration"]),
    (["simulate", SF, "--duration", "0"], 2, ["--duration"]),
    (["simulate", SF, "--duration", "1e9"], 2, ["--duration"]),
    (["simulate", SF, "--duration", "two"], 2, ["--duration"]),
    (["simulate", SF, "--hold", "nan"], 2, ["--hold"]),
    (["simulate", SF, "--hold", "5"], 2, ["--hold"]),
    (["simulate", SF, "--hold", "-1"], 2, ["--hold"]),
    (["simulate", SF, *DIVERGING], 2, ["feet of 'spring-flamingo' rock", "foot_inertia_kgm2"]),
    (["simulate", "m2", *DIVERGING_M2], 2, ["feet of 'm2' rock on the ground"]),
    # -- walk
    (["walk", SF, "--speed", "0"], 2, ["--speed", "(0, 2] m/s"]),
    (["walk", SF, "--speed", "-1"], 2, ["--speed"]),
    (["walk", SF, "--speed", "nan"], 2, ["--speed"]),
    (["walk", SF, "--speed", "inf"], 2, ["--speed"]),
    (["walk", SF, "--speed", "50"], 2, ["--speed"]),
    (["walk", SF, "--duration", "inf"], 2, ["--duration"]),
    (["walk", SF, "--duration", "nan"], 2, ["--duration"]),
    (["walk", SF, "--controller", "magic"], 2, ["--controller"]),
    (["walk", SF, "--controller", "learned"], 2, ["--agent PATH"]),
    (["walk", SF, "--agent", "{tmp}/run_ok"], 2, ["--agent goes with --controller learned"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/none.npz"], 2,
     ["--agent", "no such checkpoint"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/empty.npz"], 2,
     ["empty.npz", "not a readable .npz"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/truncated.npz"], 2,
     ["truncated.npz", "not a readable .npz"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/random.npz"], 2,
     ["random.npz", "pickles, never loaded"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/foreign.npz"], 2,
     ["foreign.npz", "not a checkpoint"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/objects.npz"], 2,
     ["objects.npz", "pickles"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/single.npy"], 2,
     ["single.npy", "not an .npz archive"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/incomplete.npz"], 2,
     ["incomplete.npz", "not a valid checkpoint"]),
    (["walk", SF, "--controller", "learned", "--agent", "{tmp}/run_empty_checkpoint"], 2,
     ["run_empty_checkpoint/checkpoint.npz"]),
    (["walk", "m2", "--controller", "double-support"], 2, ["--controller double-support", "3D"]),
    (["walk", "m2", "--controller", "learned"], 2, ["--controller learned needs --agent"]),
    (["walk", SF, "--controller", "m2-reference"], 2, ["--controller m2-reference"]),
    (["walk", "m2", *DIVERGING_M2, "--duration", "1"], 2, ["feet of 'm2' rock"]),
    (["walk", SF, *DIVERGING, "--duration", "1"], 2, ["feet of 'spring-flamingo' rock"]),
    # -- learn: options
    (["learn", SF, "--seed", str(2**63), "--out", "{tmp}/never"], 2, ["--seed", "2**63 - 1"]),
    (["learn", SF, "--seed", "-1", "--out", "{tmp}/never"], 2, ["--seed", "non-negative"]),
    (["learn", SF, "--seed", "1.5"], 2, ["--seed"]),
    (["learn", SF, "--max-trials", "0", "--out", "{tmp}/never"], 2, ["--max-trials"]),
    (["learn", SF, "--max-trials", "-3", "--out", "{tmp}/never"], 2, ["--max-trials"]),
    (["learn", SF, "--success-trials", "0", "--out", "{tmp}/never"], 2, ["--success-trials"]),
    (["learn", SF, "--success-trials", "5", "--max-trials", "3", "--out", "{tmp}/never"], 2,
     ["success_trials", "max_trials"]),
    (["learn", SF, "--validation-courses", "-1", "--out", "{tmp}/never"], 2,
     ["validation_courses", "[0, 100]"]),
    (["learn", SF, "--validation-min-success", "0", "--out", "{tmp}/never"], 2,
     ["validation_min_success", "(0, 1]"]),
    (["learn", SF, "--initial-value", "0.5", "--out", "{tmp}/never"], 2,
     ["initial_value", "[-10, 0]"]),
    (["learn", SF, "--approximator", "svm"], 2, ["--approximator"]),
    (["learn", SF, "--param", "thigh_mass_kg=1", "--param", "thigh_mass_kg=2",
      "--out", "{tmp}/never"], 2, ["thigh_mass_kg", "twice"]),
    (["learn", SF, "--param", "thigh_length_m=1e6", "--out", "{tmp}/never"], 2,
     ["thigh_length_m"]),
    (["learn"], 2, ["ROBOT", "--config", "--resume"]),
    # -- learn: config files
    (["learn", "--config", "{tmp}/none.toml"], 2, ["none.toml", "does not exist"]),
    (["learn", "--config", "{tmp}/bad.toml"], 2, ["bad.toml", "not valid TOML"]),
    (["learn", "--config", "{tmp}/binary.toml"], 2, ["binary.toml", "not valid TOML"]),
    (["learn", "--config", "{tmp}/speed.toml"], 2, ["speed.toml", "desired_speed_mps"]),
    (["learn", "--config", "{tmp}/start_speed.toml"], 2, ["start_speed.toml", "start_speed_mps"]),
    (["learn", "--config", "{tmp}/cells.toml"], 2, ["cells.toml", "table_cells", "GiB"]),
    (["learn", "--config", "{tmp}/centres.toml"], 2, ["centres.toml", "grbf_centres", "GiB"]),
    (["learn", "--config", "{tmp}/tiles.toml"], 2, ["tiles.toml", "cmac_tile_width"]),
    (["learn", "--config", "{tmp}/grid.toml"], 2, ["grid.toml", "end_range_m", "1000 values"]),
    (["learn", "--config", "{tmp}/seed.toml"], 2, ["seed.toml", "seed", "2**63 - 1"]),
    (["learn", "--config", "{tmp}/negative_seed.toml"], 2, ["negative_seed.toml", "seed"]),
    (["learn", "--config", "{tmp}/inf.toml"], 2, ["inf.toml", "success_walk_s"]),
    (["learn", "--config", "{tmp}/long.toml"], 2, ["long.toml", "success_walk_s", "3600"]),
    (["learn", "--config", "{tmp}/nan.toml"], 2, ["nan.toml", "alpha"]),
    (["learn", "--config", "{tmp}/params.toml"], 2, ["params.toml", "robot_params"]),
    (["learn", "--config", "{tmp}/unknown.toml"], 2, ["unknown.toml", "'wings'"]),
    (["learn", "--config", "{tmp}/robot_param.toml"], 2, ["'wing_m'"]),
    (["learn", "--config", "{tmp}/string.toml"], 2, ["string.toml", "max_trials"]),
    (["learn", "--config", "{tmp}"], 1, ["{tmp}"]),
    # -- learn: run directories
    (["learn", SF, "--out", "{tmp}/foreign_dir"], 2, ["foreign_dir", "not empty", "notes.txt"]),
    (["learn", SF, "--out", "{tmp}/foreign.npz"], 2, ["foreign.npz", "is a file"]),
    (["learn", SF, "--out", "{tmp}/run_ok", "--max-trials", "1", "--seed", "5"], 2,
     ["run_ok", "another seed (0)"]),
    (["learn", SF, "--out", "{tmp}/run_ok", "--max-trials", "1", "--no-ankle-control"], 2,
     ["run_ok", "another config (ankle_control differ)"]),
    (["learn", "--resume", "{tmp}/run_ok", "--param", "thigh_mass_kg=1"], 2, ["--resume DIR"]),
    (["learn", "--resume", "{tmp}/run_ok", "--seed", "1"], 2, ["--resume DIR"]),
    (["learn", "--resume", "{tmp}/nowhere"], 2, ["nowhere", "no config.json"]),
    (["learn", "--resume", "{tmp}/foreign_dir"], 2, ["foreign_dir", "no config.json"]),
    (["learn", "--resume", "{tmp}/run_list_config"], 2,
     ["run_list_config/config.json", "not a run's config.json"]),
    (["learn", "--resume", "{tmp}/run_bad_json"], 2, ["run_bad_json/config.json", "not a JSON"]),
    (["learn", "--resume", "{tmp}/run_binary_json"], 2,
     ["run_binary_json/config.json", "not a JSON"]),
    (["learn", "--resume", "{tmp}/run_big_seed"], 2, ["run_big_seed/config.json", "seed"]),
    (["learn", "--resume", "{tmp}/run_unknown_field"], 2,
     ["run_unknown_field/config.json", "'wings'"]),
    (["learn", "--resume", "{tmp}/run_bad_field"], 2, ["run_bad_field/config.json", "alpha"]),
    (["learn", "--resume", "{tmp}/run_empty_checkpoint"], 2,
     ["run_empty_checkpoint/checkpoint.npz", "not a readable .npz"]),
    (["learn", "--resume", "{tmp}/run_truncated_checkpoint"], 2,
     ["run_truncated_checkpoint/checkpoint.npz"]),
    (["learn", "--resume", "{tmp}/run_random_checkpoint"], 2,
     ["run_random_checkpoint/checkpoint.npz", "pickles, never loaded"]),
    # -- check-vmc
    (["check-vmc", "--configurations", "0"], 2, ["--configurations"]),
    (["check-vmc", "--configurations", "10000000"], 2, ["--configurations", "1000000"]),
    (["check-vmc", "--seed", "-1"], 2, ["--seed"]),
    (["check-vmc", "--seed", str(2**64)], 2, ["--seed"]),
    # -- animate
    (["animate", "-o", "{tmp}/a.gif"], 2, ["either a run directory or --robot"]),
    (["animate", "{tmp}/run_ok", "--robot", SF, "-o", "{tmp}/a.gif"], 2, ["either"]),
    (["animate", "--robot", SF, "-o", "{tmp}/a.avi"], 2, [".gif or .mp4", "a.avi"]),
    (["animate", "--robot", SF, "--duration", "inf", "-o", "{tmp}/a.gif"], 2, ["--duration"]),
    (["animate", "--robot", SF, "--speed", "nan", "-o", "{tmp}/a.gif"], 2, ["--speed"]),
    (["animate", "--robot", SF, *DIVERGING, "-o", "{tmp}/a.gif"], 2, ["rock on the ground"]),
    (["animate", "--robot", "m2", *DIVERGING_M2, "-o", "{tmp}/a.gif"], 2, ["rock on the ground"]),
    (["animate", "{tmp}/run_ok", "--param", "thigh_mass_kg=1", "-o", "{tmp}/a.gif"], 2,
     ["--param goes with --robot"]),
    (["animate", "{tmp}/run_ok", "--trial", "0", "-o", "{tmp}/a.gif"], 2, ["--trial"]),
    (["animate", "{tmp}/run_ok", "--trial", "99", "-o", "{tmp}/a.gif"], 2, ["trial", "99"]),
    (["animate", "{tmp}/nowhere", "-o", "{tmp}/a.gif"], 2, ["nowhere"]),
    (["animate", "{tmp}/run_list_config", "-o", "{tmp}/a.gif"], 2,
     ["run_list_config/config.json"]),
    (["animate", "{tmp}/run_empty_checkpoint", "-o", "{tmp}/a.gif"], 2,
     ["run_empty_checkpoint/checkpoint.npz"]),
    (["animate", "{tmp}/run_bad_trials", "-o", "{tmp}/a.gif"], 2,
     ["run_bad_trials/trials.csv"]),
    # -- plot
    (["plot", "{tmp}/nowhere"], 2, ["nowhere"]),
    (["plot", "{tmp}/foreign_dir"], 2, ["foreign_dir", "no run directory"]),
    (["plot", "{tmp}/run_ok", "--trial", "0"], 2, ["--trial"]),
    (["plot", "{tmp}/run_ok", "--trial", "99"], 2, ["trial", "99"]),
    (["plot", "{tmp}/run_list_config"], 2, ["run_list_config/config.json"]),
    (["plot", "{tmp}/run_empty_checkpoint", "--no-gait"], 2,
     ["run_empty_checkpoint/checkpoint.npz"]),
    (["plot", "{tmp}/run_truncated_checkpoint", "--no-gait"], 2,
     ["run_truncated_checkpoint/checkpoint.npz"]),
    (["plot", "{tmp}/run_random_checkpoint", "--no-gait"], 2,
     ["run_random_checkpoint/checkpoint.npz", "pickles"]),
    (["plot", "{tmp}/run_bad_trials"], 2, ["run_bad_trials/trials.csv"]),
    (["plot", "{tmp}/run_binary_trials"], 2, ["run_binary_trials/trials.csv"]),
    # -- the options other branches added: terrain, pushes, evaluate
    (["walk", SF, "--terrain", "hills"], 2, ["--terrain", "'hills'"]),
    (["walk", SF, "--terrain", "slope:9"], 2, ["--terrain", "RAD must be in"]),
    (["walk", SF, "--terrain", "slope:nan"], 2, ["--terrain", "finite"]),
    (["walk", SF, "--terrain", "stairs:0.1"], 2, ["--terrain"]),
    (["walk", SF, "--terrain", "random-slopes:0.1", "--seed", "-2"], 2, ["--seed"]),
    (["walk", SF, "--terrain", "random-slopes:0.1", "--seed", str(2**63)], 2, ["--seed"]),
    (["walk", SF, "--push", "1"], 2, ["--push", "T_S:IMPULSE_X_NS"]),
    (["walk", SF, "--push", "1:x"], 2, ["--push", "numbers"]),
    (["walk", SF, "--push", "1:1e9"], 2, ["--push", "impulse_x_ns"]),
    (["walk", SF, "--push", "nan:1"], 2, ["--push", "start_s"]),
    (["walk", SF, "--push", "1:1:1"], 2, ["--push", "planar"]),
    (["learn", SF, "--terrain", "hills", "--out", "{tmp}/never"], 2, ["terrain", "'hills'"]),
    (["learn", SF, "--pushes", "inf", "--out", "{tmp}/never"], 2, ["pushes_max_ns"]),
    (["learn", SF, "--pushes", "-1", "--out", "{tmp}/never"], 2, ["pushes_max_ns"]),
    (["learn", SF, "--speed-command", "fast", "--out", "{tmp}/never"], 2,
     ["--speed-command", "LOW:HIGH"]),
    (["learn", SF, "--speed-command", "0.9:0.3", "--out", "{tmp}/never"], 2,
     ["speed_command_mps"]),
    (["learn", SF, "--speed-command", "0:nan", "--out", "{tmp}/never"], 2,
     ["speed_command_mps"]),
    (["learn", SF, "--speed-command", "0.3:9", "--out", "{tmp}/never"], 2,
     ["speed_command_mps"]),
    (["evaluate", "--policy", "raibert", SF, "--speed-command", "1"], 2, ["--speed-command"]),
    (["learn", "--config", "{tmp}/push_interval.toml"], 2,
     ["push_interval.toml", "push_interval_s"]),
    (["animate", "--robot", SF, "--terrain", "hills", "-o", "{tmp}/a.gif"], 2, ["--terrain"]),
    (["animate", "{tmp}/run_ok", "--terrain", "flat", "-o", "{tmp}/a.gif"], 2,
     ["--terrain goes with --robot"]),
    (["evaluate", SF], 2, ["--policy POLICY ROBOT"]),
    (["evaluate", "{tmp}/nowhere"], 2, ["nowhere", "not a run directory"]),
    (["evaluate", "{tmp}/run_list_config"], 2, ["run_list_config/config.json"]),
    (["evaluate", "{tmp}/run_empty_checkpoint"], 2, ["run_empty_checkpoint/checkpoint.npz"]),
    (["evaluate", "{tmp}/run_random_checkpoint"], 2, ["run_random_checkpoint/checkpoint.npz"]),
    (["evaluate", "--policy", "ribert", SF], 2, ["policy must be one of"]),
    (["evaluate", "--policy", "raibert", SF, "--episodes", "0"], 2, ["--episodes"]),
    (["evaluate", "--policy", "raibert", SF, "--episodes", str(10**9)], 2, ["--episodes"]),
    (["evaluate", "--policy", "raibert", SF, "--success-s", "inf"], 2, ["--success-s"]),
    (["evaluate", "--policy", "raibert", SF, "--success-s", "nan"], 2, ["--success-s"]),
    (["evaluate", "--policy", "raibert", SF, "--seed", str(2**63)], 2, ["--seed"]),
    (["evaluate", "--policy", "raibert", SF, "--workers", "0"], 2, ["--workers"]),
    (["evaluate", "--policy", "raibert", SF, "--param", "thigh_length_m=1e6"], 2,
     ["thigh_length_m"]),
    (["evaluate", "--policy", "raibert", SF, "--param", "thigh_mass_kg=1", "--param",
      "thigh_mass_kg=2"], 2, ["thigh_mass_kg", "twice"]),
    # -- sweep (refused before any run starts)
    (["sweep", "--out", "{tmp}/sweep"], 2, ["SPEC.toml", "--protocol"]),
    (["sweep", "{tmp}/nan.toml", "--protocol", "ankle"], 2, ["not both"]),
    (["sweep", "--protocol", "stairs", "--out", "{tmp}/sweep"], 2, ["protocol must be one of"]),
    (["sweep", "{tmp}/none.toml", "--out", "{tmp}/sweep"], 2, ["none.toml", "does not exist"]),
    (["sweep", "{tmp}/binary.toml", "--out", "{tmp}/sweep"], 2, ["binary.toml", "not valid TOML"]),
    (["sweep", "{tmp}/nan.toml", "--out", "{tmp}/sweep"], 2, ["nan.toml", "'alpha'"]),
    (["sweep", "--protocol", "ankle", "--seeds", "0"], 2, ["--seeds"]),
    (["sweep", "--protocol", "ankle", "--seeds", str(10**9)], 2, ["--seeds"]),
    (["sweep", "--protocol", "ankle", "--episodes", "0"], 2, ["--episodes"]),
    (["sweep", "--protocol", "ankle", "--episodes", "3", "--no-evaluation"], 2, ["--episodes"]),
    (["sweep", "--protocol", "ankle", "--evaluation-seed", str(2**63)], 2, ["--evaluation-seed"]),
    (["sweep", "--protocol", "ankle", "--retries", "-1"], 2, ["--retries"]),
    (["sweep", "--protocol", "ankle", "--workers", "0"], 2, ["--workers"]),
    (["sweep", "--protocol", "ankle", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1",
      "--out", "{tmp}/sweep"], 2, ["--workers", "--scheduler"]),
    # -- report
    (["report", "{tmp}/nowhere"], 2, ["nowhere", "not a directory of runs"]),
    (["report", "{tmp}", "--time-q-updates", "0"], 2, ["--time-q-updates", "at least 1"]),
    # -- no command at all
    ([], 2, ["COMMAND"]),
    (["fly"], 2, ["'fly'"]),
]  # fmt: skip


def _write_run_copy(source, target, **replace):
    """A copy of the run ``source`` with some of its files replaced by bytes."""
    shutil.copytree(source, target)
    for name, data in replace.items():
        (target / name.replace("_", ".", 1)).write_bytes(data)


@pytest.fixture(scope="module")
def bad_files(tmp_path_factory):
    """A directory of good and bad files and run directories that the table refers to."""
    tmp = tmp_path_factory.mktemp("bad")
    ok = tmp / "run_ok"
    assert main(["learn", SF, "--max-trials", "1", "--out", str(ok), "--quiet", "--json"]) == 0
    checkpoint = (ok / "checkpoint.npz").read_bytes()
    config = json.loads((ok / "config.json").read_text())
    rng = np.random.default_rng(11)
    noise = rng.integers(0, 256, 400, dtype=np.uint8).tobytes()

    (tmp / "empty.npz").write_bytes(b"")
    (tmp / "truncated.npz").write_bytes(checkpoint[: len(checkpoint) // 2])
    (tmp / "random.npz").write_bytes(noise)
    np.savez(tmp / "foreign.npz", weights=np.arange(3.0))
    np.savez(tmp / "objects.npz", a=np.array([{}, 1], dtype=object))
    np.save(tmp / "single.npy", np.arange(3.0))
    np.savez(tmp / "incomplete.npz", format=np.array("biped.experiments.checkpoint/1"))

    tomls = {
        "bad.toml": "max_trials = \n",
        "speed.toml": "desired_speed_mps = 5.0\n",
        "start_speed.toml": "start_speed_mps = 30.0\n",
        "cells.toml": 'approximator = "table"\ntable_cells = [400, 400, 400]\n',
        "centres.toml": 'approximator = "grbf"\ngrbf_centres = [1000, 1000, 1000]\n',
        "tiles.toml": "cmac_tile_width = [1e-300, 0.5, 0.8]\n",
        "grid.toml": "end_range_m = [0.0, 1.0, 1e-9]\n",
        "seed.toml": f"seed = {2**63}\n",
        "negative_seed.toml": "seed = -4\n",
        "inf.toml": "success_walk_s = inf\n",
        "long.toml": "success_walk_s = 1e9\n",
        "nan.toml": "alpha = nan\n",
        "params.toml": "robot_params = [1, 2]\n",
        "unknown.toml": "wings = 2\n",
        "robot_param.toml": 'robot = "spring-flamingo"\nrobot_params = ["wing_m=1"]\n',
        "string.toml": 'max_trials = "many"\n',
        "push_interval.toml": "push_interval_s = [0.0, 1.0]\n",
    }
    for name, text in tomls.items():
        (tmp / name).write_text(text)
    (tmp / "binary.toml").write_bytes(b"\xff\xfe\x00" + noise)

    foreign = tmp / "foreign_dir"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("my own notes\n")

    _write_run_copy(ok, tmp / "run_list_config", config_json=b"[1, 2]")
    _write_run_copy(ok, tmp / "run_bad_json", config_json=b'{"seed": 0, "config": {')
    _write_run_copy(ok, tmp / "run_binary_json", config_json=noise)
    big_seed = dict(config, seed=2**70)
    _write_run_copy(ok, tmp / "run_big_seed", config_json=json.dumps(big_seed).encode())
    unknown = dict(config, config=dict(config["config"], wings=2))
    _write_run_copy(ok, tmp / "run_unknown_field", config_json=json.dumps(unknown).encode())
    bad_field = dict(config, config=dict(config["config"], alpha=7.0))
    _write_run_copy(ok, tmp / "run_bad_field", config_json=json.dumps(bad_field).encode())
    _write_run_copy(ok, tmp / "run_empty_checkpoint", checkpoint_npz=b"")
    _write_run_copy(
        ok, tmp / "run_truncated_checkpoint", checkpoint_npz=checkpoint[: len(checkpoint) - 40]
    )
    _write_run_copy(ok, tmp / "run_random_checkpoint", checkpoint_npz=noise)
    _write_run_copy(ok, tmp / "run_bad_trials", trials_csv=b"trial,walk\n1,x\n")
    _write_run_copy(ok, tmp / "run_binary_trials", trials_csv=noise)
    return tmp


DIVERGING_TABLE = [
    (["simulate", SF, *DIVERGING], ["simulation diverged at t = ", "blow-up", "q = ["]),
    (["simulate", "m2", *DIVERGING_M2], ["simulation diverged at t = ", "blow-up"]),
    (["walk", "m2", *DIVERGING_M2, "--duration", "1"], ["simulation diverged at t = "]),
    (["walk", SF, *DIVERGING, "--duration", "1"], ["simulation diverged at t = ", "blow-up"]),
    (["animate", "--robot", SF, *DIVERGING, "-o", "{tmp}/a.gif"], ["simulation diverged at t = "]),
    (["animate", "--robot", "m2", *DIVERGING_M2, "-o", "{tmp}/a.gif"], ["simulation diverged"]),
]


@pytest.mark.parametrize(
    "argv, words", DIVERGING_TABLE, ids=[" ".join(row[0])[:70] for row in DIVERGING_TABLE]
)
def test_a_diverging_simulation_gets_one_line_with_its_time_and_reason(
    bad_files, capsys, foot_guard_lifted, argv, words
):
    test_a_bad_input_gets_one_line_naming_the_culprit(bad_files, capsys, argv, 2, words)


@pytest.mark.parametrize(
    "argv, code, words", TABLE, ids=[" ".join(row[0])[:70] or "(none)" for row in TABLE]
)
def test_a_bad_input_gets_one_line_naming_the_culprit(bad_files, capsys, argv, code, words):
    argv = [a.replace("{tmp}", str(bad_files)) for a in argv]
    with pytest.raises(SystemExit) as info:
        main(argv)
    err = capsys.readouterr().err
    assert info.value.code == code, err
    assert "Traceback" not in err
    # One error line (argparse's own errors add their usage line above it, as is the custom).
    lines = [line for line in err.splitlines() if line.startswith("biped") and "error:" in line]
    assert len(lines) == 1, err
    for word in words:
        assert word.replace("{tmp}", str(bad_files)) in lines[0], err


def test_the_table_covers_every_command():
    from biped.cli import build_parser

    commands = {
        name for action in build_parser()._subparsers._group_actions for name in action.choices
    }
    assert commands <= {row[0][0] for row in TABLE if row[0]}


def test_refused_directories_and_files_are_left_as_they_were(bad_files, capsys):
    """Data lost is the worst failure: a refused run writes nothing, not even a lock file."""
    foreign = bad_files / "foreign_dir"
    with pytest.raises(SystemExit):
        main(["learn", SF, "--out", str(foreign)])
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]
    assert (foreign / "notes.txt").read_text() == "my own notes\n"
    ok = bad_files / "run_ok"
    before = {p.name: p.read_bytes() for p in ok.iterdir() if p.is_file()}
    with pytest.raises(SystemExit):
        main(["learn", SF, "--out", str(ok), "--max-trials", "1", "--seed", "5"])
    assert {p.name: p.read_bytes() for p in ok.iterdir() if p.is_file()} == before
    assert not (bad_files / "never").exists()  # refused options write no run directory
    assert not (bad_files / "sweep").exists()  # a refused sweep writes no output directory

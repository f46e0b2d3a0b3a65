"""The biped command: its outputs and its errors, through main() as a user calls it."""

import json

import pytest

from biped.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_info_json_reports_mass_and_sizes(capsys):
    code, out, _ = run(capsys, "info", "spring-flamingo", "--json")
    info = json.loads(out)
    assert code == 0
    assert info["total_mass_kg"] == pytest.approx(14.22, abs=0.01)
    assert (info["nq"], info["nv"]) == (9, 9)
    assert set(info["contact_points"]) == {"left_heel", "left_toe", "right_heel", "right_toe"}


def test_param_changes_the_robot(capsys):
    _, out, _ = run(capsys, "info", "spring-flamingo", "--json", "--param", "thigh_mass_kg=0.9")
    info = json.loads(out)
    assert info["total_mass_kg"] == pytest.approx(14.2248 + 2 * (0.9 - 0.4598), abs=1e-6)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["info", "m2", "--param", "thigh_mass_kg=-1"], "thigh_mass_kg must be a positive"),
        (["info", "m2", "--param", "wing_span_m=1"], "no parameter 'wing_span_m'"),
        (["info", "m2", "--param", "thigh_mass_kg=heavy"], "is not a number"),
        (["info", "m2", "--param", "thigh_mass_kg"], "NAME=VALUE"),
        (["simulate", "m2", "--duration", "-1"], "--duration"),
    ],
)
def test_bad_values_give_one_clear_line(capsys, argv, message):
    with pytest.raises(SystemExit) as info:
        main(argv)
    err = capsys.readouterr().err
    assert info.value.code == 2
    assert message in err
    assert "Traceback" not in err


def test_unknown_robot_is_refused(capsys):
    with pytest.raises(SystemExit) as info:
        main(["info", "atlas"])
    assert info.value.code == 2
    assert "invalid choice: 'atlas'" in capsys.readouterr().err


@pytest.mark.parametrize("fmt", ["urdf", "mjcf"])
def test_export_writes_a_loadable_file(capsys, tmp_path, fmt):
    import pinocchio as pin

    path = tmp_path / f"robot.{fmt}"
    code, out, _ = run(capsys, "export", "spring-flamingo", "--format", fmt, "--output", str(path))
    assert code == 0 and path.exists()
    model = (
        pin.buildModelFromUrdf(str(path)) if fmt == "urdf" else pin.buildModelFromMJCF(str(path))
    )
    assert model.nv == 9
    assert sum(i.mass for i in model.inertias) == pytest.approx(14.2248, abs=1e-9)


def test_simulate_stands_then_collapses(capsys):
    code, out, _ = run(capsys, "simulate", "spring-flamingo", "--json")
    report = json.loads(out)
    assert code == 0
    assert report["sim_s"] == pytest.approx(2.0)
    # Standing under the posture hold: within a few mm of the straight-leg height...
    assert report["hip_height_end_of_hold_m"] == pytest.approx(0.88, abs=0.005)
    # ...and limp afterwards it falls.
    assert report["hip_height_end_m"] < 0.6

"""Spring Flamingo's Raibert walking with and without knowing the terrain (issue 12's bars).

The controller option ``terrain_knowledge`` (biped.control.terrain_sense): down a 0.15 rad slope
the robot that knows the slope under its feet holds its hip at the set point above the ground
under it and walks on; the blind one falls. Knowing where the next step lands, it climbs
5 cm stairs it falls on blind."""

from __future__ import annotations

import math

import numpy as np
import pytest

from biped.control.presets import make_controller
from biped.control.turkey import TurkeyParameters
from biped.dynamics.terrain import parse_terrain_spec
from biped.tasks.walking import walk


def _walk(robot, spec: str, knowledge: str, duration_s: float):
    ground = parse_terrain_spec(spec).make(np.random.default_rng(0))
    controller = make_controller(robot, "raibert", 0.5)
    if knowledge != "none":
        controller.set_terrain(ground, knowledge)
    result = walk(robot, controller, duration_s, terrain=ground, record=True, record_every=10)
    return ground, result


def _hip_above_ground_m(ground, result, from_x_m: float) -> np.ndarray:
    """The hip's height above the ground under it (m), ticks with the hip beyond ``from_x_m``."""
    x, z = result.record.q[:, 0], result.record.q[:, 1]
    keep = x > from_x_m
    return z[keep] - np.array([ground.height_m(xi) for xi in x[keep]])


def test_knowing_the_slope_walks_down_0_15_rad_at_the_height_set_point(spring_flamingo):
    _, blind = _walk(spring_flamingo, "slope:-0.15", "none", 10.0)
    assert blind.fell  # measured: at 7.0 s
    ground, knowing = _walk(spring_flamingo, "slope:-0.15", "local-slope", 10.0)
    assert not knowing.fell, knowing.fall_reason
    assert knowing.distance_m > 5.0  # well onto the slope, which starts at x = 1 m
    # The hip rides above the ground under it at the set point less the slope's crouch.
    P = TurkeyParameters()
    set_point = P.hip_height_m - P.slope_crouch_run_m * math.tan(0.15)
    above = _hip_above_ground_m(ground, knowing, 2.0)
    assert abs(float(np.mean(above)) - set_point) < 0.02
    assert float(np.min(above)) > set_point - 0.06


def test_knowing_the_next_step_climbs_5_cm_stairs_the_blind_robot_falls_on(spring_flamingo):
    _, blind = _walk(spring_flamingo, "stairs:0.05:0.3", "none", 10.0)
    assert blind.fell  # measured: at 6.5 s
    ground, knowing = _walk(spring_flamingo, "stairs:0.05:0.3", "next-step", 10.0)
    assert not knowing.fell, knowing.fall_reason
    x_end = float(knowing.record.q[-1, 0])
    assert ground.height_m(x_end) >= 0.3  # six steps up and more
    # Above the staircase's ramp (the treads' mean slope) the hip holds its crouched set point.
    above = _hip_above_ground_m(ground, knowing, 1.5)
    assert 0.70 < float(np.mean(above)) < 0.86


def _touchdown_ankles_m(robot, result) -> list[float]:
    """The world x of each landed ankle, at the first recorded tick in SUPPORT after a swing."""
    spec = robot.spec
    q, states = result.record.q, result.record.leg_state
    ankles = []
    for leg, side in enumerate(("left", "right")):
        j = robot.joint_q_index(f"{side}_hip")
        for i in np.nonzero((states[1:, leg] == 0) & (states[:-1, leg] >= 2))[0] + 1:
            th1 = q[i, 2] + q[i, j]
            th2 = th1 + q[i, j + 1]
            reach = spec.thigh_length_m * np.sin(th1) + spec.shin_length_m * np.sin(th2)
            ankles.append(float(q[i, 0] - reach))
    return ankles


@pytest.mark.parametrize("rise_m", [0.05, -0.05])
def test_knowing_the_next_step_walks_5_cm_stairs_up_and_down_for_60_s(spring_flamingo, rise_m):
    # Measured: 100 s up (0.57 m/s over the second half) and down (0.58 m/s), one tread a
    # step, the swing timed to land the foot on the tread (terrain_sense.tread_step); before
    # it, 52.7 s up and 2.9 s down.
    ground, result = _walk(spring_flamingo, f"stairs:{rise_m}:0.3", "next-step", 60.0)
    assert not result.fell, result.fall_reason
    # A hundred steps and more, at about the speed asked.
    assert abs(ground.height_m(float(result.record.q[-1, 0]))) >= 5.0
    assert 0.45 < result.mean_speed_last_half_mps < 0.65
    # Nearly every foot lands wholly on one tread: the heel past the edge behind it, the toe
    # short of the edge ahead (the treads begin at 1 m, every 0.3 m; 2 mm risers).
    spec = spring_flamingo.spec
    on_stairs = [x for x in _touchdown_ankles_m(spring_flamingo, result) if x > 1.2]
    heel = np.array(on_stairs) - spec.heel_behind_ankle_m
    into_tread = (heel - 1.002) % 0.3
    whole = into_tread + spec.heel_behind_ankle_m + spec.toe_ahead_of_ankle_m < 0.298
    assert len(on_stairs) > 100 and np.mean(whole) > 0.95


@pytest.mark.parametrize(
    "spec",
    ["stairs:0.0463:0.3852", "stairs:0.0393:0.3893", "stairs:0.0753:0.3804", "stairs:0.061:0.255"],
)
def test_knowing_the_next_step_climbs_drawn_stairs_its_heels_landing_past_the_edges(
    spring_flamingo, spec
):
    # Four of the held-out courses of terrain-stairs-validation up (episodes 2, 3, 4 and 9 of
    # evaluation seed 1: their rise and tread, this walk's start). Since s26's riser contact,
    # without the sole held above a riser's top until the heel is past its edge
    # (TurkeyParameters.stair_heel_clearance_m), a foot still 2 cm short of its foothold
    # landed with its heel on the nosing (0.7 to 3.8 mm onto the tread), slid back off it and
    # the walk fell at 4.8, 4.8, 19.7 and 3.8 s. Measured with it: 30 s, every heel 1.16 cm
    # or more onto its tread.
    ground, result = _walk(spring_flamingo, spec, "next-step", 30.0)
    assert not result.fell, result.fall_reason
    rise_m, tread_m = (float(v) for v in spec.split(":")[1:])
    assert ground.height_m(float(result.record.q[-1, 0])) > 35 * rise_m  # 35 treads and more
    foot = spring_flamingo.spec
    ankles = [x for x in _touchdown_ankles_m(spring_flamingo, result) if x > 1.0]
    into_tread = (np.array(ankles) - foot.heel_behind_ankle_m - 1.002) % tread_m
    assert len(ankles) > 35
    assert float(np.min(into_tread)) > 0.01
    sole = foot.heel_behind_ankle_m + foot.toe_ahead_of_ankle_m
    assert float(np.max(into_tread)) + sole < tread_m - 0.002  # the toe short of the next riser


def test_knowing_the_next_step_brakes_down_0_15_rad_nearer_the_speed_asked(spring_flamingo):
    # The foot further ahead downhill (terrain_sense.downhill_reach_m): measured 0.85 m/s over
    # the second half, where the foot at Raibert's place ran away to 1.48 m/s.
    _, result = _walk(spring_flamingo, "slope:-0.15", "next-step", 20.0)
    assert not result.fell, result.fall_reason
    assert result.mean_speed_last_half_mps < 1.0


@pytest.mark.parametrize(
    ("spec", "speed_range_mps"), [("slope:0.15", (0.5, 0.7)), ("slope:-0.15", (0.8, 1.05))]
)
def test_raibert_walks_100_s_up_and_down_0_15_rad_knowing_the_slope(
    spring_flamingo, spec, speed_range_mps
):
    # Issue 12's bar, in the default suite (8 s of wall time each, measured at load 5 on 2 cores).
    # Measured: up 0.59 m/s over the second half (59 m), down 0.93 m/s (90 m: not braked to
    # the 0.5 asked, the ankle at its sole's bound and the step at its reach); blind, the
    # robot falls down the slope at 7.0 s.
    ground, result = _walk(spring_flamingo, spec, "local-slope", 100.0)
    assert not result.fell, result.fall_reason
    assert result.walked_s == pytest.approx(100.0)
    assert abs(ground.height_m(result.distance_m)) > 7.5  # 100 s along the slope, not stalled
    low, high = speed_range_mps
    assert low < result.mean_speed_last_half_mps < high


@pytest.mark.slow
@pytest.mark.parametrize("spec", ["slope:0.15", "slope:-0.15"])
def test_raibert_walks_100_s_up_and_down_0_15_rad_knowing_the_next_step(spring_flamingo, spec):
    ground, result = _walk(spring_flamingo, spec, "next-step", 100.0)
    assert not result.fell, result.fall_reason
    assert abs(ground.height_m(result.distance_m)) > 5.0  # 100 s along the slope, not stalled


def _walk_m2(robot, spec: str, knowledge: str, duration_s: float):
    from biped.control.presets import make_controller_3d

    ground = parse_terrain_spec(spec).make(np.random.default_rng(0))
    controller = make_controller_3d(robot, "raibert", 0.5)
    if knowledge != "none":
        controller.set_terrain(ground, knowledge)
    result = walk(robot, controller, duration_s, terrain=ground, record=True, record_every=10)
    return ground, result


def test_m2_knowing_the_slope_walks_down_0_1_rad_at_its_height_set_point(m2):
    from biped.control.turkey3d import Turkey3DParameters

    ground, result = _walk_m2(m2, "slope:-0.1", "local-slope", 8.0)
    assert not result.fell, result.fall_reason
    assert 0.45 < result.mean_speed_last_half_mps < 0.55  # the 0.5 m/s asked, downhill too
    x, z = result.record.q[:, 0], result.record.q[:, 2]
    keep = x > 2.0
    above = z[keep] - np.array([ground.height_m(xi) for xi in x[keep]])
    P = Turkey3DParameters()
    set_point = P.hip_height_m - P.slope_crouch_run_m * math.tan(0.1)
    assert abs(float(np.mean(above)) - set_point) < 0.03


@pytest.mark.slow
@pytest.mark.parametrize(
    ("spec", "knowledge", "duration_s"),
    [
        ("slope:0.1", "local-slope", 100.0),
        ("slope:-0.1", "local-slope", 100.0),
        ("random-slopes:0.1", "local-slope", 100.0),
        ("stairs:-0.03:0.3", "next-step", 60.0),
    ],
)
def test_m2_raibert_walks_slopes_and_stairs_down_knowing_the_terrain(
    m2, spec, knowledge, duration_s
):
    _, result = _walk_m2(m2, spec, knowledge, duration_s)
    assert not result.fell, result.fall_reason
    assert result.distance_m > 0.4 * duration_s  # walking on at about the 0.5 m/s asked


def _touchdown_corners_x_m(robot, result) -> list[np.ndarray]:
    """The x of each foot's contact points (m), its toe corners first, at every touchdown of a
    recorded 3D walk."""
    import pinocchio as pin

    rec = result.record
    data = robot.model.createData()
    points = robot.contact_points
    feet = [  # the toe corners first
        sorted(
            (i for i, c in enumerate(points) if c.foot == side),
            key=lambda i: "front" not in points[i].name,
        )
        for side in ("left", "right")
    ]
    out = []
    for i in range(1, len(rec.t_s)):
        for leg in (0, 1):
            if rec.leg_state[i, leg] == 0 and rec.leg_state[i - 1, leg] != 0:
                pin.framesForwardKinematics(robot.model, data, rec.q[i])
                out.append(
                    np.array(
                        [
                            data.oMf[robot.contact_points[k].frame_id].translation[0]
                            for k in feet[leg]
                        ]
                    )
                )
    return out


@pytest.fixture(scope="module")
def m2_12_s_up_3_cm_stairs(m2):
    """Raibert's 12 s walk (recorded) up ``stairs:0.03:0.3``, the tick knowing the next step:
    the ground and the walk, shared by the tests that read it."""
    from biped.control.presets import make_controller_3d

    ground = parse_terrain_spec("stairs:0.03:0.3").make()
    controller = make_controller_3d(m2, "raibert", 0.5)
    controller.set_terrain(ground, "next-step")
    return ground, walk(m2, controller, 12.0, terrain=ground, record=True)


def test_m2_knowing_the_next_step_climbs_3_cm_stairs_past_the_old_fall(
    m2, m2_12_s_up_3_cm_stairs
):
    # The tick before the stair footholds fell at 8.6 s; at 6 of its 15 stair touchdowns a toe
    # corner was within 5 mm of a riser (stopped at its face), at 2 a heel corner.
    ground, result = m2_12_s_up_3_cm_stairs
    assert not result.fell, result.fall_reason
    assert ground.height_m(result.record.q[-1, 0]) >= 0.27  # nine risers and more climbed
    x, z = ground.knots
    risers = x[:-1][np.abs(np.diff(z)) > 0.01]
    on_stairs = [c for c in _touchdown_corners_x_m(m2, result) if c.max() > risers[0] - 0.01]
    assert len(on_stairs) >= 20
    # The toe corners (the first two) kept off the risers' faces (measured: 2 of 28).
    toe_at_riser = sum(bool(np.any(np.abs(c[:2, None] - risers) < 0.005)) for c in on_stairs)
    assert toe_at_riser <= 0.15 * len(on_stairs)


def _touchdown_yaw_deg(robot, result) -> list[float]:
    """Each foot's yaw in the world (deg, from its toe edge) at every touchdown after 2 s of a
    recorded 3D walk."""
    import pinocchio as pin

    rec = result.record
    data = robot.model.createData()
    points = robot.contact_points
    toes = [
        [
            next(k for k, c in enumerate(points) if c.name == f"{side}_front_{edge}")
            for edge in ("left", "right")
        ]
        for side in ("left", "right")
    ]
    out = []
    for i in range(1, len(rec.t_s)):
        for leg in (0, 1):
            if rec.leg_state[i, leg] == 0 and rec.leg_state[i - 1, leg] != 0 and rec.t_s[i] > 2.0:
                pin.framesForwardKinematics(robot.model, data, rec.q[i])
                a, b = (data.oMf[points[k].frame_id].translation for k in toes[leg])
                out.append(math.degrees(math.atan2(b[0] - a[0], a[1] - b[1])))
    return out


def test_m2_lands_its_feet_near_square_to_the_risers_going_up(m2, m2_12_s_up_3_cm_stairs):
    # The swing's hip yaw, damped towards rest, dragged the foot round with the body, which
    # yaws at up to 130 deg/s on 3 cm stairs up: measured (Raibert, 12 s) the feet landed
    # 11.9 deg off square (median; 90th percentile 17.7) against 8.5 (9.0) on flat ground.
    # Damped towards the body's yaw rate turned back, the foot's yaw held in the world: 10.0
    # (13.6); with rule 6. on the toe's corners too 9.8 (12.3).
    _, result = m2_12_s_up_3_cm_stairs
    assert not result.fell, result.fall_reason
    off = np.abs(_touchdown_yaw_deg(m2, result))
    assert len(off) >= 25
    assert float(np.percentile(off, 90)) < 15.0


def _toe_off_impulses_ns(result, from_x_m: float) -> list[float]:
    """The normal impulse (N s) each foot takes from the ground through each of its TOE_OFF
    phases that begin with the hip beyond ``from_x_m`` (a recorded walk, every tick)."""
    rec = result.record
    dt = float(np.mean(np.diff(rec.t_s)))
    load = rec.heel_force_n + rec.toe_force_n
    out = []
    for leg in (0, 1):
        toe_off = rec.leg_state[:, leg] == 1
        i = 1
        while i < len(toe_off):
            if toe_off[i] and not toe_off[i - 1] and rec.q[i, 0] > from_x_m:
                j = i
                while j < len(toe_off) and toe_off[j]:
                    j += 1
                if j < len(toe_off):  # a whole phase
                    out.append(float(load[i:j, leg].sum() * dt))
                i = j
            i += 1
    return out


def test_m2_pushes_off_going_up_3_cm_stairs_as_on_flat_ground(m2):
    # Going up, the trailing foot in TOE_OFF stands on the lower tread with the riser's edge
    # under or just ahead of its toe: the swing's floor (the sole above every edge under and
    # 0.08 m ahead of it) lifted it by the rise at once, so it left the ground within 1-8 ms
    # carrying ~0.2 N s, the double support all but vanished and the leading leg, landed on
    # the higher tread, lifted and carried the body alone. The floor now waits for the swing:
    # measured 3.3 N s a toe-off on 3 cm / 0.3 m stairs, 3.6 on flat ground (0.23 before).
    from biped.control.presets import make_controller_3d

    impulses = {}
    for spec in ("flat", "stairs:0.03:0.3"):
        ground = parse_terrain_spec(spec).make()
        controller = make_controller_3d(m2, "raibert", 0.5)
        controller.set_terrain(ground, "next-step")
        result = walk(m2, controller, 6.0, terrain=ground, record=True, record_every=1)
        assert not result.fell, result.fall_reason
        impulses[spec] = _toe_off_impulses_ns(result, 1.3)  # from the second riser on
    assert len(impulses["stairs:0.03:0.3"]) >= 8
    flat = float(np.median(impulses["flat"]))
    assert flat > 2.0  # the push flat ground walks with (3.6 N s)
    assert float(np.median(impulses["stairs:0.03:0.3"])) > 0.75 * flat


@pytest.mark.slow
def test_m2_raibert_walks_60_s_of_3_cm_stairs_down_knowing_the_next_step(m2):
    _, result = _walk_m2(m2, "stairs:-0.03:0.3", "next-step", 60.0)
    assert not result.fell, result.fall_reason
    assert result.distance_m > 0.4 * 60.0


@pytest.mark.slow
def test_m2_raibert_walks_60_s_of_3_cm_stairs_up_knowing_the_next_step(m2):
    # Fell at 27.7 s on s27's feature-tracking contact: the body yawing at up to 130 deg/s,
    # the feet landed up to 20 deg off square and the stance foot turned about its heel, a toe
    # corner swinging back off the nosing against the riser's face. With the swing's hip yaw
    # damped towards the body's yaw rate turned back (the foot's yaw held in the world) it
    # walks the 60 s (s28; so do m2-reference and the capture point).
    _, result = _walk_m2(m2, "stairs:0.03:0.3", "next-step", 60.0)
    assert not result.fell, result.fall_reason
    assert result.distance_m > 0.4 * 60.0


@pytest.mark.slow
def test_m2_raibert_walks_most_drawn_3_cm_courses_up_knowing_the_next_step(m2):
    # Ten courses of 3 cm rises, a tread drawn in 0.25..0.4 m per course (generators 2000 to
    # 2009, not the ten the swing's inertia feed-forward was scaled on): measured 7 of 10
    # walk 100 s (1 of 10 with the swing aimed 3 cm short instead, s22's tick), 7 with the
    # trailing foot's push-off too (s24); since s26's riser contact 4 of 10 with the toe kept
    # behind a riser until over its top (0 without), 4 on s27's feature-tracking contact
    # (33-77 s the others), and 10 of 10 with the swing's hip yaw holding the foot's yaw in
    # the world on stairs going up (s28; 10 with rule 6. on the toe's corners too).
    from biped.control.presets import make_controller_3d

    spec = parse_terrain_spec("stairs:0.03:0.25..0.4")
    walked = 0
    for k in range(10):
        ground = spec.make(np.random.default_rng(2000 + k))
        controller = make_controller_3d(m2, "raibert", 0.5)
        controller.set_terrain(ground, "next-step")
        walked += not walk(m2, controller, 100.0, terrain=ground).fell
    assert walked >= 6

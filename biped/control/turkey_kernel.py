"""One Turkey Walking tick in one Numba call: the fast twin of :class:`TurkeyWalking`'s Python tick.

The arithmetic is that of :mod:`biped.control.turkey` line for line (the tests hold the two to
1e-9 N m over a walk's recorded sensor readings); only the packing differs: parameters and state
live in flat arrays whose slots are named below. The foot-placement policy stays in Python: the
kernel reports a touchdown and the caller asks the policy, once per step.

What it shares with M2's kernel (:mod:`biped.control.turkey3d_kernel`): the compiled state machine
and its clocks (:mod:`biped.control.gait`), the swing profile (:mod:`biped.control.swing`) and the
laws of :mod:`biped.control.turkey_laws` (virtual components, the CoP-bounded ankle speed torque,
the swing PD, the support tests); its own are the planar leg
(:mod:`biped.control.planar_leg`, :func:`biped.control.ankle.sole_interval_nm`) and the flat state
layout below.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from biped.control import terrain_sense as sense
from biped.control import turkey_laws as law
from biped.control.ankle import sole_interval_nm
from biped.control.double_support import split_wrench
from biped.control.footholds import heel_riser_floor_m
from biped.control.gait import enter_leg_state, leg_state_after
from biped.control.planar_leg import two_link_ik
from biped.control.swing import ankle_target, clearance_bump, swing_end_height_m

# -- float parameters ---------------------------------------------------------------------------
F_L1, F_L2, F_SOLE, F_HEEL, F_TOE, F_MARGIN, F_FOOT_W = range(7)
F_ZD, F_KZ, F_BZ, F_FFZ, F_KP, F_BP, F_FFP, F_PD, F_BX, F_VD, F_BA = range(7, 18)
F_TOE_OFF_TAU, F_EPS, F_SUPPORT_LOAD, F_DS_DAMPER, F_COMPENSATE = range(18, 23)
F_MIN_SUPPORT, F_TOE_OFF_HEEL, F_BEHIND, F_MAX_TOE_OFF, F_LIFTOFF, F_MIN_SWING, F_TD_HEEL = range(
    23, 30
)
F_HIP_KP, F_HIP_KD, F_KNEE_KP, F_KNEE_KD, F_ANK_KP, F_ANK_KD = range(30, 36)
F_CLEARANCE, F_END_BELOW, F_EXTEND, F_DT = range(36, 40)
F_LIMIT = 40  # six torque limits, actuated order
F_KNOWLEDGE = 46  # the terrain knowledge's code (biped.control.terrain_sense.TERRAIN_KNOWLEDGE)
F_CROUCH_RUN = 47  # TurkeyParameters.slope_crouch_run_m
F_HEEL_CLEARANCE, F_HEEL_GAP = 48, 49  # TurkeyParameters.stair_heel_clearance_m, _gap_m
N_FLOAT_PARAMS = 50

# -- int parameters: q index of each hip, heel and toe point of each foot, actuator indices -------
I_QHIP, I_HEEL, I_TOE, I_ACT = 0, 2, 4, 6  # I_ACT + 3 * leg + (0 hip, 1 knee, 2 ankle)
N_INT_PARAMS = 12

# -- float state (two slots per leg where paired) -----------------------------------------------
S_ENTERED, S_LEFT_SUPPORT, S_SUPPORT_SINCE, S_START_X, S_START_Z, S_END_X, S_SWING_T = (
    0,
    2,
    4,
    6,
    8,
    10,
    12,
)
S_NEXT_END, S_NEXT_T, S_LAST_STANCE, S_TD_LANDED_X, S_TD_OTHER_X, S_TD_HEIGHT = range(14, 20)
#: With ``next-step`` on stairs, each swing's foothold (world ankle x, m, while its
#: ``J_ON_TREAD`` is 1; :func:`biped.control.terrain_sense.tread_step`).
S_FOOT_X = 20
N_FLOAT_STATE = 22

# -- int state ----------------------------------------------------------------------------------
J_STATE, J_NEED_START = 0, 2
#: 1 while a leg's swing (and the support after it) is to a foothold on a tread, else 0.
J_ON_TREAD = 4
N_INT_STATE = 6

# -- outputs: the seven wrench parts, then the wrench -------------------------------------------
N_OUT = 10

SUPPORT, TOE_OFF, SWING, LANDING = 0, 1, 2, 3

# -- the per-leg geometry's columns (turkey.PlanarLegGeometry's fields) ---------------------------
G_HIP = 0
G_HIP_AHEAD_OF_KNEE, G_HIP_ABOVE_KNEE, G_KNEE_AHEAD_OF_ANKLE, G_KNEE_ABOVE_ANKLE = 3, 4, 5, 6
G_HEEL_LOAD, G_FOOT_LOAD, G_HIP_ABOVE_SOLE, G_GROUND_FORCE_X = 7, 8, 9, 10
# What the terrain knowledge adds (without it: 0, the hip above the sole, the world's forces).
G_SLOPE, G_HIP_ABOVE_GROUND, G_SOLE_LOAD, G_SOLE_FORCE_X, G_CROUCH, G_GRADE = range(11, 17)
N_GEOMETRY = 17


_clip = law.clip_symmetric


@numba.njit(cache=True)
def _sole(fp: np.ndarray, fn: float, fx: float) -> tuple[float, float]:
    """:meth:`AnkleControl.limits_nm` (:func:`~biped.control.ankle.sole_interval_nm`): the
    ankle torques that keep the centre of pressure on the sole."""
    return sole_interval_nm(fn, fx, fp[F_TOE], fp[F_HEEL], fp[F_MARGIN], fp[F_SOLE], fp[F_FOOT_W])


@numba.njit(cache=True)
def _ankle_clip(fp: np.ndarray, tau: float, fn: float, fx: float) -> float:
    """:meth:`AnkleControl.clip_nm`."""
    low, high = _sole(fp, fn, fx)
    return law.clip_to(tau, low, high)


@numba.njit(cache=True)
def _ankle_speed(fp: np.ndarray, vx: float, fn: float, fx: float) -> float:
    """:meth:`AnkleControl.torque_nm`: the local speed control, clipped to the sole."""
    low, high = _sole(fp, fn, fx)
    return law.ankle_speed_torque_nm(fp[F_BA], vx, fp[F_VD], low, high)


@numba.njit(cache=True)
def _above_floor(
    fp: np.ndarray,
    ground: np.ndarray,
    ankle_x_m: float,
    hip_z_m: float,
    z_m: float,
    t_s: float,
    swing_time_s: float,
    sole_slope: float,
    lookahead_m: float,
) -> float:
    """The swing ankle's target ``z_m`` (below the hip at world height ``hip_z_m``) raised to
    :func:`~biped.control.terrain_sense.swing_floor_ahead_m` at world ``ankle_x_m``, the
    floor's lift the clearance bump at ``t_s`` into the swing, the sole tilted by
    ``sole_slope``, looking ``lookahead_m`` ahead of the toe."""
    lift = fp[F_CLEARANCE] * clearance_bump(t_s / swing_time_s) - fp[F_END_BELOW]
    floor = sense.swing_floor_ahead_m(
        ground, ankle_x_m, fp[F_HEEL], fp[F_TOE], fp[F_SOLE], sole_slope, lift, lookahead_m
    )
    low = floor - hip_z_m
    return low if z_m < low else z_m


@numba.njit(cache=True)
def _next_state(fp, state, t_state, t_swing, heel, load, ankle_ahead, other, swing_time) -> int:
    """:func:`biped.control.gait.leg_state_after`, the thresholds read from their seven slots
    (``F_MIN_SUPPORT`` on, in :attr:`~biped.control.gait.GaitParameters.thresholds` order)."""
    thresholds = fp[F_MIN_SUPPORT : F_MIN_SUPPORT + 7]
    return leg_state_after(
        thresholds, state, t_state, t_swing, heel, load, ankle_ahead, other, swing_time
    )


@numba.njit(cache=True)
def turkey_tick(
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    pf: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    st: np.ndarray,
    ist: np.ndarray,
    tau: np.ndarray,
    out: np.ndarray,
    ground: np.ndarray,
) -> int:
    """One tick: state machine and torques into ``tau``; returns the leg that landed, or -1.

    ``ground`` is the terrain's (2, n) knots (:func:`biped.control.terrain_sense.ground_knots`),
    read as far as the terrain knowledge ``fp[F_KNOWLEDGE]`` allows."""
    know = int(fp[F_KNOWLEDGE])
    pitch = q[2]
    rate = v[2]
    vx = v[0]
    vz = v[1]
    l1 = fp[F_L1]
    l2 = fp[F_L2]
    geo = np.empty((2, N_GEOMETRY))
    ground_h = 0.0
    grade = 0.0
    if know == 2:  # the map, smoothed over a step about the hip
        ground_h, grade = sense.smooth_ground(ground, q[0], sense.GROUND_WINDOW_M)
    for leg in range(2):
        i = ip[I_QHIP + leg]
        th1 = pitch + q[i]
        th2 = th1 + q[i + 1]
        s1 = l1 * math.sin(th1)
        c1 = l1 * math.cos(th1)
        s2 = l2 * math.sin(th2)
        c2 = l2 * math.cos(th2)
        hp = ip[I_HEEL + leg]
        tp = ip[I_TOE + leg]
        heel = pf[hp, 2]
        toe = pf[tp, 2]
        phi = th2 + q[i + 2]
        sp = math.sin(phi)
        cp = math.cos(phi)
        z_heel = sp * fp[F_HEEL] - cp * fp[F_SOLE]
        z_toe = -sp * fp[F_TOE] - cp * fp[F_SOLE]
        geo[leg, G_HIP] = q[i]
        geo[leg, G_HIP_AHEAD_OF_KNEE] = s1
        geo[leg, G_HIP_ABOVE_KNEE] = c1
        geo[leg, G_KNEE_AHEAD_OF_ANKLE] = s2
        geo[leg, G_KNEE_ABOVE_ANKLE] = c2
        geo[leg, G_HEEL_LOAD] = heel
        geo[leg, G_FOOT_LOAD] = heel + toe
        geo[leg, G_HIP_ABOVE_SOLE] = c1 + c2 - (z_heel if z_heel < z_toe else z_toe)
        geo[leg, G_GROUND_FORCE_X] = pf[hp, 0] + pf[tp, 0]
        if know == 0:
            geo[leg, G_SLOPE] = 0.0
            geo[leg, G_HIP_ABOVE_GROUND] = geo[leg, G_HIP_ABOVE_SOLE]
            geo[leg, G_SOLE_LOAD] = geo[leg, G_FOOT_LOAD]
            geo[leg, G_SOLE_FORCE_X] = geo[leg, G_GROUND_FORCE_X]
            geo[leg, G_CROUCH] = 0.0
            geo[leg, G_GRADE] = 0.0
        else:
            slope = sense.known_slope_rad(ground, q[0] - (s1 + s2))
            geo[leg, G_SLOPE] = slope
            if know == 1:
                geo[leg, G_GRADE] = slope
                geo[leg, G_HIP_ABOVE_GROUND] = sense.hip_above_ground_m(
                    geo[leg, G_HIP_ABOVE_SOLE], s1 + s2, slope
                )
            else:
                under = sense.sole_chord(ground, q[0] - (s1 + s2), fp[F_HEEL], fp[F_TOE])[0]
                geo[leg, G_GRADE] = grade
                geo[leg, G_HIP_ABOVE_GROUND] = geo[leg, G_HIP_ABOVE_SOLE] + under - ground_h
            fn, ft = sense.slope_frame_forces(
                geo[leg, G_FOOT_LOAD], geo[leg, G_GROUND_FORCE_X], slope
            )
            geo[leg, G_SOLE_LOAD] = fn
            geo[leg, G_SOLE_FORCE_X] = ft
            geo[leg, G_CROUCH] = sense.slope_crouch_m(geo[leg, G_GRADE], fp[F_CROUCH_RUN])

    # State machine.
    landed = -1
    old0 = ist[J_STATE]
    old1 = ist[J_STATE + 1]
    for leg in range(2):
        old = old0 if leg == 0 else old1
        other = old1 if leg == 0 else old0
        new = _next_state(
            fp,
            old,
            t - st[S_ENTERED + leg],
            t - st[S_LEFT_SUPPORT + leg],
            geo[leg, G_HEEL_LOAD],
            geo[leg, G_FOOT_LOAD],
            -(geo[leg, G_HIP_AHEAD_OF_KNEE] + geo[leg, G_KNEE_AHEAD_OF_ANKLE]),
            other,
            st[S_SWING_T + leg],
        )
        if new == old:
            continue
        ist[J_STATE + leg] = new
        stood_s = enter_leg_state(
            leg,
            new,
            t,
            st[S_ENTERED : S_ENTERED + 2],
            st[S_LEFT_SUPPORT : S_LEFT_SUPPORT + 2],
            st[S_SUPPORT_SINCE : S_SUPPORT_SINCE + 2],
        )
        if new == TOE_OFF:
            st[S_LAST_STANCE] = stood_s
            st[S_END_X + leg] = st[S_NEXT_END]
            st[S_SWING_T + leg] = st[S_NEXT_T]
            ist[J_NEED_START + leg] = 1
        elif new == SUPPORT:
            st[S_TD_LANDED_X] = -(geo[leg, G_HIP_AHEAD_OF_KNEE] + geo[leg, G_KNEE_AHEAD_OF_ANKLE])
            st[S_TD_OTHER_X] = -(
                geo[1 - leg, G_HIP_AHEAD_OF_KNEE] + geo[1 - leg, G_KNEE_AHEAD_OF_ANKLE]
            )
            st[S_TD_HEIGHT] = geo[leg, G_HIP_ABOVE_SOLE]
            landed = leg

    support0 = law.leg_supports(ist[J_STATE], geo[0, G_FOOT_LOAD], fp[F_SUPPORT_LOAD])
    support1 = law.leg_supports(ist[J_STATE + 1], geo[1, G_FOOT_LOAD], fp[F_SUPPORT_LOAD])
    swing_hip = 0.0
    dt = fp[F_DT]
    inv = 1.0 / dt
    for leg in range(2):
        if support0 if leg == 0 else support1:
            continue
        i = ip[I_QHIP + leg]
        ia = I_ACT + 3 * leg
        if ist[J_STATE + leg] == SUPPORT:
            h = law.joint_damping_nm(fp[F_HIP_KD], v[i])
            k = law.joint_damping_nm(fp[F_KNEE_KD], v[i + 1])
            a = law.joint_damping_nm(fp[F_ANK_KD], v[i + 2])
        else:
            if ist[J_NEED_START + leg] == 1:
                st[S_START_X + leg] = -(
                    geo[leg, G_HIP_AHEAD_OF_KNEE] + geo[leg, G_KNEE_AHEAD_OF_ANKLE]
                )
                st[S_START_Z + leg] = -(geo[leg, G_HIP_ABOVE_KNEE] + geo[leg, G_KNEE_ABOVE_ANKLE])
                ist[J_NEED_START + leg] = 0
                ist[J_ON_TREAD + leg] = 0
                if know == 2:  # on stairs: a foothold on a tread, the swing timed to it
                    o = 1 - leg
                    foot_x, swing_t, on_stairs = sense.tread_step(
                        ground,
                        q[0],
                        vx,
                        t - st[S_LEFT_SUPPORT + leg],
                        st[S_SWING_T + leg],
                        st[S_END_X + leg] + sense.downhill_reach_m(geo[1 - leg, G_GRADE]),
                        st[S_START_X + leg],
                        q[0] - (geo[o, G_HIP_AHEAD_OF_KNEE] + geo[o, G_KNEE_AHEAD_OF_ANKLE]),
                        fp[F_HEEL],
                        fp[F_TOE],
                    )
                    if on_stairs:
                        ist[J_ON_TREAD + leg] = 1
                        st[S_FOOT_X + leg] = foot_x
                        st[S_SWING_T + leg] = swing_t
            x0 = st[S_START_X + leg]
            z0 = st[S_START_Z + leg]
            ts = t - st[S_LEFT_SUPPORT + leg]
            z_end = swing_end_height_m(fp[F_ZD], fp[F_SOLE], fp[F_END_BELOW])
            end_x = st[S_END_X + leg]
            foot = 0.0
            on_tread = ist[J_ON_TREAD + leg] == 1
            if know == 1:
                foot = geo[1 - leg, G_GRADE]
                z_end += sense.slope_rise_m(foot, end_x) + geo[1 - leg, G_CROUCH]
            elif know == 2:
                # Where the foot will land (the hip carried on at its speed to the swing's end,
                # the foot further ahead downhill): the swing ends on the sole's line there,
                # in the world, below the hip's height then.
                left_s = st[S_SWING_T + leg] - ts
                left_s = left_s if left_s > 0.0 else 0.0
                hip_end = q[0] + vx * left_s
                if on_tread:  # a foothold on a tread, in the world
                    end_x = st[S_FOOT_X + leg] - hip_end
                else:
                    end_x += sense.downhill_reach_m(geo[1 - leg, G_GRADE])
                chord, foot = sense.sole_chord(ground, hip_end + end_x, fp[F_HEEL], fp[F_TOE])
                z_end = sense.landing_end_m(chord, fp[F_SOLE], fp[F_END_BELOW], q[1] + vz * left_s)
            xa, za = ankle_target(
                ts,
                st[S_SWING_T + leg],
                x0,
                z0,
                end_x,
                z_end,
                fp[F_CLEARANCE],
                fp[F_EXTEND],
            )
            xb, zb = ankle_target(
                ts + dt,
                st[S_SWING_T + leg],
                x0,
                z0,
                end_x,
                z_end,
                fp[F_CLEARANCE],
                fp[F_EXTEND],
            )
            if on_tread:
                # To a tread: the foot over its foothold before it comes down.
                lead_s = st[S_SWING_T + leg] * sense.TREAD_X_LEAD
                xa = ankle_target(ts, lead_s, x0, z0, end_x, z_end, 0.0, 0.0)[0]
                left_b = st[S_SWING_T + leg] - ts - dt
                left_b = left_b if left_b > 0.0 else 0.0
                end_b = st[S_FOOT_X + leg] - (q[0] + vx * (dt + left_b))
                xb = ankle_target(ts + dt, lead_s, x0, z0, end_b, z_end, 0.0, 0.0)[0]
            if know == 2 and ts < st[S_SWING_T + leg]:
                # Above the highest ground under and ahead of the sole, by the clearance bump
                # (to a tread, looking no further ahead than its toe will land).
                look_a = look_b = sense.SWING_LOOKAHEAD_M
                heel_floor = -math.inf
                if on_tread:
                    look_a = sense.tread_lookahead_m(st[S_FOOT_X + leg], q[0] + xa)
                    look_b = sense.tread_lookahead_m(st[S_FOOT_X + leg], q[0] + vx * dt + xb)
                za = _above_floor(
                    fp, ground, q[0] + xa, q[1], za, ts, st[S_SWING_T + leg], foot, look_a
                )
                if on_tread:
                    # Going up: the sole held above a riser's top until the sensed heel is
                    # past its edge (the heel lands on the tread, not on the nosing).
                    phi = pitch + q[i] + q[i + 1] + q[i + 2]
                    heel_x = q[0] - (
                        geo[leg, G_HIP_AHEAD_OF_KNEE] + geo[leg, G_KNEE_AHEAD_OF_ANKLE]
                    )
                    heel_x -= math.cos(phi) * fp[F_HEEL] + math.sin(phi) * fp[F_SOLE]
                    heel_floor = heel_riser_floor_m(
                        ground,
                        heel_x,
                        st[S_FOOT_X + leg] - fp[F_HEEL],
                        fp[F_HEEL_CLEARANCE],
                        fp[F_HEEL_GAP],
                    )
                    if heel_floor > -math.inf:
                        low_a = heel_floor + fp[F_SOLE] - q[1]
                        za = low_a if za < low_a else za
                zb = _above_floor(
                    fp,
                    ground,
                    q[0] + vx * dt + xb,
                    q[1] + vz * dt,
                    zb,
                    ts + dt,
                    st[S_SWING_T + leg],
                    foot,
                    look_b,
                )
                if heel_floor > -math.inf:
                    low_b = heel_floor + fp[F_SOLE] - (q[1] + vz * dt)
                    zb = low_b if zb < low_b else zb
            h0, k0, a0 = two_link_ik(xa, za, pitch, l1, l2)
            h1, k1, a1 = two_link_ik(xb, zb, pitch + rate * dt, l1, l2)
            a0 -= foot  # the sole pitched to the ground it lands on (0 without knowledge)
            a1 -= foot
            h = law.joint_pd_nm(fp[F_HIP_KP], fp[F_HIP_KD], h0, (h1 - h0) * inv, q[i], v[i])
            k = law.joint_pd_nm(
                fp[F_KNEE_KP], fp[F_KNEE_KD], k0, (k1 - k0) * inv, q[i + 1], v[i + 1]
            )
            if ist[J_STATE + leg] == TOE_OFF:
                a = _ankle_clip(fp, fp[F_TOE_OFF_TAU], geo[leg, G_SOLE_LOAD], 0.0)
            else:
                a = law.joint_pd_nm(
                    fp[F_ANK_KP], fp[F_ANK_KD], a0, (a1 - a0) * inv, q[i + 2], v[i + 2]
                )
            h = _clip(h, fp[F_LIMIT + ip[ia]])
            k = _clip(k, fp[F_LIMIT + ip[ia + 1]])
            a = _clip(a, fp[F_LIMIT + ip[ia + 2]])
        tau[ip[ia]] = h
        tau[ip[ia + 1]] = k
        tau[ip[ia + 2]] = a
        swing_hip += h

    n_support = int(support0) + int(support1)
    if n_support == 0:
        out[:] = 0.0
        return landed
    z = law.support_height_m(
        support0, support1, geo[0, G_HIP_ABOVE_GROUND], geo[1, G_HIP_ABOVE_GROUND]
    )
    crouch = law.support_height_m(support0, support1, geo[0, G_CROUCH], geo[1, G_CROUCH])
    z_set = fp[F_ZD] - crouch
    vz_set = 0.0
    if know > 0:  # the ground under the hip moves with it: rises or falls along the slope
        slope = law.support_height_m(support0, support1, geo[0, G_GRADE], geo[1, G_GRADE])
        vz_set = sense.slope_rise_m(slope, vx)
    hs, hd, hf = law.spring_damper_parts(fp[F_KZ], fp[F_BZ], fp[F_FFZ], z, vz, z_set, vz_set)
    ps, pd, pf = law.spring_damper_parts(fp[F_KP], fp[F_BP], fp[F_FFP], pitch, rate, fp[F_PD], 0.0)
    pd = pd + pf  # reported with the damper
    fz = hs + hd + hf
    my = ps + pd
    vd = fp[F_VD]
    if n_support == 2:
        fx = 0.0
        if fp[F_DS_DAMPER] > 0.0 or (
            ist[J_ON_TREAD] == 1 or ist[J_ON_TREAD + 1] == 1
        ):  # the damper of double support; with next-step on stairs too
            fx = fp[F_BX] * (vd - vx)
        out[5] = fx
        out[6] = 0.0
        wl = law.support_weight_left(geo[0, G_FOOT_LOAD], geo[1, G_FOOT_LOAD])
        tl = 0.0
        tr = 0.0
        if fp[F_DS_DAMPER] <= 0.0:
            lead = law.leading_leg(
                -(geo[0, G_HIP_AHEAD_OF_KNEE] + geo[0, G_KNEE_AHEAD_OF_ANKLE]),
                -(geo[1, G_HIP_AHEAD_OF_KNEE] + geo[1, G_KNEE_AHEAD_OF_ANKLE]),
            )
            t_lead = _ankle_speed(fp, vx, geo[lead, G_SOLE_LOAD], geo[lead, G_SOLE_FORCE_X])
            if lead == 0:
                tl = t_lead
            else:
                tr = t_lead
        fxl, fzl, myl = split_wrench(
            -(geo[0, G_HIP_ABOVE_KNEE] + geo[0, G_KNEE_ABOVE_ANKLE]),
            geo[0, G_HIP_AHEAD_OF_KNEE] + geo[0, G_KNEE_AHEAD_OF_ANKLE],
            -1.0,
            -(geo[1, G_HIP_ABOVE_KNEE] + geo[1, G_KNEE_ABOVE_ANKLE]),
            geo[1, G_HIP_AHEAD_OF_KNEE] + geo[1, G_KNEE_AHEAD_OF_ANKLE],
            -1.0,
            fx,
            fz,
            my,
            wl,
            tl,
            tr,
            fp[F_EPS],
        )
        for leg in range(2):
            f0 = fxl if leg == 0 else fx - fxl
            f1 = fzl if leg == 0 else fz - fzl
            f2 = myl if leg == 0 else my - myl
            ta = (
                -(geo[leg, G_HIP_ABOVE_KNEE] + geo[leg, G_KNEE_ABOVE_ANKLE]) * f0
                + (geo[leg, G_HIP_AHEAD_OF_KNEE] + geo[leg, G_KNEE_AHEAD_OF_ANKLE]) * f1
                - f2
            )
            tk = -geo[leg, G_HIP_ABOVE_KNEE] * f0 + geo[leg, G_HIP_AHEAD_OF_KNEE] * f1 - f2
            ta = _ankle_clip(fp, ta, geo[leg, G_SOLE_LOAD], geo[leg, G_SOLE_FORCE_X])
            ia = I_ACT + 3 * leg
            tau[ip[ia]] = _clip(-f2, fp[F_LIMIT + ip[ia]])
            tau[ip[ia + 1]] = _clip(tk, fp[F_LIMIT + ip[ia + 1]])
            tau[ip[ia + 2]] = _clip(ta, fp[F_LIMIT + ip[ia + 2]])
    else:
        leg = 0 if support0 else 1
        load = law.stance_load_n(geo[leg, G_SOLE_LOAD], fz)
        ta = _ankle_speed(fp, vx, load, geo[leg, G_SOLE_FORCE_X])
        x_rel = geo[leg, G_HIP_AHEAD_OF_KNEE] + geo[leg, G_KNEE_AHEAD_OF_ANKLE]
        z_rel = geo[leg, G_HIP_ABOVE_KNEE] + geo[leg, G_KNEE_ABOVE_ANKLE]
        fx = (x_rel * fz - my - ta) / z_rel
        out[5] = 0.0
        out[6] = fx
        ta = -z_rel * fx + x_rel * fz - my
        tk = -geo[leg, G_HIP_ABOVE_KNEE] * fx + geo[leg, G_HIP_AHEAD_OF_KNEE] * fz - my
        th = -my
        if fp[F_COMPENSATE] > 0.0:
            th -= swing_hip
        ia = I_ACT + 3 * leg
        tau[ip[ia]] = _clip(th, fp[F_LIMIT + ip[ia]])
        tau[ip[ia + 1]] = _clip(tk, fp[F_LIMIT + ip[ia + 1]])
        tau[ip[ia + 2]] = _clip(ta, fp[F_LIMIT + ip[ia + 2]])
    out[0] = hs
    out[1] = hd
    out[2] = hf
    out[3] = ps
    out[4] = pd
    out[7] = fx
    out[8] = fz
    out[9] = my
    return landed

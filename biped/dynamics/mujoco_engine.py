"""MuJoCo as a second physics engine: :class:`MujocoSimulator` implements
:class:`~biped.dynamics.engine.PhysicsEngine` on the robot's exported MJCF twin.

The rigid-body model is :func:`biped.robots.export.to_mjcf` (its accelerations match ``pin.aba``
to round-off, ``tests/robots/test_export.py``). The torque limits are the motors' ``ctrlrange``
(MuJoCo clamps ``ctrl`` to it, as our actuators clip). The knee soft stops are our spring-damper
law, applied as generalized forces (``qfrc_applied``) in both ground modes: a MuJoCo joint limit
is a constraint with its own softness, not our stop.

Two ground modes (``ground=``):

``"mujoco"``
    MuJoCo's own contact: a plane at the ground height on flat terrain, one box per segment on
    any other (slopes, random slopes, stairs; :mod:`biped.dynamics.mujoco_terrain`), and the
    exporter's 5 mm spheres at the contact points, each in an explicit contact pair with each
    ground geom, elliptic friction cone, ``condim`` 3, contact parameters derived from
    :class:`~biped.dynamics.contact.GroundContact` (below).
``"ours"``
    MuJoCo's contact disabled; our ground law (:func:`~biped.dynamics.contact.contact_force`,
    anchors, slip and all, any terrain) evaluated at MuJoCo's site positions and velocities and
    applied with ``mj_applyFT``. This isolates the rigid-body model and this adapter:
    ``tests/dynamics/test_mujoco_engine.py`` walks Raibert 5 s in both engines and compares the
    trajectories.

The integrators are the same: ours is semi-implicit Euler (``v += a dt``, then
``q = q (+) v dt`` with the new v); MuJoCo's ``Euler`` integrator is the same scheme (with no
joint damping its implicit-damping part does nothing), and its planar base (slide x, slide z,
hinge y) integrates by plain addition, as Pinocchio's prismatic and revolute joints do. The
physics step is split as ours is: all forces at state k (``mj_forward``), then ``mj_Euler`` to
k + 1, then the forces at k + 1, so that :attr:`sensors` holds the point forces of the state it
reports, as ours does.

Contact parameters (``ground="mujoco"``)
-----------------------------------------
MuJoCo's soft constraint gives a contact of regulariser ``R = (1 - d) / d * A_hat``, with ``d``
the impedance (``solimp``; we fix it at ``d = 0.001`` over all depths) and ``A_hat`` MuJoCo's
diagonal estimate of the inverse inertia the contact sees (``1 / m_eff``, from
``body_invweight0``, fixed at compile time). With ``solref = (-k, -b)`` (direct stiffness and
damping) MuJoCo uses ``K = k / d^2`` and ``B = b / d`` in the reference acceleration
``a_ref = -B r_dot - K d r`` and, for ``R`` much larger than the true ``A`` (small ``d``), the
normal force is ``f = (a_ref - a0) / R``: a spring-damper of stiffness
``K d^2 / ((1 - d) A_hat) = k / ((1 - d) A_hat)`` N/m and damping ``b / ((1 - d) A_hat)`` N s/m,
plus a term ``d / (1 - d) m_eff a0`` of relative size about ``d``. Equating with our
``f_n = k_n d + b_n d_dot`` gives

    k = k_n (1 - d) A_hat,      b = b_n (1 - d) A_hat.

``tests/dynamics/test_mujoco_engine.py`` checks the standing forces against ours.

Friction: MuJoCo's frictional rows have no spring (``a_ref = -B v_t``), so there is no anchor,
and their regulariser is the normal's divided by ``impratio``, ``R_f = R / impratio``. With the
normal's damping on them (``B = b / d``, about 1.6e5 1/s) and ``impratio = 100`` they were
integrated as an explicit damper with ``B_eff dt = B A / (A + R_f) dt`` of about 7, beyond the
2 at which explicit damping goes unstable (the same limit as our ground's ``dt b / m < 2``): a
loaded foot's friction flipped between ``+mu f_n`` and ``-mu f_n`` every physics step (165 N
from one step to the next on Spring Flamingo's heel), the mean force right but the feet
jittering, and walks drifted from ours (the capture point at 0.4 m/s fell at 62 s). So the
frictional rows get their own reference, which only an explicit contact ``<pair>`` carries
(``solreffriction``; :func:`~biped.dynamics.mujoco_terrain.with_contact_pairs` pairs each
sphere with each ground geom and takes the spheres out of the automatic contacts): damping
``B = 1 / dt`` (:func:`friction_damping`), which stops a sliding point in one step, and
``impratio = 1e4`` (``R_f`` about a tenth of ``A``), so that a foot under a tangential force
``F`` inside the cone creeps at ``F R_f / B``, about 0.2 mm/s at 50 N (measured), where ours holds
still on its anchor. ``friction`` is ``mu``, the cone elliptic, as ours is (a circle
``|f_t| <= mu f_n``).
"""

from __future__ import annotations

import numpy as np

from biped.dynamics.contact import GroundContact, contact_force
from biped.dynamics.mujoco_kernel import (
    STATE_BLEW_UP,
    STATE_NOT_FINITE,
    contact_point_forces,
    foot_events,
    ground_depths,
    soft_stop_forces,
    state_status,
)
from biped.dynamics.mujoco_terrain import add_terrain_geoms, is_flat, with_contact_pairs
from biped.dynamics.simulator import (
    DEFAULT_CONTROL_PERIOD_S,
    DEFAULT_DT_S,
    MAX_STEPS_PER_CONTROL,
    ExternalForce,
    Sensors,
    SimulationDiverged,
    StateReadout,
    push_force_n,
)
from biped.dynamics.step_kernel import BLOW_UP_SPEED
from biped.dynamics.terrain import Terrain, flat, terrain_depth_normal
from biped.robots.mujoco_compat import state_map
from biped.robots.robot import Robot
from biped.validation import MAX_DURATION_S, check_whole_number, is_number

#: The engines :func:`make_simulator` builds.
ENGINES = ("ours", "mujoco")
#: The ground modes of :class:`MujocoSimulator`.
GROUND_MODES = ("mujoco", "ours")
#: MuJoCo's contact impedance d (constant over depth), see the module docstring.
CONTACT_IMPEDANCE = 0.001
#: Ratio of frictional to normal impedance (MuJoCo's ``impratio``), see the module docstring.
FRICTION_IMPRATIO = 1.0e4


def friction_damping(dt_s: float, impedance: float = CONTACT_IMPEDANCE) -> float:
    """The frictional rows' ``solreffriction`` damping (direct form, 1/s before MuJoCo divides
    it by the impedance) that stops a sliding point in one step: ``B dt = 1`` with
    ``B = b / d`` (module docstring)."""
    return impedance / dt_s


def mujoco_contact_parameters(
    contact: GroundContact, inverse_weight: float, impedance: float = CONTACT_IMPEDANCE
) -> tuple[float, float]:
    """MuJoCo's ``solref = (-k, -b)`` that gives our normal law (module docstring).

    Parameters
    ----------
    contact : GroundContact
        Our ground.
    inverse_weight : float
        MuJoCo's ``A_hat`` of the contact, 1 / kg (the sum of the two bodies'
        ``body_invweight0[:, 0]``).
    impedance : float
        MuJoCo's constant impedance d, in (0, 1).

    Returns
    -------
    (k, b) : tuple of float
        Stiffness (1/s^2) and damping (1/s) in MuJoCo's acceleration units.
    """
    if not 0.0 < impedance < 1.0:
        raise ValueError(f"impedance must be in (0, 1), got {impedance!r}")
    scale = (1.0 - impedance) * inverse_weight
    return contact.normal_stiffness_n_per_m * scale, contact.normal_damping_ns_per_m * scale


def set_pair_parameters(m, contact: GroundContact, dt_s: float) -> None:
    """Set every contact pair of the compiled model ``m`` (a sphere and a ground geom) to our
    ground: ``condim`` 3, friction ``mu``, constant impedance, the normal's ``solref`` derived for
    the sphere's body (:func:`mujoco_contact_parameters`) and the frictional rows'
    ``solreffriction`` (:func:`friction_damping`); module docstring."""
    d = CONTACT_IMPEDANCE
    mu = contact.friction_coefficient
    for p in range(m.npair):
        # MuJoCo orders a pair's geoms by type (the plane first): the sphere is the one on a body
        sphere = max(int(m.pair_geom1[p]), int(m.pair_geom2[p]),
                     key=lambda g: int(m.geom_bodyid[g]))  # fmt: skip
        inverse_weight = float(m.body_invweight0[m.geom_bodyid[sphere], 0])
        k, b = mujoco_contact_parameters(contact, inverse_weight, d)
        m.pair_dim[p] = 3
        m.pair_friction[p] = (mu, mu, 0.0, 0.0, 0.0)
        m.pair_solimp[p] = (d, d, 0.001, 0.5, 2.0)
        m.pair_solref[p] = (-k, -b)
        m.pair_solreffriction[p] = (-k, -friction_damping(dt_s, d))
        m.pair_margin[p] = 0.0
        m.pair_gap[p] = 0.0


class MujocoSimulator(StateReadout):
    """A robot on a terrain in MuJoCo; the :class:`~biped.dynamics.engine.PhysicsEngine` interface.

    Parameters
    ----------
    robot : Robot
        What to simulate.
    terrain : Terrain, optional
        Ground; flat at z = 0 by default. With ``ground="mujoco"`` a terrain that is not flat
        becomes boxes, and a new one (:meth:`set_terrain`) recompiles the model.
    contact : GroundContact, optional
        Our ground parameters: used as they are with ``ground="ours"``, converted to MuJoCo's
        with ``ground="mujoco"``.
    dt_s, control_period_s : float
        Physics step and control period (s), as :class:`~biped.dynamics.simulator.Simulator`.
    ground : str
        ``"mujoco"`` (MuJoCo's contact) or ``"ours"`` (our ground law as applied forces).
    soft_stops : bool
        False removes the joint soft stops.
    """

    def __init__(
        self,
        robot: Robot,
        terrain: Terrain | None = None,
        contact: GroundContact | None = None,
        dt_s: float = DEFAULT_DT_S,
        control_period_s: float = DEFAULT_CONTROL_PERIOD_S,
        ground: str = "mujoco",
        soft_stops: bool = True,
    ) -> None:
        import mujoco

        if ground not in GROUND_MODES:
            raise ValueError(f"ground must be one of {', '.join(GROUND_MODES)}, got {ground!r}")
        if not (is_number(dt_s) and dt_s > 0.0):
            raise ValueError(f"dt_s must be a positive finite number, got {dt_s!r}")
        if not (is_number(control_period_s) and control_period_s > 0.0):
            raise ValueError(f"control_period_s must be positive, got {control_period_s!r}")
        ratio = control_period_s / dt_s
        if (
            not ratio <= MAX_STEPS_PER_CONTROL
            or abs(ratio - round(ratio)) > 1e-9 * ratio
            or round(ratio) < 1
        ):
            raise ValueError(
                f"control_period_s = {control_period_s} s is not a whole number (1 to "
                f"{MAX_STEPS_PER_CONTROL}) of physics steps of dt_s = {dt_s} s"
            )
        self._mj = mujoco
        self.robot = robot
        self.ground = ground
        self.contact = contact if contact is not None else GroundContact()
        self.dt_s = float(dt_s)
        self.control_period_s = float(control_period_s)
        self.steps_per_control = int(round(ratio))
        self._check_terrain(terrain if terrain is not None else flat())
        self.terrain = terrain if terrain is not None else flat()

        self._feet = list(robot.contact_points)
        self._points = self._feet + list(robot.body_points)
        self._foot_codes = [{"left": 0, "right": 1}.get(c.foot, 2) for c in self._points]
        self._foot_of = np.array([f if f < 2 else -1 for f in self._foot_codes], dtype=np.int64)
        self._soft_stops = robot.soft_stops if soft_stops else ()
        self._load_model()
        n_feet, n_all = len(self._feet), len(self._points)
        self._q = np.zeros(robot.nq)
        self._v = np.zeros(robot.nv)
        self._tau_applied = np.zeros(len(robot.actuated_joints))
        self._forces = np.zeros((n_all, 3))
        self._positions = np.zeros((n_all, 3))
        self._depths = np.zeros(n_all)
        self._deepest = 0.0
        self._anchors = np.zeros((n_all, 3))
        self._in_contact = np.zeros(n_all, dtype=np.int64)
        self._foot_force = np.zeros((2, 3))
        self._foot_contact = np.zeros(2, dtype=np.int64)
        self._touchdowns = np.zeros(2, dtype=np.int64)
        self._liftoffs = np.zeros(2, dtype=np.int64)
        self._body_contact = np.zeros(1, dtype=np.int64)
        self.sensors = Sensors(
            q=_read_only(self._q),
            v=_read_only(self._v),
            tau_applied_nm=_read_only(self._tau_applied),
            point_force_n=_read_only(self._forces[:n_feet]),
            point_position_m=_read_only(self._positions[:n_feet]),
            foot_force_n=_read_only(self._foot_force),
            foot_contact=_read_only(self._foot_contact),
            touchdowns=_read_only(self._touchdowns),
            liftoffs=_read_only(self._liftoffs),
            body_contact=_read_only(self._body_contact),
        )
        self._external: list[ExternalForce] = []
        self._step_count = 0
        self._velocity = np.zeros(6)
        self._zero3 = np.zeros(3)
        self.reset(robot.neutral_configuration())

    # -- setup -----------------------------------------------------------------------------------

    def _check_terrain(self, terrain: Terrain) -> None:
        if not isinstance(terrain, Terrain):
            raise ValueError(f"terrain must be a Terrain, got {type(terrain).__name__}")

    def _load_model(self) -> None:
        """Compile the MJCF twin (with the terrain's boxes unless it is flat) and everything
        that refers to its ids."""
        mujoco, robot = self._mj, self.robot
        from biped.robots.export import to_mjcf

        mjcf = to_mjcf(robot, self.dt_s, floor=self.ground == "mujoco")
        if self.ground == "mujoco":
            if not is_flat(self.terrain):
                mjcf = add_terrain_geoms(mjcf, self.terrain)
            mjcf = with_contact_pairs(mjcf, [f"{c.name}_sphere" for c in robot.contact_points])
        m = mujoco.MjModel.from_xml_string(mjcf)
        self.mjcf = mjcf  # what was compiled, before the contact parameters set below
        self.mj_model = m
        self.mj_data = mujoco.MjData(m)
        self._map = state_map(robot, m)
        site = mujoco.mjtObj.mjOBJ_SITE
        self._site_ids = [mujoco.mj_name2id(m, site, c.name) for c in self._points]
        self._site_bodies = [int(m.site_bodyid[s]) for s in self._site_ids]
        self._site_index = np.array(self._site_ids, dtype=np.int64)
        joint = mujoco.mjtObj.mjOBJ_JOINT
        stops = self._soft_stops
        self._stop_index = np.array(
            [
                (
                    int(m.jnt_qposadr[mujoco.mj_name2id(m, joint, s.joint)]),
                    int(m.jnt_dofadr[mujoco.mj_name2id(m, joint, s.joint)]),
                )
                for s in stops
            ],
            dtype=np.int64,
        ).reshape(-1, 2)
        self._stop_params = np.array(
            [(s.lower_rad, s.upper_rad, s.stiffness_nm_per_rad, s.damping_nms_per_rad)
             for s in stops],
            dtype=float,
        ).reshape(-1, 4)  # fmt: skip
        # geom id -> foot point index (-1: not a foot sphere), for reading contacts back
        self._geom_point = np.full(m.ngeom, -1, dtype=np.int64)
        if self.ground == "mujoco":
            self._configure_contact(m)
            for i, c in enumerate(self._feet):
                g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{c.name}_sphere")
                self._geom_point[g] = i
        else:
            m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT

    def _configure_contact(self, m) -> None:
        """The ground (plane at a flat terrain's height, or the terrain's boxes); spheres with
        the derived contact parameters."""
        mj = self._mj
        m.opt.cone = mj.mjtCone.mjCONE_ELLIPTIC
        m.opt.impratio = FRICTION_IMPRATIO
        if is_flat(self.terrain):
            floor = mj.mj_name2id(m, mj.mjtObj.mjOBJ_GEOM, "floor")
            # The compiler marks the plane as in its body's frame, which would make MuJoCo
            # ignore geom_pos: unmark it, so that the plane can be moved.
            m.geom_sameframe[floor] = 0
            m.geom_pos[floor, 2] = float(self.terrain.z_m[0])
        set_pair_parameters(m, self.contact, self.dt_s)

    # -- the interface ---------------------------------------------------------------------------

    def set_terrain(self, terrain: Terrain) -> None:
        """Walk on ``terrain`` from the next :meth:`reset` on."""
        self._check_terrain(terrain)
        before, self.terrain = self.terrain, terrain
        if self.ground != "mujoco":
            return
        if is_flat(before) and is_flat(terrain):
            floor = self._mj.mj_name2id(self.mj_model, self._mj.mjtObj.mjOBJ_GEOM, "floor")
            self.mj_model.geom_pos[floor, 2] = float(terrain.z_m[0])
        else:  # new geometry: a new model (about 15 ms for 200 boxes)
            self._load_model()

    def reset(
        self, q: np.ndarray, v: np.ndarray | None = None, tau_applied_nm: np.ndarray | None = None
    ) -> Sensors:
        """Put the robot at (q, v) at time 0 with fresh anchors; drop scheduled pushes.

        ``tau_applied_nm`` is accepted for the interface; MuJoCo's motors have no lag state.
        """
        nq, nv = self.robot.nq, self.robot.nv
        q = np.asarray(q, dtype=float)
        v = np.zeros(nv) if v is None else np.asarray(v, dtype=float)
        if q.shape != (nq,) or v.shape != (nv,):
            raise ValueError(
                f"reset needs q of shape ({nq},) and v of shape ({nv},), got {q.shape} and "
                f"{v.shape}"
            )
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            raise ValueError("reset: q and v must be finite (got NaN or inf)")
        mj = self._mj
        mj.mj_resetData(self.mj_model, self.mj_data)
        self.mj_data.qpos[:], self.mj_data.qvel[:] = self._map.to_mujoco(q, v)
        self._step_count = 0
        self._external = []
        self._in_contact[:] = 0
        self._forward()
        if np.max(self._depths) > self.contact.max_penetration_m:
            raise ValueError(
                "reset: the posture puts a contact point deeper than max_penetration_m = "
                f"{self.contact.max_penetration_m} m into the ground"
            )
        self._touchdowns[:] = 0
        self._liftoffs[:] = 0
        return self.sensors

    def step(self, tau_nm: np.ndarray, n_steps: int | None = None) -> Sensors:
        """Hold ``tau_nm`` (n_act,) for one control period (or ``n_steps`` physics steps)."""
        n = self.steps_per_control
        if n_steps is not None:
            n = check_whole_number(n_steps, "n_steps", 1, MAX_STEPS_PER_CONTROL)
        try:
            tau = np.asarray(tau_nm, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"tau_nm must be an array of numbers, got {tau_nm!r}") from None
        if tau.shape != self._tau_applied.shape:
            raise ValueError(
                f"tau_nm must have shape ({self._tau_applied.size},) for the joints "
                f"{', '.join(self.robot.actuated_joints)}; got {tau.shape}"
            )
        if not np.all(np.isfinite(tau)):
            raise ValueError(f"tau_nm must be finite, got {tau}")
        mj, m, d = self._mj, self.mj_model, self.mj_data
        d.ctrl[:] = tau
        self._touchdowns[:] = 0
        self._liftoffs[:] = 0
        # The new command's accelerations at the current state (positions, velocities and the
        # applied forces of this state are known already).
        mj.mj_forwardSkip(m, d, mj.mjtStage.mjSTAGE_VEL, 0)
        for _ in range(n):
            bad = d.warning[mj.mjtWarning.mjWARN_BADQACC].number
            mj.mj_Euler(m, d)
            self._step_count += 1
            if d.warning[mj.mjtWarning.mjWARN_BADQACC].number != bad:
                self._diverged("the acceleration is not finite (MuJoCo reset the state)")
            self._forward()
        return self.sensors

    def apply_push(
        self,
        body: str,
        impulse_ns,
        start_s: float,
        duration_s: float = 0.1,
        point_m=None,
    ) -> ExternalForce:
        """A push: ``impulse_ns`` (3,), N s in world axes, over ``duration_s`` from ``start_s``
        on ``body``, at its centre of mass or at ``point_m`` (3,) in its frame (m)."""
        mj, m = self._mj, self.mj_model
        body_id = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, body)
        if body_id < 1:
            names = [mj.mj_id2name(m, mj.mjtObj.mjOBJ_BODY, i) for i in range(1, m.nbody)]
            raise ValueError(f"body must be one of {', '.join(names)}, got {body!r}")
        force = push_force_n(impulse_ns, duration_s, self.dt_s)
        if duration_s > MAX_DURATION_S:
            raise ValueError(f"duration_s must be at most {MAX_DURATION_S:g} s, got {duration_s!r}")
        if not (is_number(start_s) and 0.0 <= start_s <= MAX_DURATION_S):
            raise ValueError(
                f"start_s must be a time in [0, {MAX_DURATION_S:g}] s, got {start_s!r}"
            )
        start_step = int(round(start_s / self.dt_s))
        if start_step < self._step_count:
            raise ValueError(f"start_s = {start_s} s is before now (t = {self.t_s:.6f} s)")
        n_steps = max(round(duration_s / self.dt_s), 1)
        if point_m is None:
            point = m.body_ipos[body_id].copy()  # the centre of mass, in the body's frame
        else:
            point = np.array(point_m, dtype=float).reshape(3)
        push = ExternalForce(
            body, body_id, force, point, start_step,
            start_step + n_steps, self.dt_s,
        )  # fmt: skip
        self._external.append(push)
        if start_step == self._step_count:
            self._forward()
        return push

    # -- one state -------------------------------------------------------------------------------

    def _forward(self) -> None:
        """Everything at the current state: kinematics, applied forces, accelerations, sensors."""
        mj, m, d = self._mj, self.mj_model, self.mj_data
        mj.mj_fwdPosition(m, d)
        mj.mj_fwdVelocity(m, d)
        self._q[:], self._v[:] = self._map.from_mujoco(d.qpos, d.qvel)
        status = state_status(self._q, self._v, BLOW_UP_SPEED)
        if status == STATE_NOT_FINITE:
            self._diverged("the state is not finite")
        if status == STATE_BLEW_UP:
            self._diverged(f"the state blew up: a speed passed {BLOW_UP_SPEED:g} m/s or rad/s")
        qfrc = d.qfrc_applied
        soft_stop_forces(d.qpos, d.qvel, self._stop_index, self._stop_params, qfrc)
        if self._external:
            self._external_forces(qfrc)
        self._positions[:] = d.site_xpos[self._site_index]
        if self.ground == "ours":
            self._our_ground(qfrc)
        mj.mj_forwardSkip(m, d, mj.mjtStage.mjSTAGE_VEL, 0)
        if self.ground == "mujoco":
            self._mujoco_ground()
        self._tau_applied[:] = d.actuator_force
        foot_events(
            self._in_contact, self._forces, self._foot_of, self._foot_force,
            self._foot_contact, self._touchdowns, self._liftoffs, self._body_contact,
        )  # fmt: skip
        deepest = float(np.max(self._depths)) if self.ground == "ours" else self._deepest
        if deepest > self.contact.max_penetration_m and self._step_count > 0:
            self._diverged(
                f"penetration: a contact point went {deepest:.3g} m into the "
                f"ground, deeper than max_penetration_m = {self.contact.max_penetration_m} m",
                "penetration",
            )

    def _external_forces(self, qfrc: np.ndarray) -> None:
        """The pushes acting at this step, added to ``qfrc``; finished ones dropped."""
        mj, m, d = self._mj, self.mj_model, self.mj_data
        k = self._step_count
        self._external = [f for f in self._external if f.end_step > k]
        for f in self._external:
            if f.start_step <= k < f.end_step:
                body = f.joint_id
                point = d.xpos[body] + d.xmat[body].reshape(3, 3) @ f.point_in_joint_m
                mj.mj_applyFT(m, d, f.force_n, self._zero3, point, body, qfrc)

    def _our_ground(self, qfrc: np.ndarray) -> None:
        """Our ground law at each point, added to ``qfrc`` as J^T f."""
        mj, m, d = self._mj, self.mj_model, self.mj_data
        params = self.contact.as_array()
        x_knots, z_knots = self.terrain.x_m, self.terrain.z_m
        velocity = self._velocity
        for i, s in enumerate(self._site_ids):
            px, py, pz = self._positions[i]
            depth, nx, nz = terrain_depth_normal(
                x_knots, z_knots, px, pz,
                self._anchors[i, 0], self._anchors[i, 2], int(self._in_contact[i]),
            )  # fmt: skip
            if depth <= 0.0:
                self._in_contact[i] = 0
                self._forces[i] = 0.0
                self._depths[i] = depth
                continue
            mj.mj_objectVelocity(m, d, mj.mjtObj.mjOBJ_SITE, s, velocity, 0)
            vx, vy, vz = velocity[3:6]
            flag, depth, fx, fy, fz, ax, ay, az = contact_force(
                px, py, pz, vx, vy, vz, depth, nx, nz, params,
                self._anchors[i, 0], self._anchors[i, 1], self._anchors[i, 2],
                int(self._in_contact[i]),
            )  # fmt: skip
            self._in_contact[i] = flag
            self._anchors[i] = (ax, ay, az)
            self._forces[i] = (fx, fy, fz)
            self._depths[i] = depth
            if flag:
                mj.mj_applyFT(m, d, self._forces[i], self._zero3, self._positions[i],
                              self._site_bodies[i], qfrc)  # fmt: skip

    def _mujoco_ground(self) -> None:
        """The world force on each foot point from MuJoCo's contacts; depths from geometry."""
        d = self.mj_data
        self._deepest = ground_depths(
            self._positions, self.terrain.x_m, self.terrain.z_m, self._depths
        )
        if d.ncon:
            contact = d.contact
            contact_point_forces(
                contact.geom, contact.efc_address, contact.frame, d.efc_force,
                self._geom_point, self._forces, self._in_contact,
            )  # fmt: skip
        else:
            self._forces[:] = 0.0
            self._in_contact[:] = 0
        n_feet = len(self._feet)
        self._in_contact[n_feet:] = self._depths[n_feet:] > 0.0

    def _diverged(self, reason: str, kind: str = "blow-up") -> None:
        raise SimulationDiverged(reason, self.t_s, self._q, self._v, kind)


def _read_only(a: np.ndarray) -> np.ndarray:
    view = a.view()
    view.flags.writeable = False
    return view


def make_simulator(engine: str, robot: Robot, terrain: Terrain | None = None, **kwargs):
    """A simulator of the named engine: ``"ours"`` (:class:`~biped.dynamics.simulator.Simulator`)
    or ``"mujoco"`` (:class:`MujocoSimulator` with MuJoCo's contact)."""
    from biped.dynamics.simulator import Simulator

    if engine == "ours":
        return Simulator(robot, terrain=terrain, **kwargs)
    if engine == "mujoco":
        return MujocoSimulator(robot, terrain=terrain, **kwargs)
    raise ValueError(f"engine must be one of {', '.join(ENGINES)}; got {engine!r}")

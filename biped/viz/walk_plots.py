"""Figures of a walk: time series (hip speed, height, pitch, gait states, foot forces) and a
stick-figure strip. Matplotlib's Agg backend: files only, no window.

The time series hold for planar and 3D robots alike (the forward speed and the pitch of a 3D
robot); a 3D robot has a third figure, its lateral motion (hip position and speed across the
walk, body roll). The strip of a planar robot is drawn from its leg geometry in the x-z plane;
that of a 3D robot from its Pinocchio skeleton (:mod:`biped.viz.animate`), from the side (x-z)
and from behind (y-z).
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STATE_NAMES = ("support", "toe-off", "swing", "landing")


def plot_time_series(record, title: str = "", desired_speed_mps: float | None = None):
    """Hip speed, height, pitch, gait states and foot forces against time; returns the figure."""
    fig, axes = plt.subplots(5, 1, figsize=(9, 10), sharex=True)
    t = record.t_s
    axes[0].plot(t, record.hip_speed_mps, lw=0.8)
    if desired_speed_mps is not None:
        axes[0].axhline(desired_speed_mps, color="k", ls="--", lw=0.8, label="desired")
        axes[0].legend(loc="upper right")
    axes[0].set_ylabel("hip speed (m/s)")
    axes[1].plot(t, record.hip_height_m, lw=0.8)
    axes[1].set_ylabel("hip height (m)")
    axes[2].plot(t, np.degrees(record.pitch_rad), lw=0.8)
    axes[2].set_ylabel("pitch (deg)")
    axes[3].step(t, record.leg_state[:, 0] + 0.05, where="post", lw=0.8, label="left")
    axes[3].step(t, record.leg_state[:, 1] - 0.05, where="post", lw=0.8, label="right")
    axes[3].set_yticks(range(len(STATE_NAMES)), STATE_NAMES)
    axes[3].legend(loc="upper right")
    axes[4].plot(t, record.foot_force_n[:, 0], lw=0.8, label="left")
    axes[4].plot(t, record.foot_force_n[:, 1], lw=0.8, label="right")
    axes[4].set_ylabel("foot normal force (N)")
    axes[4].set_xlabel("time (s)")
    axes[4].legend(loc="upper right")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_lateral_series(record, title: str = ""):
    """A 3D robot's lateral motion against time: hip position y, lateral hip speed, body roll
    (from the base quaternion, about +x, positive lifting the left side); returns the figure."""
    t = record.t_s
    y = record.q[:, 1]
    qx, qy, qz, qw = record.q[:, 3], record.q[:, 4], record.q[:, 5], record.q[:, 6]
    roll = np.arctan2(2.0 * (qw * qx + qy * qz), 1.0 - 2.0 * (qx * qx + qy * qy))
    fig, axes = plt.subplots(3, 1, figsize=(9, 6), sharex=True)
    axes[0].plot(t, y, lw=0.8)
    axes[0].set_ylabel("hip y (m)")
    axes[1].plot(t, np.gradient(y, t) if len(t) > 1 else np.zeros_like(t), lw=0.8)
    axes[1].set_ylabel("lateral speed (m/s)")
    axes[2].plot(t, np.degrees(roll), lw=0.8)
    axes[2].set_ylabel("roll (deg)")
    axes[2].set_xlabel("time (s)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def stick_points(robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """(x, z) polylines of the trunk and of each leg (hip, knee, ankle, heel, toe), planar robot."""
    spec = robot.spec
    x, z, pitch = q[0], q[1], q[2]
    trunk = 2.0 * spec.body_com_above_hip_m
    out = {"trunk": np.array([[x, z], [x + trunk * math.sin(pitch), z + trunk * math.cos(pitch)]])}
    for side in ("left", "right"):
        i = robot.joint_q_index(f"{side}_hip")
        th1 = pitch + q[i]
        th2 = th1 + q[i + 1]
        phi = th2 + q[i + 2]
        knee = (x - spec.thigh_length_m * math.sin(th1), z - spec.thigh_length_m * math.cos(th1))
        ankle = (
            knee[0] - spec.shin_length_m * math.sin(th2),
            knee[1] - spec.shin_length_m * math.cos(th2),
        )

        def sole(dx: float, ankle=ankle, phi=phi) -> tuple[float, float]:
            dz = -spec.sole_below_ankle_m
            return (
                ankle[0] + math.cos(phi) * dx + math.sin(phi) * dz,
                ankle[1] - math.sin(phi) * dx + math.cos(phi) * dz,
            )

        heel = sole(-spec.heel_behind_ankle_m)
        toe = sole(spec.toe_ahead_of_ankle_m)
        out[side] = np.array([[x, z], knee, ankle, heel, toe, ankle])
    return out


def plot_stick_strip(record, robot, n_frames: int = 12, title: str = ""):
    """Stick figures of the walk at evenly spaced times, where they were; returns the figure."""
    if not robot.planar:
        return plot_stick_strip_3d(record, robot, n_frames, title)
    n = len(record.t_s)
    frames = np.linspace(0, n - 1, min(n_frames, n)).astype(int)
    span = record.q[-1, 0] - record.q[0, 0]
    fig, ax = plt.subplots(figsize=(max(6.0, 2.0 + 2.5 * abs(span)), 3.5))
    colors = plt.cm.viridis(np.linspace(0, 1, len(frames)))
    for color, i in zip(colors, frames, strict=False):
        pts = stick_points(robot, record.q[i])
        ax.plot(pts["trunk"][:, 0], pts["trunk"][:, 1], color=color, lw=2.5)
        ax.plot(pts["left"][:, 0], pts["left"][:, 1], color=color, lw=1.5)
        ax.plot(pts["right"][:, 0], pts["right"][:, 1], color=color, lw=1.5, ls="--")
    lo, hi = ax.get_xlim()
    ax.plot([lo, hi], [0.0, 0.0], color="k", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


def plot_stick_strip_3d(record, robot, n_frames: int = 12, title: str = ""):
    """The strip of a 3D robot: its skeleton from the side (x-z) and from behind (y-z).

    Left leg solid, right leg dashed, as in the planar strip; colour runs with time.
    """
    from biped.viz.animate import RIGHT_COLOR, Skeleton, figure_points

    skeleton = Skeleton.of(robot)
    data = robot.model.createData()
    n = len(record.t_s)
    frames = np.linspace(0, n - 1, min(n_frames, n)).astype(int)
    span = record.q[-1, 0] - record.q[0, 0]
    fig, (side, back) = plt.subplots(
        1, 2, figsize=(max(6.0, 2.0 + 2.5 * abs(span)) + 4.0, 4.0),
        gridspec_kw={"width_ratios": [max(2.0, 1.0 + 2.5 * abs(span)), 1.5]},
    )  # fmt: skip
    colors = plt.cm.viridis(np.linspace(0, 1, len(frames)))
    for color, i in zip(colors, frames, strict=False):
        for p0, p1, side_color in figure_points(robot, skeleton, data, record.q[i]):
            style = "--" if side_color == RIGHT_COLOR else "-"
            for ax, h in ((side, 0), (back, 1)):
                ax.plot([p0[h], p1[h]], [p0[2], p1[2]], color=color, lw=1.5, ls=style)
    for ax, label in ((side, "x (m)"), (back, "y (m)")):
        lo, hi = ax.get_xlim()
        ax.plot([lo, hi], [0.0, 0.0], color="k", lw=1)
        ax.set_aspect("equal")
        ax.set_xlabel(label)
        ax.set_ylabel("z (m)")
    side.set_title("side (x-z)")
    back.set_title("from behind (y-z)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def save_walk_figures(
    record, robot, out_dir: str, title: str = "", stem: str = "walk"
) -> list[str]:
    """Write ``{stem}_time_series.png`` and ``{stem}_sticks.png`` into ``out_dir`` (a 3D robot's
    also ``{stem}_lateral.png``); their paths."""
    path = Path(out_dir)
    path.mkdir(parents=True, exist_ok=True)
    written = []
    fig = plot_time_series(record, title)
    name = path / f"{stem}_time_series.png"
    fig.savefig(name, dpi=110)
    plt.close(fig)
    written.append(str(name))
    if not robot.planar:
        fig = plot_lateral_series(record, title)
        name = path / f"{stem}_lateral.png"
        fig.savefig(name, dpi=110)
        plt.close(fig)
        written.append(str(name))
    # The strip shows the last two seconds, where the gait has settled.
    keep = record.t_s >= record.t_s[-1] - 2.0
    sub = _slice(record, keep)
    fig = plot_stick_strip(sub, robot, title=title)
    name = path / f"{stem}_sticks.png"
    fig.savefig(name, dpi=110)
    plt.close(fig)
    written.append(str(name))
    return written


def _slice(record, mask: np.ndarray):
    from dataclasses import fields, replace

    changes = {
        f.name: getattr(record, f.name)[mask]
        for f in fields(record)
        if isinstance(getattr(record, f.name), np.ndarray)  # not the terrain
    }
    return replace(record, **changes)

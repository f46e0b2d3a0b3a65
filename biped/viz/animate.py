"""Stick-figure animations of a motion, for any robot of :mod:`biped.robots`, planar or 3D.

The figure is read off the Pinocchio model, not drawn by hand per robot: a segment from every
joint to its parent, the trunk from the base up to twice the height of its centre of mass, and
each foot as the outline of its contact points. Planar robots are drawn from the side (x-z); 3D
robots in a matplotlib 3D view, with the ground grid and the track of the base. The view follows
the base.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402
from matplotlib import animation  # noqa: E402

from biped.robots.robot import Robot  # noqa: E402

LEFT_COLOR = "tab:blue"
RIGHT_COLOR = "tab:red"
BODY_COLOR = "0.2"


@dataclass(frozen=True)
class Skeleton:
    """Which world points make up the stick figure of a robot.

    Attributes
    ----------
    segments : list of (int, int, str)
        Pairs of joint ids joined by a line, and the line's colour.
    trunk_top_m : numpy.ndarray
        Shape (3,), the top of the trunk in the base body's frame (m).
    trunk_joint : int
        The joint that carries the trunk.
    feet : dict of str to list of int
        Contact-point frame ids of each foot, in drawing order (a closed outline).
    """

    segments: list[tuple[int, int, str]]
    trunk_top_m: np.ndarray
    trunk_joint: int
    feet: dict[str, list[int]]

    @classmethod
    def of(cls, robot: Robot) -> Skeleton:
        """The skeleton of ``robot``."""
        model = robot.model
        trunk = model.getFrameId("body")
        trunk_joint = model.frames[trunk].parentJoint
        com = model.inertias[trunk_joint].lever
        segments = []
        for j in range(1, model.njoints):
            parent = model.parents[j]
            if parent == 0 or np.linalg.norm(model.jointPlacements[j].translation) < 1e-9:
                if parent != trunk_joint:
                    continue
            name = model.names[j]
            color = LEFT_COLOR if name.startswith("left") else RIGHT_COLOR
            segments.append((parent, j, BODY_COLOR if parent == trunk_joint else color))
        feet = {}
        for side in ("left", "right"):
            ids = [robot.contact_points[i].frame_id for i in robot.contact_points_of(side)]
            if len(ids) == 4:  # sole corners: front-left, front-right, back-left, back-right
                ids = [ids[0], ids[1], ids[3], ids[2]]
            feet[side] = ids
        return cls(segments, 2.0 * np.asarray(com), trunk_joint, feet)


def figure_points(robot: Robot, skeleton: Skeleton, data: pin.Data, q: np.ndarray):
    """World coordinates of the figure at ``q``: lines as a list of ((3,), (3,), colour)."""
    pin.framesForwardKinematics(robot.model, data, q)
    lines = []
    for a, b, color in skeleton.segments:
        lines.append((data.oMi[a].translation.copy(), data.oMi[b].translation.copy(), color))
    base = data.oMi[skeleton.trunk_joint]
    lines.append((base.translation.copy(), base.act(skeleton.trunk_top_m), BODY_COLOR))
    for side, ids in skeleton.feet.items():
        color = LEFT_COLOR if side == "left" else RIGHT_COLOR
        pts = [data.oMf[i].translation.copy() for i in ids]
        ankle = data.oMi[robot.model.frames[ids[0]].parentJoint].translation.copy()
        for p0, p1 in zip(pts, pts[1:] + pts[:1], strict=True):
            lines.append((p0, p1, color))
        lines.append((ankle, pts[0], color))
        lines.append((ankle, pts[-1], color))
    return lines


def animate(
    robot: Robot,
    t_s: np.ndarray,
    q: np.ndarray,
    path: str | Path,
    fps: int = 25,
    speed: float = 1.0,
    terrain=None,
    title: str = "",
) -> Path:
    """Write a stick-figure animation of the motion ``q`` (n, nq) at times ``t_s`` (n,).

    A ``.gif`` is written with Pillow (always available with matplotlib); ``.mp4`` needs ffmpeg.
    ``speed`` > 1 plays faster than real time.

    Raises
    ------
    ValueError
        For mismatched shapes, an unknown suffix, or ``.mp4`` without ffmpeg.
    """
    path = Path(path)
    t_s = np.asarray(t_s, dtype=float)
    q = np.asarray(q, dtype=float)
    if q.ndim != 2 or q.shape[1] != robot.nq or len(t_s) != len(q) or len(q) < 2:
        raise ValueError(
            f"animate needs t_s (n,) and q (n, {robot.nq}) with n >= 2, got {t_s.shape}, {q.shape}"
        )
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"animation path must end in .gif or .mp4, got {path.name!r}")
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise ValueError("writing .mp4 needs ffmpeg on the PATH; write a .gif instead")
    frame_times = np.arange(t_s[0], t_s[-1], speed / fps)
    indices = np.searchsorted(t_s, frame_times).clip(0, len(t_s) - 1)

    skeleton = Skeleton.of(robot)
    data = robot.model.createData()
    if not robot.planar:
        anim, fig = _animate_3d(robot, skeleton, data, t_s, q, indices, frame_times, title)
        _save(anim, fig, path, suffix, fps)
        return path
    views = (
        [(0, 2, "side (x-z)")] if robot.planar else [(0, 2, "side (x-z)"), (1, 2, "front (y-z)")]
    )
    fig, axes = plt.subplots(1, len(views), figsize=(5 * len(views), 4.5), squeeze=False)
    axes = axes[0]
    n_lines = len(figure_points(robot, skeleton, data, q[0]))
    artists = []
    for ax, (_, _, label) in zip(axes, views, strict=True):
        ax.set_aspect("equal")
        ax.set_title(f"{title} {label}".strip())
        ax.set_xlabel("m")
        artists.append([ax.plot([], [], lw=2.5, solid_capstyle="round")[0] for _ in range(n_lines)])
    (ground_line,) = axes[0].plot([], [], color="0.5", lw=1)
    clock = axes[0].text(0.02, 0.95, "", transform=axes[0].transAxes, va="top")
    half_width = 0.9

    def draw(frame: int):
        k = indices[frame]
        lines = figure_points(robot, skeleton, data, q[k])
        base = q[k][0]
        # The view rises and falls with the ground under the base (slopes, stairs).
        floor = 0.0 if terrain is None else terrain.height_m(base)
        for ax, lines_art, (h, v, _) in zip(axes, artists, views, strict=True):
            centre = base if h == 0 else q[k][1]
            ax.set_xlim(centre - half_width, centre + half_width)
            ax.set_ylim(floor - 0.1, floor + 1.5)
            for art, (p0, p1, color) in zip(lines_art, lines, strict=True):
                art.set_data([p0[h], p1[h]], [p0[v], p1[v]])
                art.set_color(color)
        xs = np.linspace(base - half_width, base + half_width, 50)
        zs = [0.0] * len(xs) if terrain is None else [terrain.height_m(x) for x in xs]
        ground_line.set_data(xs, zs)
        clock.set_text(f"t = {t_s[k]:.2f} s")
        return [a for group in artists for a in group] + [ground_line, clock]

    anim = animation.FuncAnimation(fig, draw, frames=len(frame_times), blit=False)
    _save(anim, fig, path, suffix, fps)
    return path


def _save(anim, fig, path: Path, suffix: str, fps: int) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = (
        animation.PillowWriter(fps=fps) if suffix == ".gif" else animation.FFMpegWriter(fps=fps)
    )
    anim.save(str(path), writer=writer, dpi=72)
    plt.close(fig)


def _animate_3d(robot, skeleton, data, t_s, q, indices, frame_times, title):
    """A 3D view (matplotlib ``projection="3d"``) that follows the base."""
    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    ax.set_title(title)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=15.0, azim=-60.0)
    n_lines = len(figure_points(robot, skeleton, data, q[0]))
    artists = [ax.plot([], [], [], lw=2.5, solid_capstyle="round")[0] for _ in range(n_lines)]
    (track,) = ax.plot([], [], [], color="0.6", lw=1)
    grid = [ax.plot([], [], [], color="0.85", lw=0.8)[0] for _ in range(14)]
    clock = ax.text2D(0.02, 0.95, "", transform=ax.transAxes, va="top")
    half = 0.6

    def draw(frame: int):
        k = indices[frame]
        lines = figure_points(robot, skeleton, data, q[k])
        bx, by = q[k][0], q[k][1]
        ax.set_xlim(bx - half, bx + half)
        ax.set_ylim(by - half, by + half)
        ax.set_zlim(0.0, 1.2)
        for art, (p0, p1, color) in zip(artists, lines, strict=True):
            art.set_data_3d([p0[0], p1[0]], [p0[1], p1[1]], [p0[2], p1[2]])
            art.set_color(color)
        track.set_data_3d(q[: k + 1, 0], q[: k + 1, 1], np.zeros(k + 1))
        ticks = np.arange(np.floor((bx - half) / 0.2) * 0.2, bx + half, 0.2)[:7]
        for line, x in zip(grid[:7], ticks, strict=False):
            line.set_data_3d([x, x], [by - half, by + half], [0.0, 0.0])
        ticks = np.arange(np.floor((by - half) / 0.2) * 0.2, by + half, 0.2)[:7]
        for line, y in zip(grid[7:], ticks, strict=False):
            line.set_data_3d([bx - half, bx + half], [y, y], [0.0, 0.0])
        clock.set_text(f"t = {t_s[k]:.2f} s")
        return artists + [track, clock, *grid]

    anim = animation.FuncAnimation(fig, draw, frames=len(frame_times), blit=False)
    return anim, fig

"""Figures of the discretization (matplotlib, optional dependency of the ``train`` extra).

``python -m snake_env.figures shapes --out docs/figures/shape_gallery.png`` (``make
fig-shapes``) draws the shape gallery: for every shape family of ``snake_env.SHAPES`` (the
joint baseline has no curve) its curve and the chain of the 8-segment SEA Snake fitted to it
by the env's own controller, at three parameter settings and, for families with a phase, three
phases; a last column shows the side view of the middle setting.

``python -m snake_env.figures fig2 --out docs/figures/fig2_bezier_chain.png`` redraws Fig. 2 of
Andersson (2008): the degree-6 Bezier curve of the paper's example and the chain of 30 joints
(odd links 1.25, even links 0) fitted to it with ``theta_x0 = pi / 4``. Joints are marked and
every block carries its frame (x red, y green, z blue) from forward kinematics of the fitted
angles, so the figure also shows that the angles reproduce the chain.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from snake_env.curves import BezierCurve
from snake_env.discretization import Fit, discretize, rotation

__all__ = [
    "PAPER_CONTROL_POINTS",
    "block_frames",
    "fig2",
    "gallery_settings",
    "main",
    "paper_example",
    "shape_gallery",
]

#: Control points of the paper's example curve (eq. 19).
PAPER_CONTROL_POINTS = np.array(
    [(4, 4, 0), (4, -4, 0), (-4, -4, 0), (-4, 4, 0), (0, 0, 4), (4, -4, 6), (4, 4, 8)], float
)


def paper_example(
    n_joints: int = 30, odd_link: float = 1.25, theta_x0: float = np.pi / 4
) -> tuple[BezierCurve, np.ndarray, Fit]:
    """The paper's curve, link lengths and fitted chain (defaults: Fig. 2)."""
    curve = BezierCurve(PAPER_CONTROL_POINTS)
    lengths = np.zeros(n_joints - 1)
    lengths[0::2] = odd_link
    return curve, lengths, discretize(curve, lengths, theta_x0=theta_x0)


def block_frames(fit: Fit) -> np.ndarray:
    """World rotation of every block ``(M, 3, 3)``: the frame after joints ``2k - 1, 2k``.

    Block ``k`` is the frame whose x axis points along link ``k`` (the frame after joint 1
    for the head block, after the universal joint ``(2k - 2, 2k - 1)`` for the others).
    """
    rot = (
        rotation("z", fit.base_angles[0])
        @ rotation("y", fit.base_angles[1])
        @ rotation("x", fit.base_angles[2])
    )
    frames = []
    for j, theta in enumerate(fit.joint_angles[:-1]):  # joint j + 1 turns, link j + 1 follows
        rot = rot @ rotation("z" if j % 2 == 0 else "y", theta)
        if j % 2 == 0:  # after an odd joint: the frame of the block along odd link j + 1
            frames.append(rot)
    return np.array(frames)


def fig2(out: str | Path, theta_x0: float = np.pi / 4, dpi: int = 150) -> Path:
    """Draw the paper's Fig. 2 (curve, fitted 30-joint chain, block frames) into ``out``.

    Args:
        out: PNG path (parent directories are created).
        theta_x0: the free roll angle of the chain (the paper uses pi / 4).
        dpi: resolution.

    Returns:
        The path written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curve, _, fit = paper_example(theta_x0=theta_x0)
    t = np.linspace(*curve.t_span, 400)
    pts = curve(t)
    joints = np.concatenate([fit.points[:1], fit.points[1::2]])  # the M + 1 distinct joints
    frames = block_frames(fit)

    fig = plt.figure(figsize=(7.0, 6.4), dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    cp = PAPER_CONTROL_POINTS
    ax.plot(*cp.T, ":", color="0.6", lw=0.8, label="control polygon")
    ax.scatter(*cp.T, color="0.6", s=8, depthshade=False)
    ax.plot(*pts.T, color="tab:blue", lw=1.2, label="Bezier curve (eq. 19)")
    ax.plot(*joints.T, color="k", lw=1.6, label=f"chain: {fit.t.size} joints, odd links 1.25")
    ax.scatter(*joints.T, color="tab:orange", s=18, depthshade=False, zorder=5, label="joints")
    scale = 0.6
    for colour, axis in zip(("tab:red", "tab:green", "tab:blue"), range(3), strict=True):
        starts = joints[:-1]
        vec = scale * frames[:, :, axis]
        ax.quiver(*starts.T, *vec.T, color=colour, lw=0.8, arrow_length_ratio=0.0)
    # equal axes: a cube around the curve and its control points
    everything = np.concatenate([pts, cp])
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo)) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.view_init(elev=22, azim=-58)
    ax.set_title(
        "Andersson (2008), Fig. 2: Bezier curve and fitted chain\n"
        f"theta_x0 = {theta_x0 / np.pi:.3g} pi; block frames x / y / z = red / green / blue",
        fontsize=10,
    )
    ax.legend(loc="upper left", fontsize=8)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    plt.close(fig)
    return out


def gallery_settings(dim: int) -> list[tuple[str, np.ndarray]]:
    """The gallery's three normalized actions of a ``dim``-parameter family (named)."""
    rng = np.random.default_rng(7)
    return [
        ("neutral (all 0)", np.zeros(dim)),
        ("all +0.5", np.full(dim, 0.5)),
        ("random (seed 7)", rng.uniform(-0.8, 0.8, dim)),
    ]


def _controller(shape: str, m: int = 8):
    """The env's controller of ``shape`` for the ``m``-segment SEA Snake."""
    from snake_env.control import make_controller
    from snake_env.robot import SEA_SNAKE

    links = np.zeros(2 * m - 1)
    links[0::2] = SEA_SNAKE.length
    lim = np.full(2 * (m - 1), SEA_SNAKE.joint_limit)
    return make_controller(shape, m, m * SEA_SNAKE.length, links, (-lim, lim))


def _chains(shape: str, action: np.ndarray, phases: Sequence[float]):
    """Curve points and fitted chain joints (shape frame) of ``action`` at each phase."""
    ctrl = _controller(shape)
    out = []
    for phase in phases:
        ctrl.reset(phase)
        ctrl.step(action, 0.0)  # fit the action's curve at this phase (dt = 0: no advance)
        fit = ctrl._fit
        params = ctrl.family.from_normalized(action)
        if ctrl.family.phase_drives_roll:
            curve = ctrl.family.curve(params, 0.0)
        else:
            curve = ctrl.family.curve(params, phase)
        t_end = min(curve.t_span[1], curve.t_span[0] + 1.2 * (fit.t[-1] - curve.t_span[0]))
        t = np.linspace(curve.t_span[0], t_end, 300)  # the fitted stretch and a little more
        pts = np.asarray(curve(t)).reshape(-1, 3)
        joints = np.concatenate([fit.points[:1], fit.points[1::2]])
        out.append((pts, joints))
    return ctrl.family, out


def shape_gallery(out: str | Path, dpi: int = 110) -> Path:
    """Draw the shape gallery (see the module docstring) into ``out`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from snake_env.control import SHAPES

    families = [s for s in SHAPES if s != "joint"]
    fig, axes = plt.subplots(len(families), 4, figsize=(13, 2.6 * len(families)), dpi=dpi)
    colours = ("tab:blue", "tab:orange", "tab:green")
    for row, shape in enumerate(families):
        family = _controller(shape).family
        for col in range(4):
            ax = axes[row, col]
            name, action = gallery_settings(family.dim)[min(col, 1) if col == 3 else col]
            phases = (0.0, 2.0 * np.pi / 3, 4.0 * np.pi / 3) if family.has_phase else (0.0,)
            _, chains = _chains(shape, action, phases)
            a, b = (0, 2) if col == 3 else (0, 1)  # side view (x, z) in the last column
            for k, (pts, joints) in enumerate(chains):
                c = colours[k]
                ax.plot(pts[:, a], pts[:, b], color=c, lw=0.8, alpha=0.45)
                ax.plot(joints[:, a], joints[:, b], "-o", color=c, lw=1.8, ms=3)
                ax.plot(joints[:1, a], joints[:1, b], "s", color="k", ms=4)
            ax.set_aspect("equal", adjustable="datalim")
            ax.tick_params(labelsize=6)
            physical = family.from_normalized(action)
            if family.dim <= 5:
                values = ", ".join(
                    f"{p.name} {v:.2g}" for p, v in zip(family.params, physical, strict=True)
                )
            else:
                names = ", ".join(p.name for p in family.params[:3])
                values = f"{family.dim} parameters ({names}, ...)"
            if family.phase_drives_roll:
                values += "; the phase rolls the body about the curve"
            if len(values) > 70:  # two lines, broken at the separator nearest the middle
                seps = [i + 2 for i in range(len(values)) if values[i : i + 2] in (", ", "; ")]
                cut = min(seps, key=lambda i: abs(i - len(values) // 2))
                values = values[:cut] + "\n" + values[cut:]
            view = "side view (x, z)" if col == 3 else "top view (x, y)"
            ax.set_title(f"{shape}: {name}, {view}\n{values}", fontsize=6.5)
    fig.suptitle(
        "Shape families: curve (thin) and fitted 8-segment chain (joints), head = black square; "
        "phases 0, 2pi/3, 4pi/3 in blue / orange / green",
        fontsize=9,
    )
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    plt.close(fig)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: ``python -m snake_env.figures {fig2,shapes} --out PATH``."""
    ap = argparse.ArgumentParser(prog="python -m snake_env.figures", description=__doc__)
    sub = ap.add_subparsers(dest="figure", required=True)
    p2 = sub.add_parser("fig2", help="the paper's Bezier curve and the fitted 30-joint chain")
    p2.add_argument("--out", type=Path, default=Path("docs/figures/fig2_bezier_chain.png"))
    p2.add_argument("--theta-x0", type=float, default=np.pi / 4)
    p2.add_argument("--dpi", type=int, default=150)
    ps = sub.add_parser("shapes", help="the shape gallery: every family's curve and chain")
    ps.add_argument("--out", type=Path, default=Path("docs/figures/shape_gallery.png"))
    ps.add_argument("--dpi", type=int, default=110)
    args = ap.parse_args(argv)
    if args.figure == "fig2":
        path = fig2(args.out, theta_x0=args.theta_x0, dpi=args.dpi)
    else:
        path = shape_gallery(args.out, dpi=args.dpi)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

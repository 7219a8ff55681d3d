"""Plan drawings with matplotlib (headless Agg).

Rooms with side lengths, names and areas, door symbols, camera positions and viewing
directions, and a scale bar. Plan coordinates (``x = X_world``, ``y = -Z_world``, metres) are
drawn with x to the right and y up.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from griha.io import Plan

__all__ = ["Camera", "draw_plan", "layout_edges", "write_plan_images", "write_boundary_overlay"]

#: A camera to draw: (plan position (2,), unit view direction (2,), frame id, kind).
Camera = tuple[NDArray[np.float64], NDArray[np.float64], str, str]


def _axes():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 8))
    ax.set_aspect("equal")
    return fig, ax


def _scale_bar(ax, xmin: float, ymin: float, span: float) -> None:
    length = float(10 ** np.floor(np.log10(max(span / 4, 1e-3))))
    for m in (5, 2):
        if m * length <= span / 3:
            length *= m
            break
    ax.plot([xmin, xmin + length], [ymin, ymin], color="k", lw=3, solid_capstyle="butt")
    ax.text(xmin + length / 2, ymin, f"{length:g} m", ha="center", va="bottom", fontsize=8)


def draw_plan(
    plan: Plan,
    *,
    cameras: list[Camera] | None = None,
    ground_truth: Plan | None = None,
    title: str | None = None,
):
    """A matplotlib figure of ``plan``.

    Args:
        plan: the plan to draw (polygons in metres).
        cameras: cameras to mark with their viewing direction.
        ground_truth: drawn dashed underneath when given.
        title: figure title.

    Returns:
        The matplotlib Figure (close it with ``matplotlib.pyplot.close``).
    """
    from griha.metrics.plan import polygon_area

    fig, ax = _axes()
    pts = [r.polygon for r in plan.rooms]
    if ground_truth is not None:
        for r in ground_truth.rooms:
            p = np.vstack([r.polygon, r.polygon[:1]])
            ax.plot(p[:, 0], p[:, 1], ls="--", color="0.6", lw=1)
        pts += [r.polygon for r in ground_truth.rooms]
    for r in plan.rooms:
        p = np.vstack([r.polygon, r.polygon[:1]])
        ax.fill(p[:, 0], p[:, 1], color="#dde8f4", zorder=1)
        ax.plot(p[:, 0], p[:, 1], color="k", lw=2, zorder=2)
        c = r.polygon.mean(0)
        ax.text(c[0], c[1], f"{r.id}\n{polygon_area(r.polygon):.2f} m²", ha="center",
                va="center", fontsize=9, zorder=5)
        for i in range(len(r.polygon)):
            a, b = r.polygon[i], r.polygon[(i + 1) % len(r.polygon)]
            d = b - a
            length = float(np.linalg.norm(d))
            if length < 1e-6:
                continue
            n = np.array([d[1], -d[0]]) / length  # outward for CCW
            m = (a + b) / 2 - 0.18 * n
            ang = float(np.degrees(np.arctan2(d[1], d[0])))
            if ang > 90 or ang < -90:
                ang += 180
            ax.text(m[0], m[1], f"{length:.2f} m", rotation=ang, ha="center", va="center",
                    fontsize=7, color="#333", zorder=5)
    for door in plan.doors:
        w = door.width or 0.9
        ax.add_patch(
            __import__("matplotlib.patches", fromlist=["Circle"]).Circle(
                door.center, w / 2, fill=False, color="#b5651d", lw=1.2, zorder=4)
        )
        ax.plot(*door.center, marker="s", color="#b5651d", ms=5, zorder=4)
    for pos, view, _fid, kind in cameras or []:
        ax.plot(*pos, marker="o", ms=4, color="#c00" if kind == "corner" else "#080", zorder=6)
        ax.arrow(pos[0], pos[1], 0.5 * view[0], 0.5 * view[1], head_width=0.1, lw=0.8,
                 color="#c00" if kind == "corner" else "#080", zorder=6)
    if pts:
        allp = np.concatenate(pts)
        lo, hi = allp.min(0), allp.max(0)
        span = float(max(hi - lo))
        _scale_bar(ax, lo[0], lo[1] - 0.08 * span - 0.3, span)
        ax.set_xlim(lo[0] - 0.1 * span - 0.5, hi[0] + 0.1 * span + 0.5)
        ax.set_ylim(lo[1] - 0.15 * span - 0.6, hi[1] + 0.1 * span + 0.5)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


def write_plan_images(
    fig_or_plan: Any, out_dir: str | Path, stem: str = "plan", **kw: Any
) -> list[Path]:
    """Write ``<stem>.svg`` and ``<stem>.png`` (150 dpi) of a figure or a plan."""
    import matplotlib.pyplot as plt

    fig = draw_plan(fig_or_plan, **kw) if isinstance(fig_or_plan, Plan) else fig_or_plan
    out = Path(out_dir)
    paths = [out / f"{stem}.svg", out / f"{stem}.png"]
    fig.savefig(paths[0])
    fig.savefig(paths[1], dpi=150)
    plt.close(fig)
    return paths


def write_boundary_overlay(
    path: str | Path,
    before: NDArray[np.float64],
    after: NDArray[np.float64],
    polygon: NDArray[np.float64] | None,
    camera: Camera | None = None,
    title: str = "",
    *,
    size: int = 480,
) -> Path:
    """PNG of one photo's boundary points in the plan before and after regularisation.

    Before in red, after in green, with its room's polygon (black), the camera and its view
    direction (blue) and a 1 m scale bar; drawn with OpenCV (one overlay per photo, so it must
    be fast). Plan y points up in the image.
    """
    import cv2

    pts = [p for p in (before, after, polygon) if p is not None and len(p)]
    if camera is not None:
        pts.append(camera[0][None])
    allp = np.concatenate(pts) if pts else np.zeros((1, 2))
    lo, hi = allp.min(0), allp.max(0)
    span = float(max(hi - lo)) + 1.0
    scale = (size - 40) / span
    origin = (lo + hi) / 2

    def px(p: NDArray[np.float64]) -> NDArray[np.int32]:
        q = (np.asarray(p, dtype=np.float64) - origin) * scale
        return np.stack([size / 2 + q[..., 0], size / 2 - q[..., 1]], -1).round().astype(np.int32)

    img = np.full((size, size, 3), 255, np.uint8)
    if polygon is not None:
        cv2.polylines(img, [px(polygon)], True, (0, 0, 0), 1, cv2.LINE_AA)
    for p, colour in ((before, (40, 40, 220)), (after, (40, 170, 40))):
        for u, v in px(p).reshape(-1, 2) if len(p) else []:
            cv2.circle(img, (int(u), int(v)), 1, colour, -1)
    if camera is not None:
        pos, view, _, _ = camera
        a, b = px(pos), px(np.asarray(pos) + 0.5 * np.asarray(view))
        cv2.arrowedLine(img, tuple(int(x) for x in a), tuple(int(x) for x in b), (200, 60, 0),
                        2, cv2.LINE_AA, tipLength=0.3)
    bar = int(round(scale))
    cv2.line(img, (10, size - 12), (10 + bar, size - 12), (0, 0, 0), 3)
    cv2.putText(img, "1 m", (12, size - 18), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1)
    cv2.putText(img, f"{title}  red: before, green: after", (8, 16),
                cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.imwrite(str(path), img)
    return Path(path)


def layout_edges(image: NDArray[np.uint8], labels: NDArray, colour: tuple[int, int, int],
                 ) -> NDArray[np.uint8]:
    """A copy of ``image`` (H, W, 3) with the borders between a label map's regions drawn.

    ``labels``: (H, W) contract label map (any integer labels); a pixel is on a border when
    its right or lower neighbour has another label. ``colour``: in the image's channel order.

    >>> img = np.zeros((2, 3, 3), np.uint8)
    >>> layout_edges(img, np.array([[1, 1, 3], [1, 1, 3]]), (0, 255, 0))[:, :, 1].tolist()
    [[0, 255, 0], [0, 255, 0]]
    """
    lab = np.asarray(labels)
    if lab.shape != image.shape[:2]:
        raise ValueError(f"labels {lab.shape} and image {image.shape[:2]} differ in size")
    edge = np.zeros(lab.shape, bool)
    edge[:, :-1] |= lab[:, :-1] != lab[:, 1:]
    edge[:-1] |= lab[:-1] != lab[1:]
    out = image.copy()
    out[edge] = colour
    return out

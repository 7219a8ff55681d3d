"""Named tiny fixtures with exact answers: rooms rendered by ray casting into capture folders.

``square_room`` (4 x 3 m), ``l_building`` (three rooms forming an L, sharing 0.1 m walls) and
``degenerate_room`` (a 4 x 0.3 m sliver) are plan polygons in metres; :func:`write_fixture_capture`
photographs every room with the capture protocol (one photo into each corner from well inside
the room, one door photo) and writes a contract capture folder with exact layout, depth, door
boxes and ``ground_truth.json``. These are the hand-made fixtures of the back end's tests and
its fallback benchmark data; the synthetic world (:mod:`griha.synth`) is the real benchmark.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from griha.geometry.camera import quat_from_yaw_pitch_roll
from griha.geometry.raycast import door_box, render_room

__all__ = [
    "FixtureRoom",
    "square_room",
    "l_building",
    "degenerate_room",
    "corner_camera",
    "write_fixture_capture",
]


@dataclass
class FixtureRoom:
    """A room of a fixture.

    Its id, (N, 2) CCW plan polygon (metres) and doors as ``(side index, fraction along the
    side, width in metres)``.
    """

    id: str
    polygon: NDArray[np.float64]
    doors: list[tuple[int, float, float]] = field(default_factory=list)


def square_room() -> list[FixtureRoom]:
    """One 4 x 3 m room with a 0.9 m door in its bottom wall (centre at (2, 0))."""
    return [FixtureRoom("room", np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float),
                        [(0, 0.5, 0.9)])]


def l_building(wall: float = 0.1) -> list[FixtureRoom]:
    """Three rooms in an L.

    A 4 x 3 m room, a 3 x 3 m room to its right, a 4 x 2.5 m room above the first, separated by
    ``wall``-thick partitions; the building's hull has a diagonal edge.
    """
    w = wall
    return [
        FixtureRoom("a", np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float), [(0, 0.5, 0.9)]),
        FixtureRoom("b", np.array([[4 + w, 0], [7 + w, 0], [7 + w, 3], [4 + w, 3]], float),
                    [(0, 0.3, 1.0)]),
        FixtureRoom("c", np.array([[0, 3 + w], [4, 3 + w], [4, 5.5 + w], [0, 5.5 + w]], float),
                    [(3, 0.5, 0.8)]),
    ]


def degenerate_room() -> list[FixtureRoom]:
    """A 4 x 0.3 m sliver: too narrow to stand in and photograph corners properly."""
    return [FixtureRoom("sliver", np.array([[0, 0], [4, 0], [4, 0.3], [0, 0.3]], float))]


def corner_camera(
    polygon: NDArray[np.float64], corner: int, *, back: float = 0.25, height: float = 1.5,
    pitch: float = -0.35,
) -> tuple[NDArray[np.float64], float, float]:
    """Camera of a corner photo: plan position, yaw and pitch (radians).

    The camera stands on the line from the corner through the room's centroid, ``back`` of the
    centroid-to-corner distance beyond the centroid, and looks at the corner.
    """
    c = polygon.mean(0)
    p = c + back * (c - polygon[corner])
    d = polygon[corner] - p
    yaw = float(np.arctan2(-d[0], d[1]))  # view -Z_world = plan +y at yaw 0; yaw>0 turns to -x
    return p, yaw, pitch


def write_fixture_capture(
    out_dir: str | Path,
    rooms: list[FixtureRoom],
    *,
    width: int = 320,
    height: int = 240,
    focal: float = 262.5,
    floor_y: float = -1.5,
    ceiling_height: float = 2.8,
    known_floor: bool = True,
    yaw_noise_deg: float = 0.0,
    position_noise: float = 0.0,
    seed: int = 0,
    world_yaw: float = 0.0,
    world_shift: tuple[float, float] = (0.0, 0.0),
    stand_jitter: float = 0.0,
    height_jitter: float = 0.0,
    height_error: dict[str, float] | None = None,
    pitch: float = -0.35,
    tilt_noise_deg: float = 0.0,
) -> Path:
    """Photograph ``rooms`` with the capture protocol and write a capture folder.

    Args:
        out_dir: the capture folder to create.
        rooms: the fixture's rooms (plan metres, building frame).
        width: image width in pixels.
        height: image height in pixels.
        focal: focal length in pixels (principal point at the image centre).
        floor_y: world Y of the floor; cameras stand 1.5 m above it (see ``height_jitter``).
        ceiling_height: metres above the floor.
        known_floor: write ``floor_y`` into capture.json (else ``null``).
        yaw_noise_deg: standard deviation (degrees) of the yaw error written into
            capture.json (the images are rendered from the true pose).
        position_noise: standard deviation (metres) of the horizontal position error.
        seed: seed of the pose error.
        world_yaw: the tracking frame's yaw against the building (radians).
        world_shift: the tracking frame's origin in the building's plan (metres).
        stand_jitter: corner photos stand ``0.25 +- U(stand_jitter)`` of the centroid-to-corner
            distance beyond the centroid (0: the symmetric protocol, where every wall is seen
            from the same distance by both of its photos).
        height_jitter: metres; true camera heights ``1.5 +- U(height_jitter)``.
        height_error: per room id, metres added to the written camera Y of all its photos (a
            vertical pose drift; the photos are rendered from the true heights).
        pitch: radians, the corner photos' pitch (negative: looking down).
        tilt_noise_deg: standard deviation (degrees) of the pitch and of the roll error
            written into capture.json (gravity's direction as the tracking has it).

    Returns:
        ``out_dir``.
    """
    from PIL import Image

    from griha.io import write_depth_png, write_layout_png

    out = Path(out_dir)
    (out / "images").mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    K = np.array([[focal, 0, (width - 1) / 2], [0, focal, (height - 1) / 2], [0, 0, 1.0]])
    c, s = np.cos(world_yaw), np.sin(world_yaw)
    R = np.array([[c, -s], [s, c]])
    shift = np.asarray(world_shift, dtype=np.float64)

    def to_world_plan(p):
        return (np.asarray(p) - shift) @ R

    frames, gt_rooms, gt_doors = [], [], []
    k = 0
    for room in rooms:
        poly_w = to_world_plan(room.polygon)
        gt_rooms.append({"id": room.id, "polygon": poly_w.tolist()})
        shots = []
        for corner in range(len(room.polygon)):
            back = 0.25 + (rng.uniform(-stand_jitter, stand_jitter) if stand_jitter else 0.0)
            shots.append(("corner", *corner_camera(room.polygon, corner, back=back,
                                                    pitch=pitch)))
        for side, frac, dw in room.doors:
            a, b = room.polygon[side], room.polygon[(side + 1) % len(room.polygon)]
            centre = a + frac * (b - a)
            gt_doors.append({"room": room.id, "center": to_world_plan(centre).tolist(),
                             "width": dw})
            p = room.polygon.mean(0)
            d = centre - p
            shots.append(("door", p, float(np.arctan2(-d[0], d[1])), -0.1))
        for kind, p, yaw, shot_pitch in shots:
            pw = to_world_plan(p)
            yaw_w = yaw - world_yaw
            cam_h = 1.5 + (rng.uniform(-height_jitter, height_jitter) if height_jitter else 0.0)
            t_true = np.array([pw[0], floor_y + cam_h, -pw[1]])
            q_true = quat_from_yaw_pitch_roll(yaw_w, shot_pitch, 0.0)
            lab, dep = render_room(poly_w, K, width, height, t_true, q_true, floor_y,
                                   floor_y + ceiling_height)
            fid = f"f{k:04d}"
            # a smooth vertical grey ramp (96 .. 160): no edges for the line detector, and
            # not the blank photo that stage 1 refuses to show the networks
            ramp = np.linspace(96, 160, height).round().astype(np.uint8)
            Image.fromarray(np.repeat(np.repeat(ramp[:, None, None], width, 1), 3, 2)).save(
                out / "images" / f"{fid}.png"
            )
            write_layout_png(out / "layout" / f"{fid}.png", lab)
            write_depth_png(out / "depth" / f"{fid}.png", dep)
            boxes = []
            for side, frac, dw in room.doors:
                a, b = room.polygon[side], room.polygon[(side + 1) % len(room.polygon)]
                u = (b - a) / np.linalg.norm(b - a)
                centre = a + frac * (b - a)
                bx = door_box(to_world_plan(centre - u * dw / 2),
                              to_world_plan(centre + u * dw / 2), floor_y, 2.0, K, width,
                              height, t_true, q_true)
                if bx is not None:
                    boxes.append(bx)
            t_noisy = t_true + np.array([rng.normal(0, position_noise),
                                         (height_error or {}).get(room.id, 0.0),
                                         rng.normal(0, position_noise)])
            q_noisy = quat_from_yaw_pitch_roll(
                yaw_w + np.radians(rng.normal(0, yaw_noise_deg)) if yaw_noise_deg else yaw_w,
                shot_pitch + (np.radians(rng.normal(0, tilt_noise_deg)) if tilt_noise_deg else 0.0),
                np.radians(rng.normal(0, tilt_noise_deg)) if tilt_noise_deg else 0.0,
            )
            frames.append({
                "id": fid, "image": f"images/{fid}.png", "room": room.id, "kind": kind,
                "pose": {"translation": t_noisy.tolist(), "rotation": q_noisy.tolist()},
                "depth": f"depth/{fid}.png", "layout": f"layout/{fid}.png", "doors": boxes,
            })
            k += 1
    capture = {
        "format": "griha-capture", "version": 1, "device": {"model": "fixture"},
        "intrinsics": {"width": width, "height": height, "fx": focal, "fy": focal,
                       "cx": (width - 1) / 2, "cy": (height - 1) / 2},
        "floor_y": floor_y if known_floor else None,
        "frames": frames,
    }
    (out / "capture.json").write_text(json.dumps(capture, indent=1) + "\n")
    gt = {"format": "griha-plan", "version": 1, "units": "m", "rooms": gt_rooms,
          "doors": gt_doors}
    (out / "ground_truth.json").write_text(json.dumps(gt, indent=1) + "\n")
    return out

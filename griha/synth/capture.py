"""Render one synthetic capture: a whole floor photographed room by room, in the contract format.

Output folder (``shared/capture-format.md``)::

    capture.json        poses as ARCore would report them (drift and jitter unless disabled)
    images/fNNNN.jpg    the photos (JPEG, quality per device)
    depth/fNNNN.png     exact Z depth with furniture (uint16 mm)
    layout/fNNNN.png    exact empty-room layout labels (1 floor, 2 ceiling, 3 + wall edge)
    ground_truth.json   room polygons (inner wall faces) and doors, in the session world frame
    synth.json          generator record: preset, seed, options, true poses, session frame

Randomness comes from independent streams derived from the seed (floor, content, views,
photos, poses), so switching pose noise off or changing the clutter level leaves the floor and
the views unchanged; the same arguments always give byte-identical files.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from griha.io import (
    Capture,
    Frame,
    Intrinsics,
    Pose,
    write_capture,
    write_depth_png,
    write_layout_png,
)
from griha.io.plan import Door, Plan, Room, write_plan
from griha.synth.devices import DEVICES, develop_photo, get_device
from griha.synth.floorplan import FloorSpec, generate_floor, room_edges
from griha.synth.furnish import furnish_room
from griha.synth.materials import MaterialLibrary, PhotoBank
from griha.synth.poses import PoseNoise, SessionFrame, drift_poses, quaternion
from griha.synth.presets import CLUTTER_LEVELS, Preset, get_preset
from griha.synth.protocol import View, plan_room_views
from griha.synth.provenance import renderer_fingerprint
from griha.synth.render import render_view

__all__ = ["SynthOptions", "synthesize_capture", "read_true_poses", "with_true_poses", "STREAMS",
           "MIN_DOOR_PIXELS_FRACTION"]

#: Independent random streams, one per concern (a change in one leaves the others unchanged).
STREAMS = {"floor": 1, "content": 2, "views": 3, "photo": 4, "pose": 5, "session": 6, "device": 7,
           "materials": 8}  # fmt: skip

#: A door is listed in a frame's ``doors`` when this fraction of the image shows its leaf.
MIN_DOOR_PIXELS_FRACTION = 0.002

_PHOTO_BANK: PhotoBank | None = None


def _photo_bank() -> PhotoBank | None:
    global _PHOTO_BANK
    if _PHOTO_BANK is None:
        _PHOTO_BANK = PhotoBank()
    return _PHOTO_BANK if len(_PHOTO_BANK) else None


@dataclass
class SynthOptions:
    """Options of :func:`synthesize_capture`.

    Attributes:
        preset: ``classrooms``, ``offices`` or ``labs`` (or a :class:`Preset`).
        seed: the seed; everything is deterministic from it.
        clutter: ``none``, ``light``, ``heavy`` or None for the preset's default.
        device: device profile name, or None to draw one from the seed.
        width, height: image size, 4:3 (intrinsics scaled from the device's at 640x480), or
            3:4 for the phone held upright: the photo as a portrait-held phone's app shows
            it, a vertical field of view as wide as the landscape's horizontal one (the
            device's intrinsics at ``height`` x ``width``, transposed).
        pose_noise: the drift model (``PoseNoise(enabled=False)`` for exact poses).
        views_per_corner: corner photos per corner (1 in the paper's protocol).
        write_floor_y: write ``floor_y`` (known floor) or leave it null.
        l_shaped: probability of L-shaped rooms (None: the preset's, 0 by default).
        photo_textures: use real-photo texture patches when the datasets are present.
        real_shapes: draw room proportions from the mp3d-layouts rooms when present.
        write_depth, write_layout: write the depth and layout files.
    """

    preset: str | Preset = "offices"
    seed: int = 0
    clutter: str | None = None
    device: str | None = None
    width: int = 640
    height: int = 480
    pose_noise: PoseNoise = field(default_factory=PoseNoise)
    views_per_corner: int = 1
    write_floor_y: bool = True
    l_shaped: float | None = None
    photo_textures: bool = True
    real_shapes: bool = True
    write_depth: bool = True
    write_layout: bool = True


def _rng(seed: int, stream: str, *more: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), STREAMS[stream], *more])


def _walk_lengths(floor: FloorSpec, views: list[View], start: np.ndarray) -> list[float]:
    """Metres walked before each photo: straight lines, through doors between rooms."""
    door_pt = {}
    for room in floor.rooms:
        s, d, n, _ = room_edges(room.polygon)
        dd = room.doors[0]
        door_pt[room.id] = s[dd.wall] + d[dd.wall] * dd.s_center
    out = []
    prev_xy = start
    prev_room = None
    for v in views:
        xy = np.array([v.centre[0], -v.centre[2]])
        if v.room != prev_room:
            pts = [prev_xy]
            if prev_room is not None:
                pts.append(door_pt[prev_room])
            pts += [door_pt[v.room], xy]
            dist = sum(float(np.linalg.norm(b - a)) for a, b in zip(pts[:-1], pts[1:], strict=True))
        else:
            dist = float(np.linalg.norm(xy - prev_xy))
        out.append(dist)
        prev_xy, prev_room = xy, v.room
    return out


def synthesize_capture(out_dir: str | Path, options: SynthOptions, *, overwrite: bool = False,
                       progress=None, timings: list | None = None,
                       floor: FloorSpec | None = None) -> Capture:
    """Generate a floor, photograph it with the paper's protocol and write the capture.

    Args:
        out_dir: the capture folder to write (created).
        options: what to generate.
        overwrite: replace an existing capture in ``out_dir`` (refused otherwise); its
            ``images/``, ``depth/``, ``layout/`` and ``labels/`` folders are removed first.
        progress: optional callable ``(done, total)`` called after each photo.
        timings: optional list; one dict per photo is appended with the seconds (wall clock,
            ``time.perf_counter``) spent rendering (``render``), developing (``develop``) and
            writing (``write``) it.
        floor: a given floor to furnish and photograph instead of a generated one (for
            example a real layout, :func:`griha.synth.structured3d.floor_from_structured3d`);
            every room needs a door. Its rooms are copied, not changed.

    Returns:
        The capture as read back and validated.

    Raises:
        FileExistsError: when ``out_dir`` already holds a capture and ``overwrite`` is False.
        ValueError: for an unknown preset, device or clutter level, or a bad image size.
    """
    out = Path(out_dir)
    if (out / "capture.json").exists():
        if not overwrite:
            raise FileExistsError(f"{out}: already holds a capture.json; refusing to overwrite it")
        import shutil

        for sub in ("images", "depth", "layout", "labels"):  # what an earlier run wrote
            if (out / sub).is_dir():
                shutil.rmtree(out / sub)
    preset = options.preset if isinstance(options.preset, Preset) else get_preset(options.preset)
    clutter = options.clutter or preset.clutter
    if clutter not in CLUTTER_LEVELS:
        raise ValueError(f"unknown clutter level {clutter!r}; expected one of {CLUTTER_LEVELS}")
    if options.width < 16 or options.height < 12:
        raise ValueError(f"image size {options.width}x{options.height} is too small")
    if options.views_per_corner < 1:
        raise ValueError(f"views_per_corner must be at least 1, got {options.views_per_corner}")
    upright = options.height > options.width
    if abs(max(options.width, options.height) * 3 - min(options.width, options.height) * 4) > 4:
        raise ValueError(f"image size {options.width}x{options.height} is not 4:3 or 3:4")
    seed = options.seed
    if options.device is None:
        names = sorted(DEVICES)
        device = DEVICES[names[int(_rng(seed, "device").integers(len(names)))]]
    else:
        device = get_device(options.device)
    if upright:  # the phone held upright: its landscape sensor turned a quarter clockwise
        S = device.intrinsics(options.height, options.width)
        K = Intrinsics(options.width, options.height, fx=S.fy, fy=S.fx, cx=S.height - 1 - S.cy,
                       cy=S.cx)
    else:
        K = device.intrinsics(options.width, options.height)
    vfov = 2 * np.arctan(K.height / 2 / K.fy)

    sampler = None
    if options.real_shapes:
        from griha.synth.shapes import RoomShapeSampler

        sampler = RoomShapeSampler()
        sampler = sampler if sampler.available else None
    if floor is None:
        floor = generate_floor(preset, _rng(seed, "floor"), l_shaped=options.l_shaped,
                               shape_sampler=sampler)
    else:
        import copy

        floor = copy.deepcopy(floor)  # furnishing writes into its rooms
        if not floor.rooms or any(not r.doors for r in floor.rooms):
            raise ValueError("floor: every room needs at least one door")
    photos = _photo_bank() if options.photo_textures else None
    views: list[View] = []
    scenes = {}
    for i, room in enumerate(floor.rooms):
        rv = plan_room_views(room, _rng(seed, "views", i), vfov=vfov,
                             views_per_corner=options.views_per_corner)
        views.extend(rv)
        keep = [(v.centre[0], -v.centre[2], 0.35) for v in rv]
        lib = MaterialLibrary(_rng(seed, "materials", i), photos)
        scenes[room.id] = furnish_room(room, _rng(seed, "content", i), lib, clutter, keep)

    # Session frame: tracking started in the corridor in front of the first room's door.
    srng = _rng(seed, "session")
    first = floor.rooms[0]
    s, d, n, _ = room_edges(first.polygon)
    dd = first.doors[0]
    start_xy = s[dd.wall] + d[dd.wall] * dd.s_center - n[dd.wall] * float(srng.uniform(0.8, 1.5)) \
        + d[dd.wall] * float(srng.uniform(-2.0, 2.0))  # fmt: skip
    start_h = float(srng.uniform(1.2, 1.6))
    session = SessionFrame(yaw=float(srng.uniform(-np.pi, np.pi)),
                           origin=np.array([start_xy[0], start_h, -start_xy[1]]))
    true_R, true_c = [], []
    for v in views:
        R_w, c_w = session.pose(v.R, v.centre)
        true_R.append(R_w)
        true_c.append(c_w)
    walked = _walk_lengths(floor, views, start_xy)
    est_R, est_c = drift_poses(true_R, true_c, walked, _rng(seed, "pose"), options.pose_noise)

    import cv2

    out.mkdir(parents=True, exist_ok=True)
    prng = _rng(seed, "photo")
    frames: list[Frame] = []
    t_ns = 1_700_000_000_000_000_000 + int(_rng(seed, "session", 1).integers(0, 10**15))
    min_px = MIN_DOOR_PIXELS_FRACTION * K.width * K.height
    from time import perf_counter

    for k, v in enumerate(views):
        scene = scenes[v.room]
        t0 = perf_counter()
        res = render_view(scene, K, v.R, v.centre)
        t1 = perf_counter()
        rgb, quality = develop_photo(res.radiance, device, prng)
        t2 = perf_counter()
        fid = f"f{k:04d}"
        img_rel = f"images/{fid}.jpg"
        (out / "images").mkdir(exist_ok=True)
        cv2.imwrite(str(out / img_rel), np.ascontiguousarray(rgb[..., ::-1]),
                    [cv2.IMWRITE_JPEG_QUALITY, quality])  # fmt: skip
        depth_rel = layout_rel = None
        if options.write_depth:
            depth_rel = f"depth/{fid}.png"
            write_depth_png(out / depth_rel, res.depth)
        if options.write_layout:
            layout_rel = f"layout/{fid}.png"
            write_layout_png(out / layout_rel, res.layout)
        boxes = tuple(tuple(b) for b, npx in zip(res.door_boxes, res.door_pixels, strict=True)
                      if b is not None and npx >= min_px)  # fmt: skip
        t_ns += int(walked[k] / 1.2 * 1e9) + int(prng.integers(2, 6) * 1e9)
        frames.append(Frame(
            id=fid, image=img_rel, room=v.room, kind=v.kind,
            pose=Pose(tuple(float(x) for x in est_c[k]), tuple(quaternion(est_R[k]))),
            intrinsics=K, timestamp_ns=t_ns, depth=depth_rel, layout=layout_rel, doors=boxes,
        ))  # fmt: skip
        if timings is not None:
            timings.append({"render": t1 - t0, "develop": t2 - t1,
                            "write": perf_counter() - t2})  # fmt: skip
        if progress is not None:
            progress(k + 1, len(views))

    plan = _ground_truth(floor, session)
    write_plan(plan, out / "ground_truth.json")
    _write_record(out, options, clutter, device.name, session, views, true_R, true_c, walked)
    capture = Capture(root=out, intrinsics=K, frames=frames,
                      floor_y=session.floor_y if options.write_floor_y else None,
                      device_model=device.name)  # fmt: skip
    write_capture(capture, out, validate=False)
    from griha.io import read_capture

    return read_capture(out)  # validates everything written


def _ground_truth(floor: FloorSpec, session: SessionFrame) -> Plan:
    """Rooms (inner wall faces) and doors in world plan coordinates."""
    rooms, doors = [], []
    for room in floor.rooms:
        poly = session.plan(room.polygon)
        rooms.append(Room(id=room.id, polygon=poly, type=room.type,
                          extra={"height": round(room.height, 4)}))  # fmt: skip
        s, d, _, _ = room_edges(room.polygon)
        for door in room.doors:
            c = s[door.wall] + d[door.wall] * door.s_center
            doors.append(Door(room=room.id, center=session.plan(c), width=door.width,
                              extra={"to": door.to}))  # fmt: skip
    return Plan(rooms=rooms, doors=doors)


def _write_record(out: Path, options: SynthOptions, clutter: str, device: str,
                  session: SessionFrame, views, true_R, true_c, walked) -> None:
    opts = asdict(options)
    preset = options.preset if isinstance(options.preset, Preset) else get_preset(options.preset)
    opts["preset"] = preset.name
    opts["preset_params"] = asdict(preset)
    opts["clutter"] = clutter
    opts["device"] = device
    record = {
        "generator": "griha.synth",
        "renderer": renderer_fingerprint(),
        "options": opts,
        "session": {"yaw_rad": session.yaw, "origin_building": session.origin.tolist(),
                    "note": "p_world = Ry(yaw) @ (p_building - origin)"},  # fmt: skip
        "true_poses": [
            {"id": f"f{k:04d}", "translation": [float(x) for x in c], "rotation": quaternion(R),
             "walked_m": round(float(w), 4)}
            for k, (R, c, w) in enumerate(zip(true_R, true_c, walked, strict=True))
        ],  # fmt: skip
    }
    (out / "synth.json").write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")



def read_true_poses(folder: str | Path) -> dict[str, dict]:
    """Frame id -> ``{"translation", "rotation", "walked_m"}`` from ``folder/synth.json``.

    Raises:
        CaptureError: ``synth.json`` is missing or has no readable ``true_poses`` (the message
            names the file).
    """
    from griha.io import CaptureError

    path = Path(folder) / "synth.json"
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
        return {p["id"]: p for p in record["true_poses"]}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise CaptureError(f"{path}: no readable 'true_poses' ({exc}); true poses exist only "
                           "for captures rendered by griha synth") from exc


def with_true_poses(capture: Capture) -> Capture:
    """The capture with each frame's pose replaced by the true pose its ``synth.json`` records.

    For diagnostics: the plan error with true poses is what the layout (or depth) alone costs,
    without the ARCore-like drift and jitter. The capture is not modified.

    Raises:
        CaptureError: ``synth.json`` is missing or unreadable, or lacks a frame's true pose
            (the message names the file and the frame).
    """
    from dataclasses import replace

    from griha.io import CaptureError

    true = read_true_poses(capture.root)
    frames = []
    for f in capture.frames:
        p = true.get(f.id)
        if p is None:
            raise CaptureError(f"{capture.root / 'synth.json'}: true_poses has no entry for "
                               f"frame {f.id!r}")
        frames.append(replace(f, pose=Pose(tuple(map(float, p["translation"])),
                                           tuple(map(float, p["rotation"])))))
    return replace(capture, frames=frames)

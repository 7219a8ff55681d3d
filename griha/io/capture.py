"""Reader, validator and writer of the GRIHA capture format (``capture.json``, version 1).

The format is defined in ``shared/capture-format.md``; this module implements it exactly.
Reading never writes into the capture folder.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from griha.data.resample import resize_nearest
from griha.io import _check as chk
from griha.io.errors import CaptureError, ErrorCollector

if TYPE_CHECKING:
    from griha.io.plan import Plan

__all__ = [
    "CAPTURE_FORMAT",
    "CAPTURE_VERSION",
    "FRAME_KINDS",
    "QUATERNION_TOLERANCE",
    "Intrinsics",
    "Pose",
    "Frame",
    "Capture",
    "resample_depth",
    "read_capture",
    "validate_capture",
    "write_capture",
    "capture_to_dict",
    "read_depth_png",
    "write_depth_png",
    "read_layout_png",
    "write_layout_png",
]

CAPTURE_FORMAT = "griha-capture"
CAPTURE_VERSION = 1
FRAME_KINDS = ("corner", "door")
QUATERNION_TOLERANCE = 1e-3
MIN_CORNER_FRAMES = 3
CAPTURE_FILE = "capture.json"
GROUND_TRUTH_FILE = "ground_truth.json"


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics of an image as stored (pixels; ``u`` right, ``v`` down)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @property
    def K(self) -> NDArray[np.float64]:  # noqa: N802 - K is the conventional name
        """(3, 3) camera matrix."""
        return np.array(
            [[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]], dtype=np.float64
        )

    def scaled(self, width: int, height: int) -> Intrinsics:
        """The intrinsics of the same camera with the image resized to ``width`` x ``height``."""
        sx, sy = width / self.width, height / self.height
        return Intrinsics(
            width=width,
            height=height,
            fx=self.fx * sx,
            fy=self.fy * sy,
            cx=(self.cx + 0.5) * sx - 0.5,
            cy=(self.cy + 0.5) * sy - 0.5,
        )

    def to_dict(self) -> dict[str, Any]:
        """The contract's JSON object."""
        return {
            "width": int(self.width),
            "height": int(self.height),
            "fx": float(self.fx),
            "fy": float(self.fy),
            "cx": float(self.cx),
            "cy": float(self.cy),
        }


@dataclass(frozen=True)
class Pose:
    """Camera-to-world pose: ``p_world = R(rotation) @ p_cam + translation``.

    ``rotation`` is a unit quaternion ``[qx, qy, qz, qw]`` (ARCore order); the camera frame
    is X right, Y up, looking along -Z.
    """

    translation: tuple[float, float, float]
    rotation: tuple[float, float, float, float]

    @property
    def t(self) -> NDArray[np.float64]:
        """(3,) translation in metres (world frame)."""
        return np.asarray(self.translation, dtype=np.float64)

    @property
    def q(self) -> NDArray[np.float64]:
        """(4,) unit quaternion ``[qx, qy, qz, qw]``."""
        return np.asarray(self.rotation, dtype=np.float64)

    @property
    def R(self) -> NDArray[np.float64]:  # noqa: N802
        """(3, 3) rotation matrix, camera (ARCore) to world."""
        from griha.geometry.camera import quat_to_matrix

        return quat_to_matrix(self.q)

    def to_dict(self) -> dict[str, Any]:
        """The contract's JSON object."""
        return {
            "translation": [float(v) for v in self.translation],
            "rotation": [float(v) for v in self.rotation],
        }


@dataclass(frozen=True)
class Frame:
    """One photo of a capture."""

    id: str
    image: str
    room: str
    kind: Literal["corner", "door"]
    pose: Pose
    intrinsics: Intrinsics
    timestamp_ns: int | None = None
    depth: str | None = None
    layout: str | None = None
    doors: tuple[tuple[float, float, float, float], ...] | None = None
    own_intrinsics: bool = False

    def to_dict(self) -> dict[str, Any]:
        """The contract's JSON object (optional fields only when set)."""
        out: dict[str, Any] = {
            "id": self.id,
            "image": self.image,
            "room": self.room,
            "kind": self.kind,
            "pose": self.pose.to_dict(),
        }
        if self.own_intrinsics:
            out["intrinsics"] = self.intrinsics.to_dict()
        if self.timestamp_ns is not None:
            out["timestamp_ns"] = int(self.timestamp_ns)
        if self.depth is not None:
            out["depth"] = self.depth
        if self.layout is not None:
            out["layout"] = self.layout
        if self.doors is not None:
            out["doors"] = [[float(v) for v in box] for box in self.doors]
        return out


def resample_depth(depth: NDArray[np.float32], size: tuple[int, int]) -> NDArray[np.float32]:
    """A Z depth map (metres, 0 where unknown) resampled to ``size = (width, height)``.

    Bilinearly where all the pixels interpolated between have a value, elsewhere the pixel
    nearest each output pixel's centre (:func:`griha.data.resample.resize_nearest`), so 0,
    no value, is never blended in. Unchanged when it has that size.
    """
    import cv2

    if depth.shape[::-1] == tuple(size):
        return depth
    smooth = cv2.resize(depth, size, interpolation=cv2.INTER_LINEAR)
    full = cv2.resize((depth > 0).astype(np.float32), size,
                      interpolation=cv2.INTER_LINEAR) > 1.0 - 1e-6
    return np.where(full, smooth, resize_nearest(depth, size[::-1]))


@dataclass
class Capture:
    """A validated capture folder.

    Attributes:
        root: the capture folder.
        intrinsics: the capture-wide intrinsics (a frame may override them).
        frames: frames in capture order.
        floor_y: world Y of the floor plane in metres, or None when unknown.
        device_model: ``device.model`` or None.
        extra: unknown top-level fields, kept for round trips.
    """

    root: Path
    intrinsics: Intrinsics
    frames: list[Frame]
    floor_y: float | None = None
    device_model: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    _ground_truth: Plan | None = field(default=None, repr=False, compare=False)

    @property
    def rooms(self) -> list[str]:
        """Room ids in order of first appearance."""
        seen: dict[str, None] = {}
        for frame in self.frames:
            seen.setdefault(frame.room, None)
        return list(seen)

    def frames_of(self, room: str, kind: str | None = None) -> list[Frame]:
        """The frames of ``room`` (optionally of one ``kind``), in capture order."""
        return [f for f in self.frames if f.room == room and (kind is None or f.kind == kind)]

    def frame(self, frame_id: str) -> Frame:
        """The frame with id ``frame_id``."""
        for f in self.frames:
            if f.id == frame_id:
                return f
        raise KeyError(f"{self.root / CAPTURE_FILE}: no frame with id {frame_id!r}")

    def path(self, relative: str) -> Path:
        """Absolute path of a file named relative to the capture folder."""
        return self.root / relative

    def load_image(self, frame: Frame, *, draft: tuple[int, int] | None = None
                   ) -> NDArray[np.uint8]:
        """(H, W, 3) RGB uint8 image of ``frame``.

        ``draft``: ``(width, height)``; a JPEG is then decoded at the smallest of its
        built-in reductions (1/2, 1/4, 1/8) that is still at least that large (Pillow's
        ``draft``), for a caller that downscales it anyway; other formats at full size.
        """
        from PIL import Image, UnidentifiedImageError

        path = self.path(frame.image)
        try:
            with Image.open(path) as im:
                if draft is not None and im.format == "JPEG":
                    im.draft("RGB", tuple(int(v) for v in draft))
                if im.mode.startswith("I"):  # 16- or 32-bit grey: Pillow's RGB would clip
                    return _grey_to_rgb8(np.asarray(im), im.mode)
                return np.asarray(im.convert("RGB"))
        except (UnidentifiedImageError, OSError) as exc:  # a truncated or corrupt body
            i = self.frames.index(frame) if frame in self.frames else "?"
            raise CaptureError(f"{self.root / CAPTURE_FILE}: frames[{i}].image: {path} cannot be "
                               f"decoded as an image ({exc})") from None

    def load_depth(self, frame: Frame) -> NDArray[np.float32]:
        """(H, W) Z depth of ``frame`` in metres, 0 where unknown, at the image's size.

        A depth file of another size but the image's aspect ratio (a phone's depth API
        writes depth at a lower resolution than the photo's) covers the same view; it is
        resampled to the image's size, bilinearly where all the pixels interpolated between
        have a value, elsewhere by the pixel nearest each output pixel's centre
        (:func:`griha.data.resample.resize_nearest`; 0, no value, is never blended in).

        Raises:
            CaptureError: when the frame has no ``depth`` file.
        """
        depth = read_depth_png(self.path(self._required_file(frame, "depth")))
        return resample_depth(depth, self._stored_size(frame))

    def _stored_size(self, frame: Frame) -> tuple[int, int]:
        """``(width, height)`` of ``frame``'s image as stored."""
        return frame.intrinsics.width, frame.intrinsics.height

    def load_layout(self, frame: Frame) -> NDArray[np.uint8]:
        """(H, W) layout label map of ``frame`` (0 unknown, 1 floor, 2 ceiling, 3.. walls).

        Raises:
            CaptureError: when the frame has no ``layout`` file.
        """
        return read_layout_png(self.path(self._required_file(frame, "layout")))

    def _required_file(self, frame: Frame, field: str) -> str:
        relative = getattr(frame, field)
        if relative is None:
            raise CaptureError(
                f"{self.root / CAPTURE_FILE}: frames[{self._index(frame)}].{field}: "
                f"frame {frame.id!r} has no {field} file (needed for oracle {field})"
            )
        return relative

    @property
    def ground_truth_path(self) -> Path | None:
        """``ground_truth.json`` when the capture has one."""
        p = self.root / GROUND_TRUTH_FILE
        return p if p.is_file() else None

    @property
    def ground_truth(self) -> Plan | None:
        """The parsed ``ground_truth.json`` (None without one); read once, then kept.

        Raises:
            PlanError: when the file does not follow the plan format.
        """
        if self._ground_truth is None and self.ground_truth_path is not None:
            from griha.io.plan import read_plan

            self._ground_truth = read_plan(self.ground_truth_path)
        return self._ground_truth

    def _index(self, frame: Frame) -> int:
        return next(i for i, f in enumerate(self.frames) if f.id == frame.id)


# ----------------------------------------------------------------------------- raster files


def read_depth_png(path: str | Path) -> NDArray[np.float32]:
    """Read a contract depth PNG (uint16 millimetres, 0 = no value).

    Returns:
        (H, W) float32 Z depth in metres, 0 where unknown.
    """
    import cv2

    arr = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if arr is None:
        raise CaptureError(f"{path}: cannot be read as a PNG image")
    if arr.dtype != np.uint16 or arr.ndim != 2:
        raise CaptureError(
            f"{path}: expected a single-channel uint16 PNG (millimetres), "
            f"got {arr.dtype} with shape {arr.shape}"
        )
    return arr.astype(np.float32) / 1000.0


def write_depth_png(path: str | Path, depth_m: NDArray[np.floating]) -> None:
    """Write (H, W) Z depth in metres as a uint16 millimetre PNG (0 = unknown).

    Non-finite and non-positive depths are written as 0; depths beyond 65.535 m are clipped.
    """
    import cv2

    d = np.asarray(depth_m, dtype=np.float64)
    d = np.where(np.isfinite(d) & (d > 0), d, 0.0)
    mm = np.clip(np.rint(d * 1000.0), 0, 65535).astype(np.uint16)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), mm):
        raise OSError(f"{path}: could not write depth PNG")


def _grey_to_rgb8(grey: NDArray, mode: str) -> NDArray[np.uint8]:
    """(H, W) 16-bit (``I;16*``) or 32-bit (``I``) grey pixels -> (H, W, 3) uint8 RGB.

    16-bit values are scaled by 255 / 65535; ``I`` pixels within 0..255 are kept, within
    0..65535 scaled like 16-bit ones, larger ranges by their maximum.

    >>> _grey_to_rgb8(np.array([[0, 65535, 32896]], np.uint16), "I;16")[0, :, 0].tolist()
    [0, 255, 128]
    """
    g = np.asarray(grey, dtype=np.float64)
    top = float(g.max()) if g.size else 0.0
    scale = 255.0 / 65535.0
    if mode == "I" and top <= 255:
        scale = 1.0
    elif mode == "I" and top > 65535:
        scale = 255.0 / top
    g8 = np.clip(np.rint(g * scale), 0, 255).astype(np.uint8)
    return np.repeat(g8[..., None], 3, axis=2)


def _palette_indices(path: str | Path) -> NDArray[np.uint8] | None:
    """The indices of an 8-bit palette ("P" mode) PNG, or None for any other file.

    Segmentation tools often write label maps as indexed PNGs; OpenCV expands their palette
    to colours, while the labels are the indices.
    """
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            if im.format == "PNG" and im.mode == "P":
                return np.asarray(im, dtype=np.uint8)
    except (UnidentifiedImageError, OSError):
        pass
    return None


def _read_label_raster(path: str | Path) -> NDArray | None:
    """A label PNG as stored (palette PNGs as their indices); None when unreadable."""
    import cv2

    arr = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if arr is not None and arr.ndim == 3:
        idx = _palette_indices(path)
        if idx is not None:
            return idx
    return arr


def read_layout_png(path: str | Path) -> NDArray[np.uint8]:
    """Read a contract layout label map: (H, W) uint8 (0 unknown, 1 floor, 2 ceiling, 3.. walls).

    An 8-bit palette PNG gives its indices as the labels.
    """
    arr = _read_label_raster(path)
    if arr is None:
        raise CaptureError(f"{path}: cannot be read as a PNG image")
    if arr.dtype != np.uint8 or arr.ndim != 2:
        raise CaptureError(
            f"{path}: expected a single-channel uint8 PNG (layout labels), "
            f"got {arr.dtype} with shape {arr.shape}"
        )
    return arr


def write_layout_png(path: str | Path, labels: NDArray[np.integer]) -> None:
    """Write an (H, W) layout label map as a uint8 PNG."""
    import cv2

    lab = np.asarray(labels)
    if lab.min(initial=0) < 0 or lab.max(initial=0) > 255:
        raise ValueError(f"{path}: layout labels must lie in 0..255")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), lab.astype(np.uint8)):
        raise OSError(f"{path}: could not write layout PNG")


# ----------------------------------------------------------------------------- validation


def _intrinsics(errors: ErrorCollector, path: str, value: Any) -> Intrinsics | None:
    if not chk.obj(errors, path, value):
        return None
    ok = True
    for key in ("width", "height"):
        if key not in value:
            errors.add(f"{path}.{key}", "required field is missing")
            ok = False
        else:
            ok &= chk.integer(errors, f"{path}.{key}", value[key], positive=True)
    for key in ("fx", "fy", "cx", "cy"):
        if key not in value:
            errors.add(f"{path}.{key}", "required field is missing")
            ok = False
        else:
            ok &= chk.number(errors, f"{path}.{key}", value[key], positive=key in ("fx", "fy"))
    if not ok:
        return None
    return Intrinsics(
        width=int(value["width"]),
        height=int(value["height"]),
        fx=float(value["fx"]),
        fy=float(value["fy"]),
        cx=float(value["cx"]),
        cy=float(value["cy"]),
    )


def _pose(errors: ErrorCollector, path: str, value: Any) -> Pose | None:
    if not chk.obj(errors, path, value):
        return None
    ok = True
    for key, n in (("translation", 3), ("rotation", 4)):
        if key not in value:
            errors.add(f"{path}.{key}", "required field is missing")
            ok = False
        else:
            ok &= chk.vector(errors, f"{path}.{key}", value[key], n)
    if not ok:
        return None
    q = np.asarray(value["rotation"], dtype=np.float64)
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        errors.add(
            f"{path}.rotation",
            f"expected a unit quaternion [qx, qy, qz, qw] (norm within {QUATERNION_TOLERANCE}), "
            f"got norm {norm:.6f}",
        )
        return None
    q = q / norm
    t = tuple(float(v) for v in value["translation"])
    return Pose(translation=t, rotation=tuple(float(v) for v in q))  # type: ignore[arg-type]


def _relative_file(errors: ErrorCollector, path: str, value: Any, root: Path) -> Path | None:
    if not chk.string(errors, path, value):
        return None
    rel = PurePosixPath(value.replace("\\", "/"))
    if rel.is_absolute() or Path(value).is_absolute():
        errors.add(path, f"expected a path relative to the capture folder, got {value!r}")
        return None
    if ".." in rel.parts:
        errors.add(path, f"expected a path inside the capture folder, got {value!r}")
        return None
    full = root / value
    if not full.is_file():
        errors.add(path, f"file {value!r} does not exist in {root}")
        return None
    return full


def _check_image(errors: ErrorCollector, path: str, full: Path, K: Intrinsics) -> None:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(full) as im:
            w, h = im.size
            fmt = im.format
    except (UnidentifiedImageError, OSError) as exc:
        errors.add(path, f"{full.name} cannot be read as an image ({exc.__class__.__name__})")
        return
    if fmt not in ("JPEG", "PNG", "MPO"):
        errors.add(path, f"expected a JPEG or PNG image, got {fmt}")
    if (w, h) != (K.width, K.height):
        errors.add(path, f"expected image size {K.width}x{K.height} (intrinsics), got {w}x{h}")


DEPTH_ASPECT_TOLERANCE = 0.01  # a depth file's aspect ratio against the image's, relative


def _check_raster(
    errors: ErrorCollector, path: str, full: Path, K: Intrinsics, dtype: type, what: str,
    *, other_size: bool = False,
) -> None:
    """Check that ``full`` is a single-channel ``dtype`` PNG of the image's size.

    ``other_size``: any size with the image's aspect ratio (within
    :data:`DEPTH_ASPECT_TOLERANCE`) is valid too.
    """
    import cv2

    arr = (_read_label_raster(full) if dtype is np.uint8
           else cv2.imread(str(full), cv2.IMREAD_UNCHANGED))
    if arr is None:
        errors.add(path, f"{full.name} cannot be read as a PNG image")
        return
    if arr.ndim != 2 or arr.dtype != dtype:
        errors.add(
            path,
            f"expected a single-channel {np.dtype(dtype).name} PNG ({what}), "
            f"got {arr.dtype} with {1 if arr.ndim == 2 else arr.shape[2]} channels",
        )
        return
    h, w = arr.shape
    if (w, h) == (K.width, K.height):
        return
    if other_size and abs(w * K.height / (h * K.width) - 1.0) <= DEPTH_ASPECT_TOLERANCE:
        return  # the photo's view at another resolution (a phone's depth API's)
    errors.add(path, f"expected size {K.width}x{K.height} (intrinsics)"
               + (" or a depth map of the same aspect ratio" if other_size else "")
               + f", got {w}x{h}")


def _doors(errors: ErrorCollector, path: str, value: Any, K: Intrinsics):
    if not isinstance(value, list):
        errors.add(path, f"expected a list of [u0, v0, u1, v1] boxes, got {chk.type_name(value)}")
        return None
    boxes = []
    for j, box in enumerate(value):
        p = f"{path}[{j}]"
        if not chk.vector(errors, p, box, 4):
            continue
        u0, v0, u1, v1 = (float(b) for b in box)
        if not (u0 < u1 and v0 < v1):
            errors.add(p, f"expected u0 < u1 and v0 < v1 (left, top, right, bottom), got {box}")
            continue
        tol = 1.0
        if u0 < -tol or v0 < -tol or u1 > K.width + tol or v1 > K.height + tol:
            errors.add(p, f"expected a box inside the {K.width}x{K.height} image, got {box}")
            continue
        boxes.append((u0, v0, u1, v1))
    return tuple(boxes)


def _parse(data: Any, root: Path, errors: ErrorCollector, check_files: bool) -> Capture | None:
    if not isinstance(data, dict):
        errors.add("", f"expected a JSON object at the top level, got {chk.type_name(data)}")
        return None
    if data.get("format") != CAPTURE_FORMAT:
        errors.add("format", f"expected {CAPTURE_FORMAT!r}, got {data.get('format')!r}")
    if "version" not in data:
        errors.add("version", "required field is missing")
    elif data["version"] != CAPTURE_VERSION or isinstance(data["version"], bool):
        errors.add("version", f"expected {CAPTURE_VERSION}, got {data['version']!r}")

    device_model = None
    if "device" in data and data["device"] is not None:
        if chk.obj(errors, "device", data["device"]):
            model = data["device"].get("model")
            if model is not None:
                if chk.string(errors, "device.model", model, nonempty=False):
                    device_model = model

    if "intrinsics" not in data:
        errors.add("intrinsics", "required field is missing")
        K = None
    else:
        K = _intrinsics(errors, "intrinsics", data["intrinsics"])

    floor_y = data.get("floor_y")
    if floor_y is not None and not chk.number(errors, "floor_y", floor_y):
        floor_y = None

    frames_raw = data.get("frames")
    if "frames" not in data:
        errors.add("frames", "required field is missing")
        frames_raw = []
    elif not isinstance(frames_raw, list):
        errors.add("frames", f"expected a list of frames, got {chk.type_name(frames_raw)}")
        frames_raw = []
    elif not frames_raw:
        errors.add("frames", "expected at least one frame, got an empty list")

    frames: list[Frame] = []
    seen_ids: dict[str, int] = {}
    for i, raw in enumerate(frames_raw):
        p = f"frames[{i}]"
        if not chk.obj(errors, p, raw):
            continue
        n_before = len(errors.problems)
        for key in ("id", "image", "room", "kind", "pose"):
            if key not in raw:
                errors.add(f"{p}.{key}", "required field is missing")
        fid = raw.get("id")
        if "id" in raw and chk.string(errors, f"{p}.id", fid):
            if fid in seen_ids:
                errors.add(f"{p}.id", f"duplicate frame id {fid!r} (also frames[{seen_ids[fid]}])")
            else:
                seen_ids[fid] = i
        if "room" in raw:
            chk.string(errors, f"{p}.room", raw["room"])
        kind = raw.get("kind")
        if "kind" in raw and kind not in FRAME_KINDS:
            errors.add(f"{p}.kind", f"expected one of {list(FRAME_KINDS)}, got {kind!r}")
        pose = _pose(errors, f"{p}.pose", raw["pose"]) if "pose" in raw else None
        own = "intrinsics" in raw and raw["intrinsics"] is not None
        fK = _intrinsics(errors, f"{p}.intrinsics", raw["intrinsics"]) if own else K
        ts = raw.get("timestamp_ns")
        if ts is not None:
            chk.integer(errors, f"{p}.timestamp_ns", ts)
        files: dict[str, str | None] = {}
        for key in ("image", "depth", "layout"):
            if raw.get(key) is None:
                if key == "image" and "image" in raw:  # required: null is no image
                    errors.add(f"{p}.image", "expected a relative path to the photo, got null")
                files[key] = None
                continue
            full = _relative_file(errors, f"{p}.{key}", raw[key], root) if check_files else None
            if not check_files:
                chk.string(errors, f"{p}.{key}", raw[key])
            files[key] = raw[key]
            if full is not None and fK is not None:
                if key == "image":
                    _check_image(errors, f"{p}.image", full, fK)
                elif key == "depth":
                    _check_raster(errors, f"{p}.depth", full, fK, np.uint16, "millimetres",
                                  other_size=True)
                else:
                    _check_raster(errors, f"{p}.layout", full, fK, np.uint8, "layout labels")
        doors = None
        if raw.get("doors") is not None and fK is not None:
            doors = _doors(errors, f"{p}.doors", raw["doors"], fK)
        if len(errors.problems) == n_before and pose is not None and fK is not None:
            frames.append(
                Frame(
                    id=fid,
                    image=files["image"],  # type: ignore[arg-type]
                    room=raw["room"],
                    kind=kind,
                    pose=pose,
                    intrinsics=fK,
                    timestamp_ns=int(ts) if ts is not None else None,
                    depth=files["depth"],
                    layout=files["layout"],
                    doors=doors,
                    own_intrinsics=own,
                )
            )

    # Rooms: at least MIN_CORNER_FRAMES corner frames each (counted over well-formed entries).
    corner_counts: dict[str, int] = {}
    for raw in frames_raw:
        if isinstance(raw, dict) and isinstance(raw.get("room"), str):
            corner_counts.setdefault(raw["room"], 0)
            if raw.get("kind") == "corner":
                corner_counts[raw["room"]] += 1
    for room, n in corner_counts.items():
        if n < MIN_CORNER_FRAMES:
            errors.add(
                "frames",
                f"room {room!r}: expected at least {MIN_CORNER_FRAMES} 'corner' frames, got {n}",
            )

    if errors or K is None:
        return None
    known = {"format", "version", "device", "intrinsics", "floor_y", "frames"}
    return Capture(
        root=root,
        intrinsics=K,
        frames=frames,
        floor_y=float(floor_y) if floor_y is not None else None,
        device_model=device_model,
        extra={k: v for k, v in data.items() if k not in known},
    )


def _load_json(path: Path, errors: ErrorCollector) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        errors.add("", f"file not found ({path})")
        return None
    except OSError as exc:
        errors.add("", f"cannot be read ({exc})")
        return None
    except UnicodeDecodeError as exc:
        errors.add("", f"expected UTF-8 JSON, but byte {exc.start} is not UTF-8 ({exc.reason})")
        return None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        errors.add("", f"invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}")
        return None


def validate_capture(capture_dir: str | Path, *, check_files: bool = True) -> list[str]:
    """Every problem of a capture folder, as messages; an empty list when it is valid.

    Args:
        capture_dir: the capture folder (holding ``capture.json``) or the JSON file itself.
        check_files: also check that images, depth and layout files exist with the right size
            and type, and validate ``ground_truth.json`` when present.
    """
    try:
        read_capture(capture_dir, check_files=check_files)
    except CaptureError as exc:
        return list(exc.problems)
    return []


def read_capture(capture_dir: str | Path, *, check_files: bool = True,
                 check_ground_truth: bool = True) -> Capture:
    """Read and validate a capture folder.

    Args:
        capture_dir: the capture folder (holding ``capture.json``) or the JSON file itself.
        check_files: also check that images, depth and layout files exist with the right size
            and type, and validate ``ground_truth.json`` when present.
        check_ground_truth: with ``check_files``, a bad ``ground_truth.json`` is one of the
            problems raised; False: it is read (and may raise ``PlanError``) only when
            :attr:`Capture.ground_truth` is asked for (planning needs no ground truth).

    Returns:
        The capture, with normalised quaternions.

    Raises:
        CaptureError: listing every problem found; each message names the file and field.
    """
    path = Path(capture_dir)
    if path.is_dir():
        json_path = path / CAPTURE_FILE
    else:
        json_path = path
        path = path.parent
    errors = ErrorCollector(str(json_path))
    if not json_path.exists() and not Path(capture_dir).exists():
        raise CaptureError(f"{capture_dir}: no such capture folder")
    data = _load_json(json_path, errors)
    capture = None
    if not errors:
        capture = _parse(data, path, errors, check_files)
    ground_truth = None
    if check_files and check_ground_truth and (path / GROUND_TRUTH_FILE).is_file():
        from griha.io.plan import PlanError, read_plan

        try:
            ground_truth = read_plan(path / GROUND_TRUTH_FILE)
        except PlanError as exc:
            errors.problems.extend(exc.problems)
    errors.raise_if_any(CaptureError)
    assert capture is not None
    capture._ground_truth = ground_truth  # validated above; kept so callers need not re-read
    return capture


# ----------------------------------------------------------------------------- writing


def capture_to_dict(capture: Capture) -> dict[str, Any]:
    """The ``capture.json`` object of ``capture``."""
    out: dict[str, Any] = {"format": CAPTURE_FORMAT, "version": CAPTURE_VERSION}
    if capture.device_model is not None:
        out["device"] = {"model": capture.device_model}
    out["intrinsics"] = capture.intrinsics.to_dict()
    out["floor_y"] = None if capture.floor_y is None else float(capture.floor_y)
    out["frames"] = [f.to_dict() for f in capture.frames]
    for k, v in capture.extra.items():
        out.setdefault(k, v)
    return out


def write_capture(capture: Capture, out_dir: str | Path | None = None, *, validate: bool = True):
    """Write ``capture.json`` into ``out_dir`` (default: ``capture.root``).

    The images, depth and layout files must already be in place (written by the producer);
    with ``validate`` the written folder is read back and checked.

    Returns:
        The path of the written ``capture.json``.
    """
    root = Path(out_dir) if out_dir is not None else capture.root
    root.mkdir(parents=True, exist_ok=True)
    path = root / CAPTURE_FILE
    path.write_text(json.dumps(capture_to_dict(capture), indent=1) + "\n", encoding="utf-8")
    if validate:
        read_capture(root)
    return path

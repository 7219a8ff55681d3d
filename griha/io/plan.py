"""Reader, validator and writer of the GRIHA plan format (``plan.json``, ``ground_truth.json``).

Polygons are simple and counter-clockwise in plan coordinates (``x = X_world``,
``y = -Z_world``, metres) without a repeated last point; clockwise polygons are reordered on
reading. Doors lie on their room's boundary.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from griha.io import _check as chk
from griha.io.errors import ErrorCollector, PlanError

__all__ = [
    "PLAN_FORMAT",
    "PLAN_VERSION",
    "DOOR_ON_BOUNDARY_TOLERANCE",
    "Room",
    "Door",
    "Plan",
    "read_plan",
    "write_plan",
    "plan_to_dict",
    "plan_from_dict",
    "signed_area",
]

PLAN_FORMAT = "griha-plan"
PLAN_VERSION = 1
DOOR_ON_BOUNDARY_TOLERANCE = 0.02  # metres; a door centre this close to its room's boundary


def signed_area(polygon: NDArray[np.float64]) -> float:
    """Shoelace signed area of an (N, 2) polygon: positive when counter-clockwise.

    >>> signed_area(np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]))
    2.0
    """
    x, y = polygon[:, 0], polygon[:, 1]
    return float(0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@dataclass
class Room:
    """A room of a plan: ``polygon`` is (N, 2), counter-clockwise, metres, plan coordinates."""

    id: str
    polygon: NDArray[np.float64]
    type: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def area(self) -> float:
        """Area in square metres."""
        return abs(signed_area(self.polygon))


@dataclass
class Door:
    """A door: ``center`` (2,) in plan coordinates on its room's boundary; ``width`` metres."""

    room: str
    center: NDArray[np.float64]
    width: float | None = None
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class Plan:
    """A floor plan: rooms and doors."""

    rooms: list[Room]
    doors: list[Door] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def room(self, room_id: str) -> Room:
        """The room with id ``room_id``."""
        for r in self.rooms:
            if r.id == room_id:
                return r
        raise KeyError(f"plan has no room {room_id!r}")

    @property
    def room_ids(self) -> list[str]:
        """Room ids in plan order."""
        return [r.id for r in self.rooms]


def _polygon(errors: ErrorCollector, path: str, value: Any) -> NDArray[np.float64] | None:
    from shapely.geometry import LinearRing

    if not isinstance(value, list):
        errors.add(path, f"expected a list of [x, y] points, got {chk.type_name(value)}")
        return None
    if len(value) < 3:
        errors.add(path, f"expected at least 3 [x, y] points, got {len(value)}")
        return None
    ok = True
    for j, pt in enumerate(value):
        ok &= chk.vector(errors, f"{path}[{j}]", pt, 2)
    if not ok:
        return None
    poly = np.asarray(value, dtype=np.float64)
    if np.allclose(poly[0], poly[-1], rtol=0.0, atol=1e-9):  # metres, at any distance
        errors.add(path, "expected no repeated last point (the polygon is closed implicitly)")
        return None
    area = signed_area(poly)
    if abs(area) >= 1e-12 and not LinearRing(poly).is_simple:
        errors.add(path, "expected a simple polygon, but its edges cross or touch")
        return None
    if abs(area) < 1e-12:
        if not LinearRing(poly).is_simple and len(np.unique(poly, axis=0)) > 3:
            errors.add(path, "expected a simple polygon, but its edges cross or touch")
        else:
            errors.add(path, "expected a polygon with non-zero area (points are collinear)")
        return None
    if area < 0:  # clockwise: reorder (the contract stores counter-clockwise polygons)
        poly = poly[::-1].copy()
    return poly


def plan_from_dict(data: Any, filename: str = "plan.json") -> Plan:
    """Validate a plan object and build a :class:`Plan`.

    Raises:
        PlanError: listing every problem found, each naming ``filename`` and the JSON path.
    """
    from shapely.geometry import Point, Polygon

    errors = ErrorCollector(filename)
    if not isinstance(data, dict):
        errors.add("", f"expected a JSON object at the top level, got {chk.type_name(data)}")
        errors.raise_if_any(PlanError)
    if data.get("format") != PLAN_FORMAT:
        errors.add("format", f"expected {PLAN_FORMAT!r}, got {data.get('format')!r}")
    if "version" not in data:
        errors.add("version", "required field is missing")
    elif data["version"] != PLAN_VERSION or isinstance(data["version"], bool):
        errors.add("version", f"expected {PLAN_VERSION}, got {data['version']!r}")
    if data.get("units") != "m":
        errors.add("units", f"expected 'm', got {data.get('units')!r}")

    rooms: list[Room] = []
    rooms_raw = data.get("rooms")
    if "rooms" not in data:
        errors.add("rooms", "required field is missing")
        rooms_raw = []
    elif not isinstance(rooms_raw, list):
        errors.add("rooms", f"expected a list of rooms, got {chk.type_name(rooms_raw)}")
        rooms_raw = []
    seen: dict[str, int] = {}
    for i, raw in enumerate(rooms_raw):
        p = f"rooms[{i}]"
        if not chk.obj(errors, p, raw):
            continue
        rid = raw.get("id")
        id_ok = "id" in raw and chk.string(errors, f"{p}.id", rid)
        if "id" not in raw:
            errors.add(f"{p}.id", "required field is missing")
        if id_ok and rid in seen:
            errors.add(f"{p}.id", f"duplicate room id {rid!r} (also rooms[{seen[rid]}])")
            id_ok = False
        elif id_ok:
            seen[rid] = i
        rtype = raw.get("type")
        if rtype is not None:
            chk.string(errors, f"{p}.type", rtype, nonempty=False)
        if "polygon" not in raw:
            errors.add(f"{p}.polygon", "required field is missing")
            continue
        poly = _polygon(errors, f"{p}.polygon", raw["polygon"])
        if poly is not None and id_ok:
            extra = {k: v for k, v in raw.items() if k not in ("id", "type", "polygon")}
            rooms.append(Room(id=rid, polygon=poly, type=rtype, extra=extra))

    doors: list[Door] = []
    doors_raw = data.get("doors", [])
    if doors_raw is None:
        doors_raw = []
    if not isinstance(doors_raw, list):
        errors.add("doors", f"expected a list of doors, got {chk.type_name(doors_raw)}")
        doors_raw = []
    by_id = {r.id: r for r in rooms}
    for i, raw in enumerate(doors_raw):
        p = f"doors[{i}]"
        if not chk.obj(errors, p, raw):
            continue
        if "room" not in raw:
            errors.add(f"{p}.room", "required field is missing")
            continue
        if not chk.string(errors, f"{p}.room", raw["room"]):
            continue
        if "center" not in raw:
            errors.add(f"{p}.center", "required field is missing")
            continue
        if not chk.vector(errors, f"{p}.center", raw["center"], 2):
            continue
        width = raw.get("width")
        if width is not None and not chk.number(errors, f"{p}.width", width, positive=True):
            continue
        room_id = raw["room"]
        center = np.asarray(raw["center"], dtype=np.float64)
        if room_id not in seen:
            errors.add(f"{p}.room", f"expected the id of a room of this plan, got {room_id!r}")
            continue
        if room_id in by_id:
            dist = Polygon(by_id[room_id].polygon).exterior.distance(Point(center))
            if dist > DOOR_ON_BOUNDARY_TOLERANCE:
                errors.add(
                    f"{p}.center",
                    f"expected a point on the boundary of room {room_id!r} "
                    f"(within {DOOR_ON_BOUNDARY_TOLERANCE} m), it is {dist:.3f} m away",
                )
                continue
        extra = {k: v for k, v in raw.items() if k not in ("room", "center", "width")}
        doors.append(
            Door(room=room_id, center=center, width=float(width) if width else None, extra=extra)
        )
    errors.raise_if_any(PlanError)
    known = {"format", "version", "units", "rooms", "doors"}
    return Plan(rooms=rooms, doors=doors, extra={k: v for k, v in data.items() if k not in known})


def read_plan(path: str | Path) -> Plan:
    """Read and validate a plan file.

    Raises:
        PlanError: listing every problem found, each naming the file and the JSON path.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise PlanError(f"{path}: file not found") from None
    except OSError as exc:
        raise PlanError(f"{path}: cannot be read ({exc})") from None
    except UnicodeDecodeError as exc:
        raise PlanError(f"{path}: expected UTF-8 JSON, but byte {exc.start} is not UTF-8 "
                        f"({exc.reason})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise PlanError(
            f"{path}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"
        ) from None
    return plan_from_dict(data, filename=str(path))


def plan_to_dict(plan: Plan) -> dict[str, Any]:
    """The plan-format object of ``plan`` (polygons made counter-clockwise)."""
    rooms = []
    for r in plan.rooms:
        poly = np.asarray(r.polygon, dtype=np.float64)
        if signed_area(poly) < 0:
            poly = poly[::-1]
        entry: dict[str, Any] = {"id": r.id}
        if r.type is not None:
            entry["type"] = r.type
        entry["polygon"] = [[round(float(x), 6), round(float(y), 6)] for x, y in poly]
        entry.update(r.extra)
        rooms.append(entry)
    doors = []
    for d in plan.doors:
        entry = {"room": d.room, "center": [round(float(v), 6) for v in d.center]}
        if d.width is not None:
            entry["width"] = round(float(d.width), 6)
        entry.update(d.extra)
        doors.append(entry)
    out: dict[str, Any] = {
        "format": PLAN_FORMAT,
        "version": PLAN_VERSION,
        "units": "m",
        "rooms": rooms,
        "doors": doors,
    }
    for k, v in plan.extra.items():
        out.setdefault(k, v)
    return out


def write_plan(plan: Plan, path: str | Path, *, overwrite: bool = True) -> Path:
    """Write ``plan`` to ``path`` and check that the reader accepts it.

    Raises:
        FileExistsError: when ``path`` exists and ``overwrite`` is False.
        PlanError: when the plan does not follow the format (nothing is left on disk then).
    """
    path = Path(path)
    data = plan_to_dict(plan)
    plan_from_dict(data, filename=str(path))  # refuse to write what the reader would reject
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path}: exists; refusing to overwrite")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    return path

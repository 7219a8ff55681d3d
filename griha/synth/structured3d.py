"""A real floor layout from a Structured3D annotation, for the synthetic world to photograph.

Structured3D (Zheng et al. 2020) annotates each scene in ``annotation_3d.json`` (millimetres,
z up): ``junctions`` (3-D points), ``lines``, ``planes`` (``floor`` / ``ceiling`` / ``wall``),
the incidence matrices ``planeLineMatrix`` and ``lineJunctionMatrix``, and ``semantics``
(rooms with a type, doors and windows, each a list of plane ids). A room's floor plane's
lines form its floor polygon; a door's floor plane is its footprint in the wall opening.

:func:`floor_from_structured3d` turns the rooms into :class:`~griha.synth.floorplan.RoomSpec`
(inner-face polygons in metres, counter-clockwise, plan ``(x, y) = (X, Y)``, the room's height
from its ceiling plane) and each door into a :class:`~griha.synth.floorplan.DoorSpec` on the
wall of every room it opens into; :func:`griha.synth.capture.synthesize_capture` then
furnishes and photographs that floor like a generated one (``floor=``).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from griha.synth.floorplan import DoorSpec, FloorSpec, RoomSpec, polygon_is_ccw, room_edges

__all__ = ["floor_from_structured3d", "NON_ROOMS"]

#: Semantic types that are not rooms.
NON_ROOMS = frozenset({"door", "window", "outwall"})


def _plane_polygons(data: dict, path: Path) -> Callable[[int], NDArray[np.float64]]:
    """A function: plane id -> (N, 3) junctions of that plane's boundary, in order (mm).

    The incidence matrices and junction coordinates are read once for all planes.
    """
    pl = np.asarray(data["planeLineMatrix"])
    lj = np.asarray(data["lineJunctionMatrix"])
    coords = {int(j["ID"]): np.asarray(j["coordinate"], dtype=np.float64)
              for j in data["junctions"]}
    return lambda plane: _boundary_loop(pl, lj, coords, plane, path)


def _boundary_loop(pl, lj, coords, plane: int, path: Path) -> NDArray[np.float64]:
    """(N, 3) junctions of one plane's boundary, in order (millimetres)."""
    ends = [tuple(int(j) for j in np.nonzero(lj[line])[0]) for line in np.nonzero(pl[plane])[0]]
    if not ends or any(len(e) != 2 for e in ends):
        raise ValueError(f"{path}: planeLineMatrix row {plane}: its lines do not each join "
                         "two junctions")
    nxt: dict[int, list[int]] = {}
    for a, b in ends:
        nxt.setdefault(a, []).append(b)
        nxt.setdefault(b, []).append(a)
    if any(len(v) != 2 for v in nxt.values()):
        raise ValueError(f"{path}: plane {plane}: its boundary is not one closed loop")
    order = [ends[0][0]]
    prev = None
    while True:
        here = order[-1]
        step = next(j for j in nxt[here] if j != prev) if prev is not None else nxt[here][0]
        if step == order[0]:
            break
        prev = here
        order.append(step)
    if len(order) != len(nxt):
        raise ValueError(f"{path}: plane {plane}: its boundary is more than one loop")
    return np.stack([coords[j] for j in order])


def _drop_collinear(poly: NDArray[np.float64], tol: float = 1e-3) -> NDArray[np.float64]:
    """Remove vertices whose two edges are collinear (within ``tol`` metres)."""
    keep = []
    n = len(poly)
    for i in range(n):
        a, b, c = poly[i - 1], poly[i], poly[(i + 1) % n]
        ab, ac = b - a, c - a
        cross = abs(ab[0] * ac[1] - ab[1] * ac[0]) / max(np.linalg.norm(ac), 1e-12)
        if cross > tol:
            keep.append(i)
    return poly[keep]


def floor_from_structured3d(
    path: str | Path,
    *,
    room_type: str = "office",
    preset: str = "offices",
    door_height: float = 2.05,
    wall_gap: float = 0.35,
) -> FloorSpec:
    """The rooms and doors of a Structured3D scene as a synthetic floor.

    Args:
        path: ``annotation_3d.json`` of one scene.
        room_type: the synthetic world's room type used to furnish every room (its
            furniture rules know ``classroom``, ``office`` and ``lab``; the scene's own types
            are kept in the room ids).
        preset: the preset name recorded in the floor.
        door_height: metres, the leaf height (the annotation's door planes are not read for it).
        wall_gap: metres; a door belongs to a room when its footprint's centre lies this close
            to one of the room's walls (wall openings are a wall's thickness deep).

    Returns:
        The :class:`FloorSpec`: rooms in the annotation's order with a door first (so that a
        photo session can start at one), ids ``<type>-<k>`` (``living-room-1``), doors leading
        to the other room's id or ``"outside"``.

    Raises:
        FileNotFoundError: no such file.
        ValueError: the file is not a Structured3D annotation, a room's floor is not one
            closed polygon, or a room has no door (the capture protocol photographs one).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not JSON ({exc})") from exc
    missing = [k for k in ("junctions", "lines", "planes", "semantics", "planeLineMatrix",
                           "lineJunctionMatrix") if k not in data]
    if missing:
        raise ValueError(f"{path}: not a Structured3D annotation (no {', '.join(missing)})")
    planes = {int(p["ID"]): p for p in data["planes"]}
    plane_polygon = _plane_polygons(data, path)
    counts: dict[str, int] = {}
    rooms: list[RoomSpec] = []
    doors: list[tuple[NDArray[np.float64], NDArray[np.float64], float]] = []
    depths: list[float] = []  # door footprints across the wall: the wall's thickness
    for sem in data["semantics"]:
        kind = str(sem["type"])
        if kind == "outwall":
            continue
        floor_planes = [int(p) for p in sem["planeID"] if planes[int(p)]["type"] == "floor"]
        if kind == "door":
            for p in floor_planes:
                foot = plane_polygon(p)[:, :2] / 1000.0
                centre = foot.mean(0)
                span = foot.max(0) - foot.min(0)
                axis = np.array([1.0, 0.0]) if span[0] >= span[1] else np.array([0.0, 1.0])
                doors.append((centre, axis, float(span.max())))
                depths.append(float(span.min()))
            continue
        if kind in NON_ROOMS or not floor_planes:
            continue
        ceiling = [int(p) for p in sem["planeID"] if planes[int(p)]["type"] == "ceiling"]
        poly3 = plane_polygon(floor_planes[0]) / 1000.0
        height = (float(plane_polygon(ceiling[0])[:, 2].mean() / 1000.0
                        - poly3[:, 2].mean()) if ceiling else 2.8)
        poly = _drop_collinear(poly3[:, :2])
        if not polygon_is_ccw(poly):
            poly = poly[::-1].copy()
        name = kind.replace(" ", "-")
        counts[name] = counts.get(name, 0) + 1
        rooms.append(RoomSpec(id=f"{name}-{counts[name]}", type=room_type, polygon=poly,
                              height=height))
    if not rooms:
        raise ValueError(f"{path}: no room in its semantics")
    for centre, axis, width in doors:
        hits = []
        for room in rooms:
            s, d, n, length = room_edges(room.polygon)
            for e in range(len(s)):
                if abs(float(d[e] @ axis)) < 0.9:
                    continue  # the door runs across this wall
                t = float((centre - s[e]) @ d[e])
                off = float((centre - s[e]) @ n[e])  # inward is positive
                if abs(off) <= wall_gap and 0.0 < t < length[e]:
                    w = min(width, float(length[e]) - 0.1)
                    t = float(np.clip(t, w / 2 + 0.05, length[e] - w / 2 - 0.05))
                    hits.append((room, e, t, w))
                    break
        for room, e, t, w in hits:
            to = next((r.id for r, *_ in hits if r is not room), "outside")
            room.doors.append(DoorSpec(wall=e, s_center=t, width=w, height=door_height, to=to))
    for room in rooms:
        if not room.doors:
            raise ValueError(f"{path}: room {room.id!r} has no door (the capture protocol "
                             "photographs one per room)")
        room.corridor_wall = room.doors[0].wall
    return FloorSpec(preset=preset, rooms=rooms,
                     wall_thickness=float(np.median(depths)) if depths else wall_gap,
                     corridor_width=0.0)

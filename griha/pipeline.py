"""Capture -> floor plan, one stage after another.

Stages (each a function, so tests and evaluation scripts can call them on their own):

1. :func:`load_inputs` — per-photo layout, depth (only when the method needs it) and door
   boxes, from the capture's own files (``oracle``) or the networks (``model``, batched over
   all photos). The networks' wrappers are imported lazily.
2. :func:`observe_frames` — per photo, the wall-floor boundary in plan coordinates: by the
   paper's method (depth back-projection, k-means corner, Algorithm 1) or ours (floor-plane
   ray intersection, one segment per wall label).
3. :func:`solve_rooms` — room polygons: the paper's corners-to-polygon, or our robust
   rectangle fit over all of a room's photos; then global regularisation (Manhattan frame,
   collinear sides), shared-wall consistency (ours) and the paper's boundary alignment
   (Algorithms 2 and 3).
4. :func:`place_doors` — doors on their walls (the paper's Ratio_D, or ray-wall intersection).
5. :func:`make_plan` — all of the above, with a per-room report, warnings and dumps.

Nothing here reads ``sys.argv``; the CLI is :mod:`griha.commands.plan`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from griha.geometry.boundary import (
    FIRST_WALL,
    FLOOR,
    close_unknown_gaps,
    floor_boundary_edges,
    floor_boundary_pixels,
    wall_wall_edges,
)
from griha.geometry.camera import quat_to_matrix, world_to_plan
from griha.geometry.ceiling import (
    ceiling_lower_boundary,
    feet_seen_in_depth,
    fill_from_ceiling,
    intersect_unit_ceiling,
    pair_by_azimuth,
    photo_ceiling_height,
    rescue_hidden_floor,
    room_ceiling_height,
    storey_ceiling_heights,
)
from griha.geometry.corners import CornerEstimate, corner_from_boundary
from griha.geometry.doors import (
    DoorEstimate,
    door_foot_offset,
    merge_doors,
    place_door_ratio,
    place_door_rays,
)
from griha.geometry.floorcal import (
    FloorCalibration,
    calibrate_floors,
    correct_photo_errors,
    offset_trend,
    scale_segments,
)
from griha.geometry.lines import Line, rotation_2d
from griha.geometry.manhattan import dominant_direction
from griha.geometry.notch import find_notches, notch_plan_polygon
from griha.geometry.photo_corners import PhotoCorner, notches_from_corners, photo_corner
from griha.geometry.polygons import (
    align_to_boundary,
    ensure_ccw,
    make_shared_walls_consistent,
    points_inside,
    polygon_from_corners,
    regularise_polygon,
    resize_at_shared_walls,
    snap_collinear,
)
from griha.geometry.projection import (
    backproject_floor_edges,
    camera_height_from_depth,
    estimate_floor_y,
    intersect_floor,
    vertical_edge_direction,
)
from griha.geometry.runs import floor_upper_boundary, split_axis_runs
from griha.geometry.walls import (
    RoomFitError,
    WallSegment,
    correct_photo_yaw,
    fit_room_rectangle,
    photo_offset,
    photo_yaw_correction,
    segment_from_points,
)
from griha.io import Capture, Door, Frame, Plan, Room
from griha.io.plan import signed_area
from griha.io.scaled import scaled_capture

__all__ = [
    "METHODS",
    "SOURCES",
    "PipelineError",
    "PlanOptions",
    "Inputs",
    "FrameObservation",
    "RoomReport",
    "PlanResult",
    "needs_depth",
    "load_inputs",
    "observe_frames",
    "line_manhattan_angle",
    "solve_rooms",
    "select_door_boxes",
    "planning_view",
    "place_doors",
    "make_plan",
    "Stage1Key",
    "stage1_key",
]

METHODS = ("paper", "floorplane")
SOURCES = ("model", "oracle")
Method = Literal["paper", "floorplane"]
Source = Literal["model", "oracle"]


class PipelineError(RuntimeError):
    """The pipeline cannot run (no model available, missing inputs); the message says why."""


#: PlanOptions field -> the layout predictor's post-processing attribute it sets.
_LAYOUT_POST = {"layout_type_fit": "type_fit_weight", "layout_floor_anchor": "floor_anchor",
                "layout_ceiling_anchor": "ceiling_anchor",
                "layout_floor_huber_low": "floor_huber_low", "layout_map_offset": "map_offset",
                "layout_edge_snap": "edge_snap", "layout_edge_snap_ceiling": "edge_snap_ceiling"}


@dataclass(frozen=True)
class PlanOptions:
    """Switches and tolerances of the back end (every step can be turned off for ablations).

    Attributes:
        local: per-photo regularisation. Paper: Algorithm 1 makes each corner's two wall lines
            perpendicular. Floor-plane: the room's yaw error is removed (its photos' walls turned
            onto the building's axes about their cameras, see ``yaw_correction``) and walls are
            fitted along the axes.
        global_: global regularisation: room sides perpendicular in the building's Manhattan
            frame (paper) and nearly collinear sides of different rooms made collinear (both).
        boundary: the paper's convex-hull boundary with Algorithms 2 and 3. None: on for
            ``paper``, off for ``floorplane``.
        shared_walls: facing walls of neighbouring rooms are made consistent (ours) by moving
            whole rooms (drift displaces rooms, their shapes stay good): rooms never overlap,
            shared walls are at least 5 cm thick, or ``wall_thickness``. None: on for
            ``floorplane``, off for ``paper``.
        refine_corners: Algorithm 1 refits each wall line to its points after k-means (see
            :func:`griha.geometry.corners.corner_from_boundary`).
        paper_floor_check: paper: a wall-floor boundary point is dropped where the depth of
            its floor pixel puts it more than this share of the camera's height above the
            floor (the height from the depth of the photo's floor pixels,
            :func:`~griha.geometry.projection.camera_height_from_depth`; see
            :func:`~griha.geometry.projection.backproject_floor_edges`). Behind furniture a
            layout's floor pixel sees the furniture's front, and Algorithm 1's k-means then
            puts the corner there. A photo left with fewer than 6 points keeps them all, and
            so does one whose checked points give no corner (with a warning). Table 3's 5
            floors per preset (``python eval/tables.py -m dataset=classrooms,offices,labs
            method=paper inputs=oracle,model +options.paper_floor_check=0.07
            results_dir=results/paper_floor_check``), area MAPE classrooms / offices / labs:
            true depth and layouts 69.89 / 19.54 / 31.40 -> 2.92 / 10.02 / 27.08 % (no
            classroom lost; the labs' benches line most walls), the networks 32.88 / 19.31 /
            36.17 -> 33.81 / 18.58 / 38.11 % (the depth network's far floor is too noisy for
            the test). None (default): the paper as published, every point.
        use_door_photos: floor-plane: door photos' boundaries also support walls.
        collinear_tolerance: metres; sides closer than this are snapped collinear.
        boundary_tolerance: metres; corners this close to the hull are aligned to it.
        shared_wall_max_gap: metres; facing walls farther apart are not a shared wall.
        shared_wall_resize: floor-plane with ``shared_walls``: metres, the scatter assumed of
            a room's side when a shared wall comes out thinner than ``shared_wall_target``
            or two rooms overlap (by up to ``shared_wall_overlap``): the rooms' sides move
            as well as the rooms, each by its share of a least-squares solution with the
            rooms' positions scattered by ``shared_wall_drift`` and their scales by
            ``shared_wall_scale`` (:func:`griha.geometry.polygons.resize_at_shared_walls`),
            before the translation-only step. 0: translations only (as before). None: 0.03
            for learned layouts (a photo that reads a desk's top edge as the wall's foot
            makes its room too large on one side), 0 for true ones (whose sides are right to
            centimetres: 0.05 cost offices +0.15 +- 0.06 points of area on the held-out
            floors). Chosen on the selection set (20 floors per preset, ``shared_wall_drift``
            0.1), paired against 0, points of area / aspect MAPE, classrooms / offices /
            labs: 0.03 -0.11 / -0.09 / -0.00 and +0.06 / +0.08 / -0.00; 0.05 -0.23 / -0.16 /
            +0.01 and +0.15 / +0.20 / +0.04; 0.1 -0.33 / -0.11 / +0.08 (larger values trade
            aspect for area, the split between two rooms' sides hurts the one that was
            right); held-out floors (30 per preset) with 0.03: -0.05 / -0.10 / -0.01 and
            +0.00 / +0.00 / -0.00, with 0.05 -0.11 / -0.19 / -0.03 and +0.03 / +0.10 / +0.01
            (``results/compare_shared_resize_*.md``).
        shared_wall_drift: metres, ``shared_wall_resize``'s prior scatter of a room's position.
        shared_wall_scale: ``shared_wall_resize``'s prior scatter of a room's scale about its
            centre (a fraction; a camera height off by 3 cm in 1.5 m scales a room by 2 %).
            0: no scale term (the default): on the selection set 0.02 (with 0.05 for the
            sides) changed area MAPE by -0.50 +- 0.51 / +0.06 +- 0.30 / +0.44 +- 0.30 points
            against the sides alone's -0.23 / -0.16 / +0.01.
        shared_wall_target: metres, the wall thickness that ``shared_wall_resize`` pulls a
            too-thin shared wall to (the synthetic world's partitions are 0.10-0.24 m).
        shared_wall_overlap: metres, the deepest overlap of two rooms that
            ``shared_wall_resize`` still takes for a shared wall.
        wall_thickness: metres, ``"median"`` (the median gap of all shared walls) or None
            (keep each wall's own thickness, only widen those under 5 cm).
        min_segment_points: boundary points a wall segment needs.
        door_score: detector boxes below this score are ignored. 0.55 (was 0.5; 0.5 is
            still an option): with ``door_cut_margin=0.01`` on the selection set (20 floors
            per preset, learned layouts) door precision@30cm 71.2 / 65.4 / 64.4 -> 74.3 /
            76.0 / 67.3 % (classrooms / offices / labs), recall@30cm 78.8 / 83.4 / 75.2 ->
            78.8 / 85.3 / 75.2 % (``results/door_precision_select20.md``).
        door_photo_score: a door photo with no box above ``door_score`` keeps its best door
            box when it scores at least this (the protocol says the photo shows a door). The
            detector runs at the lowest of the door thresholds, so that it reports such boxes.
            0.25: the default was 0.05 before the thirteenth stop, but the detector ran at its own
            0.25 and hid the boxes under it, so 0.25 was what the plans used; 0.05 in effect
            adds one false door on the selection set (offices) and finds none
            (``results/door_precision_select20_final_stage4.md``).
        door_corner_score: corner photos' boxes below this score are ignored (None: as
            ``door_score``); a door photo's boxes keep ``door_score``.
        door_cut_margin: a door box whose left or right edge lies within this fraction of
            the image width of the image border (and at least 1.5 pixels) is cut by it: only
            its other edge is a jamb (floor-plane method). 0.01 (0: 1.5 pixels, as before):
            the detector's edges miss the border by a few pixels, and such a box, taken as
            whole, put a second door half a metre beside the real one.
        door_corner_cut: corner photos' boxes cut by the image's left or right border place
            doors too (as a jamb, :func:`griha.geometry.doors.merge_doors`); False: ignored.
        door_frames: whose door boxes place doors: ``"all"`` photos' (default) or only the
            door photos' (``"door"``; a corner photo's boxes are then ignored).
        door_merge_radius: metres, views of one room's doors on the same side whose centres
            are closer than this are one door (:func:`griha.geometry.doors.merge_doors`).
        door_foot_in: floor-plane: metres; a box whose bottom row meets the floor more than
            this in front of the wall it is placed on (a cupboard or a shelf standing in front
            of the wall, :func:`griha.geometry.doors.door_foot_offset`) places no door; None:
            not checked. Boxes cut by the image's bottom border show no foot and are kept;
            the capture's own boxes (``doors="oracle"``) are doors and are not checked (a
            bench hides some of their feet: Table 3's true-input labs rows lost a door).
        door_foot_out: floor-plane: metres; the same beyond the wall (a window's sill, whose
            rays meet the floor far outside the room); None: not checked. Chosen (0.3 / 0.6,
            every photo's boxes) on the selection set (20 floors per preset, learned layouts,
            door stage 5; ``python eval/door_plans.py``,
            ``results/door_precision_select20_foot.md``): placed doors' precision@30cm 72.5 /
            77.1 / 67.0 -> 74.2 / 80.7 / 74.0 % (classrooms / offices / labs), recall@30cm
            75.8 / 84.7 / 76.2 -> 74.2 / 84.7 / 76.2 %; on 30 held-out floors per preset
            (``results/door_precision_heldout30_foot.md``) precision 87.3 / 81.6 / 72.8 ->
            89.9 / 83.3 / 77.1 %, recall 87.3 / 90.3 / 81.5 -> 87.3 / 90.3 / 80.1 % (labs'
            two doors lost: benches hide the feet of two of the dropped true-door boxes). On
            the selection set the true doors' boxes that are not cut meet the floor within
            0.3 m of their walls in 157 of 164 corner-photo and 213 of 218 door-photo views;
            0.2 / 0.4 lost more doors on the held-out floors.
        door_foot_frames: whose boxes the foot checks apply to: ``"all"`` photos' (default;
            corner photos' alone: labs' precision 72.4 % on the selection set) or only the
            ``"corner"`` photos' (the protocol puts a door in every door photo).
        floor: floor-plane method: ``"calibrate"`` (default) intersects rays with the
            capture's ``floor_y`` and then self-calibrates each room's floor height from its
            photos' disagreement about its walls (no depth needed; removes most of the
            vertical drift of the poses against a single ``floor_y``, see
            :mod:`griha.geometry.floorcal`); ``"capture"`` uses ``floor_y`` as it is;
            ``"depth"`` re-estimates the floor per room from the depth of floor pixels (needs
            depth). Without ``floor_y`` the floor always comes from depth, per room.
        estimated_floor_std: ``"calibrate"`` without ``floor_y``, with model depth and
            ``estimated_floor="rooms"``: each room's floor estimated from the network's depth
            is self-calibrated too, with
            this prior standard deviation of its offset (metres; half of it for a room's
            departure from the trend, and offsets up to twice it allowed): the network's depth
            scale is uncertain by several percent of the camera height. With sensor (oracle)
            depth the estimate is kept as it is.
        estimated_floor: without ``floor_y`` and with model depth: ``"storey"`` (default)
            takes one floor for the whole capture, the median over all its photos of camera Y
            minus the depth network's camera height, and then calibrates it as a capture's
            ``floor_y`` (drift trend, depth heights) with ``estimated_floor_start`` as the
            prior standard deviation where the path starts; ``"rooms"``: each room's own
            floor from its photos' depth, calibrated room by room with
            ``estimated_floor_std``. A room's own floor from depth is off by 7-11 cm rms
            (per photo 0.1-0.2 m); pooled over a capture's photos it is the storey's floor
            to a few centimetres, and the rooms' differences are the poses' drift, which the
            calibration measures with its trend.
        estimated_floor_start: metres, see ``estimated_floor``.
        floor_max_std: ``"calibrate"``: metres; a room whose own floor offset has a larger
            standard error is reported (with ``floor_trend`` it follows the other rooms' trend,
            without it keeps the capture's floor).
        floor_trend: ``"calibrate"``: model the offsets of all rooms together as drift that
            grows with the path walked plus a per-room departure (see
            :mod:`griha.geometry.floorcal`); False: one independent offset per room.
        floor_rate_prior: ``floor_trend``: prior standard deviation of the vertical drift
            rate, metres per metre of path walked (the synthetic world's drift is 0.002).
            None: 0.01 for true layouts, 0.003 for the layout network's, whose rooms' own
            evidence is biased (the trend, anchored where the path starts, would turn that
            into a drift rising along the path): with them 0.003 against 0.01 gave 2.78 / 3.83
            / 4.55 % against 2.82 / 3.84 / 4.62 % area on the train split (20 captures per
            preset, ``eval/model_plans.py``) and 5.81 / 6.18 / 7.14 % against 5.95 / 6.53 /
            7.29 % on the benchmark floors (classrooms / offices / labs, one-off runs); with
            true layouts 0.003 was slightly worse on seeds 2000-2009 of ``eval/backend.py``'s
            benchmark (0.94 / 1.28 / 1.24 % against 0.83 / 1.19 / 1.26 %).
        floor_start_prior: ``"calibrate"`` with the capture's ``floor_y``: metres, prior
            standard deviation of the floor offset where the path starts (ARCore's plane
            detection puts the floor within a centimetre or two there; the drift grows
            from it). None: 0.015 for true layouts, 0.03 for the layout network's, whose
            common distance bias the offset at the start partly takes up. True layouts
            (chosen on captures that the reported numbers do not use: heavy clutter,
            default pose noise, ``eval/backend.py``'s evaluation of seeds 2000-2009, one-off
            runs): 1.01 / 1.44 / 1.25 % area (classrooms / labs / offices) with 0.03, 0.83 /
            1.26 / 1.19 % with 0.015, 0.86 / 1.21 / 1.21 % with 0.01. The layout network:
            0.015 against 0.03 gave 3.16 / 4.74 / 4.25 % against 3.02 / 4.84 / 4.33 % on the
            train split (20 captures per preset, ``eval/model_plans.py``) and 6.91 / 7.67 /
            7.13 % against 6.03 / 7.72 / 7.27 % on the benchmark floors (``eval/tables.py``).
        floor_tilt: ``"calibrate"``: also model each photo's own tilt, yaw (0.4 degree prior)
            and position (1.5 cm prior) errors (gravity a fraction of a degree off moves far
            walls by centimetres) and remove them from its points (``floor_tilt_correct``);
            see :mod:`griha.geometry.floorcal`. None: on for true layouts, off for the
            layout network's, where it was mixed (train split, 20 captures per preset,
            ``results/model_plans_tilt_train.md``: 2.78 / 3.83 / 4.55 % area without, 2.54 /
            4.06 / 4.49 % with, classrooms / offices / labs; benchmark floors, one-off, with
            ``floor_rate_prior`` 0.01: 5.95 / 6.53 / 7.29 % without, 5.60 / 6.86 / 7.47 %
            with; a learned boundary's own errors are not a pose's). With true layouts,
            heavy clutter and default pose noise (``eval/backend.py``, seeds 1000-1009,
            ``results/backend.md``): 1.65 / 2.05 / 1.80 % area (classrooms / labs /
            offices) without, 1.60 / 1.19 / 1.53 % with; without noise it fits some pixel
            noise as tilts (0.09 -> 0.36 % worst).
        floor_tilt_correct: with ``floor_tilt``, remove the photos' estimated errors from
            their points before the rooms are fitted (False: nuisance terms of the floor
            calibration only; seeds 1000-1009 as above, one-off run: 1.75 / 1.68 / 1.56 %).
        yaw_correction: floor-plane with ``local``: remove one common yaw error per room
            (``"room"``, default: drift turns a room's photos alike, and one photo's far walls
            give noisy directions), each photo's own (``"photo"``) or none.
        register_doors: floor-plane: register each photo with doors onto its room's walls
            before placing its doors.
        resplit_walls: floor-plane: ignore the layout's wall labels and split each photo's
            floor boundary into wall segments by geometry (axis-aligned runs in the building's
            Manhattan frame, see :mod:`griha.geometry.runs`). None: on for model layouts
            (whose wall-wall splits are unreliable), off for oracle layouts.
        manhattan: where the building's Manhattan angle comes from: ``"boundary"``, the
            directions of the photos' wall-floor boundaries in the plan (exact with true
            layouts); ``"lines"``, the photos' straight edges (OpenCV's line segment detector)
            read as horizontal world lines through the gravity-aligned poses (see
            :mod:`griha.geometry.vanishing`; needs no layout, so it does not inherit a layout
            network's errors; falls back to ``"boundary"`` with a warning when the photos have
            too few edges). None: ``"lines"`` for the floor-plane method with model layouts,
            ``"boundary"`` otherwise. With ``resplit_walls``, ``"boundary"`` takes the angle
            from lines fitted to the photos' axis runs (:func:`_runs_angle`); the short chords
            it started from were biased by the boundary's pixel steps (up to 2.7 degrees off
            with true layouts and poses; with the layout network on the train split, 20
            captures per preset, area MAPE per room 4.13 / 3.93 / 6.13 -> 3.27 / 3.81 / 4.40
            %, classrooms / offices / labs; ``"lines"`` gives 2.97 / 3.50 / 4.00 %).
        wall_support: floor-plane: how the wall on each side of a room is chosen among its
            photos' segments, in the room fit and in the floor calibration's wall grouping
            (see :func:`griha.geometry.floorcal.calibrate_floors`): ``"consensus"``, the
            offset that most photos agree on (within 15 cm + 3 % of the distance; see
            :func:`griha.geometry.walls.fit_room_rectangle`),
            robust to a learned boundary that puts one photo's wall far off; ``"points"``, the
            group of nearby offsets (single linkage) with the most boundary points. None:
            ``"consensus"`` for model layouts, ``"points"`` for oracle layouts (on the
            benchmark's labs floors with true layouts: 2.06 % area MAPE with points, 2.31 %
            with consensus).
        wall_vote: with ``wall_support="consensus"`` and learned layouts, what a photo's
            agreement with a candidate wall counts: ``"photos"``, one each; ``"support"``,
            how firmly the layout network's wall-floor map supports the photo's fitted
            wall-floor line (:func:`griha.models.layout_post.floor_line_support`: a foot
            the network smeared out behind furniture votes little). Nothing changes with the
            capture's own layouts (no support: one each). Chosen on the selection and
            held-out sets (20 and 30 floors per preset): area MAPE, paired, support -
            photos, -1.03 +- 0.61 / +0.10 +- 0.31 / -0.23 +- 1.93 and -0.93 +- 0.55 / -0.02
            +- 0.23 / -0.05 +- 0.50 points (classrooms / offices / labs); a vote per
            segment (its points' mean support) was worse in labs.
        ceiling_rescue: floor-plane with ``resplit_walls``: where a photo's wall-ceiling
            boundary puts the wall more than ``ceiling_tolerance`` farther than its wall-floor
            boundary does (furniture hides the wall's foot), the floor point is moved out to
            the wall, with the room's ceiling height measured from its photos' floor/ceiling
            pairs (see :mod:`griha.geometry.ceiling`). None: on for model layouts (true
            layouts have no hidden boundary).
        corner_rays: floor-plane with ``resplit_walls``: use the photos' corner edges (where
            two walls of a layout meet side by side, a vertical line whose azimuth from the
            camera does not depend on heights): a room side without a wall segment is placed
            where these rays meet its neighbouring walls
            (:func:`~griha.geometry.walls.fit_room_rectangle`; with true layouts, which are
            not re-split, only for a room with exactly one such side, which would otherwise
            be lost: a 16:9 photo can cut off a wall's foot); on the
            benchmark offices floors with the layout network (``eval/model_plans.py``), 7.27
            -> 6.47 % area and 5.37 -> 4.02 % aspect MAPE.
        corner_adjust: with ``corner_rays``, also adjust every room's rectangle so that its
            corners lie on the rays (least squares against the walls' own offsets,
            :func:`~griha.geometry.walls.adjust_to_corner_rays`). None: on for the layout
            network's layouts, whose wall-wall edges are better than their floor boundary
            (train split, 20 captures per preset: area 3.02 / 4.33 / 4.84 -> 2.82 / 3.84 /
            4.62 %, aspect 1.20 / 1.92 / 2.14 -> 0.76 / 1.22 / 1.55 %, classrooms / offices /
            labs; benchmark floors: area 6.03 / 6.47 / 7.72 -> 5.95 / 6.53 / 7.29 %, aspect
            2.89 / 4.02 / 4.83 -> 2.53 / 2.39 / 2.76 %), off for true layouts (benchmark
            floors: offices 1.58 -> 1.70 % area).
        notches: floor-plane: an L-shaped room is its rectangle with one corner cut away
            where the photos' walls show it (an inner wall, an empty corner that no line of
            sight crosses; :func:`griha.geometry.notch.find_notch`); off: every room is a
            rectangle. None: on for true layouts, off for the layout network's. On the
            synthetic world's L rooms (18 floors drawn with ``l_shaped=1``, 36 L and 51
            rectangular rooms, a one-off run) with true layouts the L rooms' mean area error
            went from 15.9 / 16.8 / 21.4 % to 1.5 / 3.9 / 4.7 % (classrooms / offices /
            labs) and no rectangular room was cut; with the network's layouts (trained on
            floors with 30 % L rooms) notches were found in 9 of the 51 rectangular rooms
            and the L rooms got worse (19.6 / 19.1 / 20.2 -> 40.4 / 20.7 / 47.3 %); taking
            only notches with both inner walls seen cut none of the rectangular rooms but
            gained little (18.7 / 18.8 / 20.2 %). With ``notch_widen`` 0 (the network's
            default since) the L rooms there went to 16.0 / 17.6 / 19.7 % with no rectangular
            room cut, but on the benchmark seeds' L floors no L room was found, on 10
            held-out benchmark-like floors per preset (rectangular rooms) 4 of 30 captures
            changed (4.13 / 5.16 / 9.09 -> 4.31 / 5.03 / 9.08 %) and on Table 3's floors 5.50
            / 5.47 / 5.96 -> 5.66 / 5.36 / 5.96 % (15 floors), so it stays off.
        notch_min_side: metres, ``notches``: the shortest notch side (and room arm) considered.
        notch_max: ``notches``: the most corners cut from one room (1: L rooms only; default
            4, each corner searched on its own, see :func:`griha.geometry.notch.find_notches`:
            T and Z rooms lose two corners). The synthetic world draws no room with more than
            one notch; on its L and rectangular rooms (42 floors, one-off) 4 and 1 gave the
            same plans.
        notch_widen: ``notches``: photos that must see a wall beyond a side of the fitted
            rectangle before the notch search starts from beyond it (the rectangle fit may
            take a notch's inner wall as a side); 0: never. None: 1 for true layouts, 0 for
            the network's, whose boundaries stray beyond the walls (a slanted run of one
            photo widened a room by 0.9 m, and the notch cut from it was wrong).
        notch_corners: floor-plane: where ``notches`` cut nothing, look for an L room's
            notch in the corners the corner photos show: two of one kind in staircase order
            are the notch's two ends (:func:`griha.geometry.photo_corners.notches_from_corners`;
            needs no rectangle that covers the whole L, unlike ``notches``), with true
            layouts and the network's alike. On the development set above (18 floors with
            ``l_shaped=1``, the layout network's layouts, capture poses) the L rooms' mean
            area error went from 16.2 / 19.3 / 19.5 % to 12.3 / 12.6 / 13.1 % (classrooms /
            offices / labs; 19 of 36 L rooms cut, none of the 51 rectangular ones); with true
            layouts one more office L room was found (3.91 -> 3.22 %).
        notch_corner_single: ``notch_corners``: also a notch of which one end alone was
            photographed (a corner on one side of the room that lies ``notch_corner_gap``
            inside the side the other corners show; the other edge from where the walls are
            seen to end). Development set: L rooms 12.0 / 15.6 / 19.5 % with pairs only.
        notch_corner_gap: metres, ``notch_corners``: two corners of one kind must lie at
            least this far apart on both axes, a single end this far inside. With 0.6 (=
            ``notch_min_side``) the layout network's corners cut 5 of the 51 rectangular
            development rooms (a corner photo's corner 0.6-0.9 m off), with 0.8 one, and
            one office of the synthetic train split (a pair 0.8 x 0.9 m apart).
        corner_ray_sd: radians, ``corner_adjust``: standard deviation of a corner edge's
            azimuth (train split: 0.005 and 0.02 no better than 0.01).
        corner_wall_sd: metres, ``corner_adjust``: standard deviation of a wall's offset from
            one photo's learned boundary (or its photos' spread, if larger). 0.1 was a little
            better on the train split (2.71 / 3.79 / 4.39 % against 2.78 / 3.83 / 4.55 % area)
            but mixed on the benchmark floors (aspect 1.94 / 2.60 / 2.85 % against 2.52 /
            2.31 / 2.60 %), 0.03 worse (``results/model_plans_corner_wall_sd.md``).
        wall_photo_offset: floor-plane: a photo with several runs in a wall's group counts
            once with the run farthest out (``"outer"``: a wall's foot is the farthest
            boundary a photo sees there, furniture only adds runs in front of it) or with
            their mean (``"mean"``); see :func:`~griha.geometry.walls.fit_room_rectangle`.
            With the layout network rooms came out too small in offices and labs (mean
            signed area -2.3 / -2.8 %, 0.0 % in classrooms, train split). ``"outer"`` against
            ``"mean"``, area MAPE classrooms / offices / labs (``python eval/model_plans.py
            --variant default --variant photo-mean:wall_photo_offset=mean``,
            ``results/model_plans_photo_offset_*.md``): train split, 20 captures per preset
            (the selection set) 2.96 / 3.45 / 3.92 against 2.78 / 3.83 / 4.55 %, val split (5
            per preset, also for selection) 2.82 / 3.35 / 6.07 against 3.28 / 3.71 / 6.41 %;
            reported: test split (5 per preset) 3.59 / 4.74 / 4.96 against 3.88 / 4.41 / 4.83
            %, benchmark floors (Table 3) 5.70 / 5.15 / 7.46 against 5.81 / 6.18 / 7.14 %, the
            6 captures of ``eval/capture_variants.py`` as stored 4.20 against 3.89 %. True
            layouts give one segment per wall label, so nothing changes with them. A number
            ``w`` in [0, 1] moves the mean ``w`` of the way to the outer run; rechecked with
            today's pipeline (2026-12-22; ``--variant mean:wall_photo_offset=mean --variant
            o50:wall_photo_offset=0.5``, ``/tmp`` one-offs), outer / mean / 0.5: selection set
            3.90 / 4.08 / 3.99, 3.74 / 3.80 / 3.71, 5.00 / 5.53 / 5.15 %; held-out floors
            3.89 / 4.51 / 4.17, 4.79 / 3.68 / 4.07, 7.41 / 7.83 / 7.55 % (offices' rooms too
            large there by +2.8 % with outer, +0.9 % with mean): outer stays.
        wall_outer_gap: floor-plane with ``wall_photo_offset="outer"``: metres, a photo's
            runs within this distance inside its outer run are averaged with it (one wall
            foot seen in pieces, whose farthest piece is farthest by noise); None (default):
            the outer run alone. On 30 held-out floors per preset the offices' rooms come
            out 2.4 % too large on average (``"mean"``: 0.7 %, but worse in classrooms and
            labs); on the selection set (``python eval/model_plans.py --splits train val
            --limit 30 --variant default --variant g10:wall_outer_gap=0.1 --variant
            g20:wall_outer_gap=0.2``, ``results/model_plans_outer_gap_trainval.md``) area
            MAPE 4.02 / 3.75 / 4.93 -> 4.05 / 3.77 / 4.94 % (0.1) and 3.99 / 3.79 / 5.22 %
            (0.2), classrooms / offices / labs: no gain, off.
        wall_range_power: floor-plane: a wall's photos weigh ``(1 + r^2)^(-p/2)`` by their
            distance ``r`` from it (:func:`~griha.geometry.walls.fit_room_rectangle`'s
            ``range_power``; 0, the default: equally). Selection set (35 captures per preset,
            ``python eval/model_plans.py --splits train val --limit 30 --variant
            range4:wall_range_power=4``, ``results/model_plans_wall_range_{co,labs}.md``):
            area 4.48 / 4.06 / 5.85 -> 4.44 / 4.04 / 5.78 % with 2, 4.42 / 4.03 / 5.74 % with
            4 (classrooms / offices / labs), aspect unchanged: better everywhere by less than
            the noise of a reported set, so not switched on (not run on the test split or
            the benchmark floors).
        floor_range_power: floor-plane: the floor calibration's rows of a photo weigh
            ``(1 + a^2)^(-p/2)``, ``a`` its distance-to-height ratio to the wall
            (:func:`~griha.geometry.floorcal.calibrate_floors`' ``range_power``; 0, the
            default: equally). Much worse on the selection set (the far views are the
            calibration's leverage): 4.48 / 4.06 / 5.85 -> 5.81 / 5.80 / 6.21 % area with 2,
            5.89 / 8.39 / 6.26 % with 4 (``results/model_plans_floor_range_{co,labs}.md``).
        layout_type_fit: with ``--layout model``, the layout predictor's ``type_fit_weight``
            (the room-type head's likeliest templates fitted, the one the boundary maps
            support best kept, :func:`griha.models.layout_post.select_layout`); None: the
            predictor's default.
        layout_floor_anchor: the layout predictor's ``floor_anchor`` (the floor lines refitted
            through the corner maps' peaks, :func:`griha.models.layout_post.fit_layout`);
            None: the predictor's default.
        layout_ceiling_anchor: the same for the ceiling lines (``ceiling_anchor``).
        layout_floor_huber_low: the layout predictor's ``floor_huber_low`` (the floor lines'
            Huber threshold in pixels for columns below the line); None: the predictor's
            default.
        layout_map_offset: the layout predictor's ``map_offset``: network input pixels by
            which its lines lie below the photo's content, taken back when the label maps are
            drawn. The bundled network (stage 8) was trained with OpenCV's nearest resize
            (:func:`griha.data.layout_targets.resize_labels`), which put the targets of its
            stretched-back crops (30 % of the photos) 0.3-0.45 input pixels low or right;
            0.25 and 0.5 moved the floor calibration's signed height error towards 0 on the
            selection set (classrooms / labs -0.7 / -0.8 -> -0.2 / -0.1 cm at 0.25) but not
            the plans (area 3.90 / 3.74 / 5.00 -> 3.94 / 3.78 / 5.22 %, and 4.51 / 3.86 / 4.91
            % at 0.5, ``results/model_plans_map_offset_trainval.md``), so None: the predictor's
            default, 0.
        layout_edge_snap: the layout predictor's ``edge_snap``: map pixels within which each
            wall's fitted floor line moves onto the photo's own edge between floor and not
            floor (:func:`griha.models.layout_post.snap_to_edges`); None: the predictor's
            default, 0 (off). On the selection set (20 floors per preset, ``python
            eval/model_plans.py --splits none --bench data/generated/select20/320x240
            --variant default --variant s25:layout_edge_snap=2.5``) area MAPE, paired, +0.23
            +- 0.47 / -0.20 +- 0.19 / +0.59 +- 0.47 points at 2.5 and -0.09 / +0.11 / +0.02 at
            1.5 (classrooms / offices / labs; ``results/model_plans_edge_snap_select20.md``),
            the rooms' mean signed area +1.5 / +0.8 / +1.4 -> +2.3 / +1.3 / +2.4 % at 2.5:
            the back end's choices that favour the farthest run of a wall
            (``wall_photo_offset="outer"``) were made for the network's lines, which lie
            about a pixel low; with ``wall_photo_offset="mean"`` too, -0.32 / +0.08 / -0.11
            against the default (``mean`` alone -0.44 / +0.28 / -0.27). On the 30 held-out
            floors per preset 2.5 gives +0.86 / -0.02 / +0.68
            (``results/model_plans_edge_snap_heldout30.md``). Off.
        layout_edge_snap_ceiling: the same for the ceiling lines (``edge_snap_ceiling``):
            +0.09 / +0.00 / +0.00 points at 1.5, +0.23 / -0.06 / +0.05 at 2.5 on the
            selection set. Off.
        floor_depth_sigma: floor-plane with the floor calibration: metres, the error assumed
            of a room's floor offset measured from the depth maps (the median over its photos
            of the camera height minus the height the depth of its floor pixels shows,
            :func:`~griha.geometry.projection.camera_height_from_depth`; stage 1 then runs the
            depth network). The rooms' measurements are smoothed into the capture's drift
            trend along the path (:func:`~griha.geometry.floorcal.offset_trend`), and each
            room's offset becomes the inverse-variance mean of the calibration's (with the
            standard error it reports) and the trend's (:func:`_blend_depth_heights`). The two
            err independently, and the calibration's reported error follows its real one where
            its wall evidence is weak: on 10 held-out benchmark-like floors per preset with the
            layout network, the calibration left the rooms' vertical drift wrong by 3.3 / 3.3
            / 6.6 cm rms (classrooms / offices / labs), the depth network's heights per room by
            6.9 / 11.1 / 8.1 cm, and the trend blended as here by 2.9 / 2.5 / 2.5 cm (``/tmp``
            one-offs over ``make_plan``). Area MAPE with 0 / 0.08 / 0.12 / 0.2 (``python
            eval/model_plans.py ... --variant s0:floor_depth_sigma=0 ...``,
            ``results/model_plans_floor_depth_trend_*.md``): held-out floors 4.13 / 3.91 /
            3.87 / 3.89, 5.02 / 5.96 / 5.26 / 4.79, 9.12 / 7.76 / 7.47 / 7.41 %; the selection
            set (train and val, 35 captures per preset) 4.10 / 3.95 / 3.87 / 3.90, 3.77 /
            4.11 / 3.85 / 3.74, 5.17 / 4.74 / 4.90 / 5.00 %. Blending each room with its own
            depth measurement instead of the trend gained less (0.12: held-out 3.98 / 5.03 /
            7.55 %, ``results/model_plans_floor_depth_*.md``), a fixed 0.4 : 0.6 blend lost in
            offices (5.02 -> 7.80 %). With the capture's own depth files (true depth here; a
            depth sensor's would be near it) and true layouts, 0.02 takes Table 3's oracle
            rows from 1.06 / 1.58 / 1.18 to 0.67 / 0.86 / 0.77 % area (5 floors) and from
            1.12 / 1.52 / 1.22 to 0.72 / 0.76 / 0.72 % (15 floors; ``python eval/tables.py
            -m dataset=classrooms,offices,labs method=floorplane inputs=oracle [floors=15]
            +options.floor_depth_sigma=0.02 results_dir=outputs/fds_oracle``; measured with
            the 95th-percentile height estimator). 0: off. None: ``sensor_depth_sigma`` where
            the back end reads the capture's depth files (``depth="oracle"``), else 0.2 for
            learned layouts and 0 for true ones (whose calibration is better than the depth
            network's heights).
        sensor_depth_sigma: metres, ``floor_depth_sigma``'s default with the capture's depth
            files (a depth sensor's; their heights come from the histogram peak near the top
            of the floor pixels' heights, which ranging noise does not bias,
            :func:`_camera_heights`). With learned layouts, 0.02 against 0.2 took the
            selection set (20 floors per preset) from 6.84 / 4.64 / 8.65 to 6.01 / 3.61 /
            7.56 % area (classrooms / offices / labs) with depth files of 2 % per-frame and
            2 %-per-metre per-pixel noise (the ``depth_noisy`` capture variant), where the
            95th-percentile estimator made rooms 10 % too large (``results/FINDINGS.md``).
        floor_depth_bias: with ``floor_depth_sigma``: metres, the prior standard deviation of
            a bias that all of a capture's depth heights share (a depth network's scale error
            on photos unlike its training set lifts every room's floor alike; see
            :func:`~griha.geometry.floorcal.offset_trend`'s ``bias_prior``): the depth maps
            then measure the drift's rate, and its offset at the start is the capture's
            ``floor_y`` (``floor_start_prior``). None or 0: no bias term (the default). On
            the Structured3D floor (``eval/real_layout.py``'s sessions, network layouts) the
            depth heights came out 5.4 cm low on average and made the rooms' heights worse
            (3.3 -> 4.5 cm rms, area 14.28 -> 14.87 %); 0.1 / 0.3 took that to 4.0 / 3.9 cm
            and 14.50 / 14.43 %, but on the synthetic floors the bias term cost labs 0.1-0.6
            points (area MAPE, 0 / 0.1 / 0.3: held-out 3.89 / 3.98 / 4.02, 4.79 / 4.69 /
            4.60, 7.41 / 7.61 / 7.83 %; selection set 3.90 / 3.90 / 3.90, 3.74 / 3.73 /
            3.73, 5.00 / 5.12 / 5.18 %; ``python eval/model_plans.py ... --variant
            bias30:floor_depth_bias=0.3``, ``/tmp`` one-offs).
        camera_margin: floor-plane: metres a room's wall is put beyond the farthest of the
            room's own corner photos' cameras when any of them stood outside it (a side that
            no wall segment supports, placed from stray evidence; see
            :func:`~griha.geometry.walls.fit_room_rectangle`'s ``cameras``), with a warning.
            A corner photo is taken from inside its room. 0: off. On the synthetic
            rectangular floors it moved walls only in classrooms of the 15-floor benchmark
            (Table 3: 5.67 -> 5.41 % area; the 5-floor rows, the held-out floors and the
            selection set the same to the digit); on the L floors of the benchmark seeds
            (``python eval/tables.py -m dataset=classrooms,offices,labs method=floorplane
            inputs=model l_shaped=0.5,1.0 cache_dir=data/generated/lshaped``; an L room's
            rectangle fitted
            to one leg's inner wall leaves the other leg's cameras outside) area MAPE at P =
            0.5 / 1 from 5.05 / 4.67, 7.95 / 12.57, 9.12 / 9.37 % (0) to 5.05 / 3.45, 7.40 /
            10.24, 7.74 / 6.24 % (classrooms / offices / labs); the Structured3D floor's
            10-corner living room no longer a 0.4 m sliver (``eval/real_layout.py``).
        upright: turn photos stored sideways or upside down (by their pose's gravity; a phone
            held in portrait whose app stores the sensor's landscape image and pose) upright
            before the networks and the boundary extraction see them (see
            :mod:`griha.io.upright`); dumps are turned back.
        max_photo_side: pixels; photos whose longer side is larger are downscaled to it
            (aspect ratio kept) as they load, with their intrinsics, door boxes, depth and
            layout maps (:mod:`griha.io.scaled`); the networks and the geometry then work at
            that size (``--dump`` writes layout maps and door boxes back at the photos' size,
            depth maps at that size, which the contract allows). None: every photo at its
            own size. The benchmark's 5-room offices floor written at 3840 x 2880
            (``python eval/bench.py --variant phone [--max-photo-side 0]``,
            ``results/bench_phone{,_full}/bench.md``, 2 threads): photos to plan 12.3 s with
            1024 against 21.5 s at full size, the benchmark process's peak memory 2.2
            against 7.4 GB, area MAPE 4.39 against 4.51 % (true inputs 0.73 / 0.65 %); the
            6 test captures at that size (``eval/capture_variants.py --variants phone``)
            3.96 % area with 1024 against 3.74 % for the same captures at 320 x 240.
        ceiling_pull_in: with ``ceiling_rescue``, also move floor points that lie beyond the
            wall the ceiling shows by more than this relative distance back onto it (a wall's
            foot cannot be behind the wall); None (default): never. Measured worse with the
            layout network (``results/model_plans_ceiling_pull_in.md``: 0.1 took the train
            split's labs from 4.55 to 5.11 % and the benchmark's from 7.14 to 7.71 % area;
            the room's ceiling height, measured from the same learned boundaries, is too
            uncertain to overrule the floor).
        ceiling_tolerance: relative distance by which the ceiling must put a wall farther
            than the floor before a floor point is moved.
        ceiling_fill: floor-plane (with ``resplit_walls`` only together with
            ``ceiling_rescue``): image columns that show the wall-ceiling boundary but no
            wall-floor boundary (a wide photo, or one close to a wall, that cuts off the
            wall's foot) take their wall points from the ceiling boundary at the room's
            ceiling height (measured from its photos' floor/ceiling pairs): ``"photos"``
            only in photos that give no wall segment from their floor (otherwise skipped),
            ``"columns"`` in every photo, ``"off"``. None: ``"columns"`` for model layouts
            (with ``ceiling_refine``, see there), ``"photos"`` for true ones. On 16:9 crops of
            6 test captures with true layouts (``eval/capture_variants.py``) ``"photos"`` took area
            MAPE from 12.5 % with 2 rooms unsolved to 4.1 % with none (``"columns"``: 4.4
            %, a one-off run); with the layout network it changed nothing there (15.8 %;
            ``"columns"`` 14.5 %, one-off). ``"columns"`` depends on the room's ceiling
            height, which pairs of learned boundaries measure too low where furniture hides
            most wall feet (``results/ceiling_height*.md``); with the layout network it was
            slightly worse on the benchmark floors (5.82 / 7.27 / 9.09 -> 5.99 / 7.56 / 9.27
            % area, classrooms / offices / labs, ``results/model_plans_ceiling_bench.md``),
            and with true layouts too (2.11 / 1.71 / 2.06 -> 2.29 / 1.66 / 2.53 %,
            one-off). ``"photos"`` changed nothing on the benchmark floors (no photo there
            lacks floor entirely). These numbers predate 2026-12-17; see ``ceiling_refine``.
        ceiling_refine: floor-plane with ``ceiling_rescue`` and the floor calibration: passes
            after the calibration, with the calibrated camera heights, in
            which the room's ceiling height is measured again and every column that shows
            the wall-ceiling boundary takes its wall from it (a learned wall-ceiling boundary
            is several times more precise than the wall-floor one), then the floor is
            calibrated again. It helped on the synthetic world's captures (train split, 20
            per preset, 2 passes with ``ceiling_fill="columns"``: 4.14 / 4.45 / 7.23 -> 3.36
            / 4.39 / 6.51 % area, classrooms / offices / labs) but not on the benchmark
            floors, which have longer walks and more drift (2 passes: 5.82 / 7.27 / 9.09 ->
            6.61 / 7.74 / 10.54 %; 3 passes: 8.40 / 8.00 / 15.33 %), see
            ``results/model_plans_ceiling*.md``. The reason: the ceiling height measured from
            floor/ceiling pairs is biased low where furniture hides most wall feet (0.1 m in
            labs after the calibration, 0.3 m before) and moves with the camera heights, so
            walls taken from the ceiling inherit a room-wide scale error. None (default): on
            for model layouts, off for true ones. Measured again on 2026-12-17 with the back
            end of that date and the renders of a fresh clone (``python eval/model_plans.py
            --splits train val --limit 20 --bench data/generated/bench/320x240 --variant
            default --variant refine:ceiling_refine=true,ceiling_fill=columns``,
            ``results/model_plans_ceiling_refine_today.md``), on the selection set (train and
            val splits, 25 captures per preset) area MAPE 5.20 / 4.37 / 7.33 -> 4.85 / 4.39 /
            6.36 % and aspect 2.38 / 1.55 / 2.79 -> 2.35 / 1.48 / 1.96 % (classrooms /
            offices / labs); reported, the benchmark floors: 5.70 / 4.41 / 7.46 -> 5.16 /
            4.71 / 6.57 % area, 2.10 / 2.26 / 2.96 -> 2.10 / 2.17 / 2.81 % aspect. With the
            true poses, the true ceiling heights would take the labs train split from 5.65 to
            3.04 % (a one-off upper bound): the measured height is what is left to improve.
        ceiling_passes: ``ceiling_refine``: passes in all, the first one included (each
            later one re-measures the ceiling height with the heights the one before
            calibrated).
        ceiling_refine_guard: ``ceiling_refine``: a room whose polygon contained all of its
            own cameras (by this many metres) before the later passes and does not after them
            keeps the polygon of the first pass, with a warning: a room holds the cameras
            that photographed it, and walls taken from a tilted wall-ceiling boundary can
            cut through it. None: off. Found on benchmark floor classrooms 900013, whose
            84 m² room the refinement cut to 27 m² (36.3 -> 4.0 % area with the guard); it
            triggers nowhere else among the 45 benchmark floors of Table 3 and the 105
            selection captures (``results/model_plans_layout_post_guard_*.md``).
        ceiling_level: floor-plane with the floor calibration: each photo's floor/ceiling
            pairs measure the ceiling's height above the floor with the photo's camera
            height, and the calibration holds every photo to one ceiling height for the
            storey (``ceilings`` of :func:`griha.geometry.floorcal.calibrate_floors`), which
            measures the vertical drift between rooms. A learned wall-floor boundary that
            stops at furniture measures the ceiling too low (0.1-0.3 m,
            ``results/ceiling_height*.md``), but alike in most photos, and the storey's
            height is a free unknown. Each room's photos give one row (their mean), and the
            ceiling is used only when two rooms or more measure it. With the layout network
            (``python eval/model_plans.py --bench data/generated/bench/320x240 --variant
            default --variant no-ceiling-level:ceiling_level=False``,
            ``results/model_plans_level.md``, 18 captures per preset): area MAPE 4.80 / 5.39 /
            7.57 -> 4.34 / 5.34 / 5.77 % (classrooms / offices / labs), on the benchmark
            floors alone 5.82 / 7.27 / 9.09 -> 6.03 / 7.27 / 7.72 %; on 20 train captures per
            preset 4.14 / 4.45 / 7.23 (the ``before`` rows of
            ``results/model_plans_ceiling_train_base.md``) -> 3.17 / 4.26 / 4.57 % with
            ``ceiling_photo_sigma=0`` (``results/model_plans_level_train.md``, whose ``s4`` /
            ``s8`` rows are ``ceiling_sigma`` 0.04 / 0.08). Office photos
            rarely show the ceiling, so little changes there. With true layouts see
            ``floor_tilt``.
        ceiling_storey: floor-plane, where the room's ceiling height is measured
            (``ceiling_rescue``, ``ceiling_fill``, ``ceiling_refine``): a room whose
            floor/ceiling pairs put its
            ceiling more than this many metres below the median of the storey's measured rooms
            (three or more) takes that median
            (:func:`~griha.geometry.ceiling.storey_ceiling_heights`); furniture that hides most
            of a room's wall feet measures it too low, never too high (the synthetic world's
            rooms share one ceiling). None (default): each room keeps its own. Measured on
            the selection set (``python eval/model_plans.py --splits train val --limit 20
            --variant default --variant storey10:ceiling_storey=0.1 --variant
            storey05:ceiling_storey=0.05``, ``results/model_plans_ceiling_storey.md``, 25
            captures per preset, layout stage 8): area MAPE 5.00 / 4.04 / 6.03 -> 5.34 /
            4.03 / 5.66 % with 0.1 (classrooms / offices / labs; 0.05: 5.32 / 4.03 / 5.72),
            although the rooms' measured heights got closer to the truth (labs train, 10
            captures: mean absolute error 0.100 -> 0.068 m, a one-off): mixed, so off.
            Rechecked with the pipeline of 2026-12-25 (``--splits none --bench
            data/generated/{select20,heldout30}/320x240`` and ``--splits train val``,
            ``results/model_plans_ceiling_storey_*.md``): 0.1 takes labs -0.02 / -0.52 /
            -0.24 points and classrooms -0.74 / +0.12 / +0.33: mixed again, off.
        ceiling_depth_check: floor-plane, where the room's ceiling height is measured: a
            floor/ceiling pair whose foot the photo's depth map shows on furniture (the
            pixels just above the wall-floor boundary more than ``ceiling_depth_tolerance``
            nearer than those just below the wall-ceiling boundary of the same column,
            :func:`~griha.geometry.ceiling.feet_seen_in_depth`) measures neither the room's
            ceiling height nor the photo's (``ceiling_level``); the rescue still moves it.
            Reads depth: the capture's depth files with ``depth="oracle"`` (frames without
            one are not checked), the depth network with ``"model"`` (only the ratio of two
            depths of one photo enters, so the network's scale error does not). Without a
            depth model the check is skipped with a warning. The pairs' mode measures the
            ceiling too low where furniture hides most of a room's wall feet, and walls taken
            from the ceiling then come out too close (a hand-made bench hiding 70 % of a
            room's wall feet: 34.4 -> 0.05 % area with the check). Default off: with the
            layout network the plans do not gain on balance. Measured with ``--variant
            check:ceiling_depth_check=true`` (tolerance 0.07; 0.05 and 0.1 tried) against the
            default: the selection set (``python eval/model_plans.py --splits train val
            --limit 30``, 35 captures per preset, ``results/model_plans_depth_check_{co,
            labs}.md``) area MAPE 4.25 / 3.77 / 5.17 -> 4.28 / 3.81 / 4.61 % (classrooms /
            offices / labs; 0.1: 3.97 / 3.80 / 4.99 %; 0.05: 4.58 / 3.84 / 4.87 %); 10
            held-out benchmark-like floors per preset (seeds 900100-900109, rendered by
            ``python eval/tables.py -m dataset=classrooms,offices,labs method=floorplane
            inputs=model floors=10 seed=900100 cache_dir=data/generated/heldout
            results_dir=outputs/heldout update_readme=false``, then ``--splits none --bench
            data/generated/heldout/320x240``, ``results/model_plans_depth_check_heldout_*.md``)
            4.13 / 5.16 / 9.09 -> 4.71 / 5.04 / 8.10 %; the benchmark floors of Table 3 (15
            per preset, ``python eval/tables.py -m dataset=classrooms,offices,labs
            method=floorplane inputs=model floors=15 +options.ceiling_depth_check=true
            results_dir=outputs/depth_check update_readme=false``) 5.50 / 5.47 / 5.96 -> 5.73
            / 5.46 / 6.63 %. Labs gains on the first two sets and loses on the third;
            classrooms loses on two; per capture the changes are several points either way
            (the photos' own ceiling heights, from fewer pairs, move the floor calibration).
            Tried and dropped: the check on the room's height only (no gain on the selection
            set), a test of the foot's floor distance against the wall's depth scaled by the
            floor in front of it (worse), moving unpaired hidden feet out by the depth ratio
            (labs 6.43 %, offices 15.31 %).
        ceiling_depth_tolerance: ``ceiling_depth_check``: relative distance, see there.
        ceiling_height: floor-plane: metres, a known ceiling height above the floor for every
            room (a tape measure, a building's drawings), used instead of the height each
            room's floor/ceiling pairs measure (``ceiling_rescue``, ``ceiling_fill``,
            ``ceiling_refine``; the photos' own heights of ``ceiling_level`` are still
            measured). None (default): measured. An upper bound of what a better measured
            height is worth, the true mean height of each capture's rooms
            (``python eval/model_plans.py --splits none --bench
            data/generated/heldout30/320x240 --variant default --variant
            truth:ceiling_height=truth``, 30 held-out floors per preset,
            ``results/model_plans_true_ceiling*_heldout30.md``, ``eval/compare_plans.py``):
            with the capture's drifting poses area MAPE 5.18 / 5.74 / 5.53 -> 5.64 / 5.83 /
            5.38 % (classrooms / offices / labs; paired +0.46 +- 0.51 / +0.09 +- 0.08 /
            -0.15 +- 0.68, none resolved; the calibration's height error 2.9 / 1.9 / 2.6 ->
            5.5 / 2.1 / 3.7 cm), with the true poses (``--poses true``) 4.31 / 5.16 / 5.75 ->
            3.47 / 5.20 / 3.46 %. The measured height carries the drift that the floor
            calibration then removes from walls and ceiling alike; a true one does not, so it
            pays only where the camera heights are right too.
        ceiling_quantile: floor-plane, where the room's ceiling height is measured: that
            quantile of the room's floor/ceiling pairs, or ``"mode"``, their mode
            (:func:`~griha.geometry.ceiling.room_ceiling_height`). A learned wall-floor
            boundary that stops at furniture puts pairs too low, never too high, so the mode
            measures the ceiling too low (``results/ceiling_height_today.md``: by 2.6 / 8.1 /
            8.6 cm on average in classrooms / offices / labs, 10 train captures each); an
            upper quantile offsets it. Default ``"mode"``. 0.65 was better on the
            selection set (``python eval/model_plans.py --splits train val
            --limit 20 --variant q65:ceiling_quantile=0.65 --variant
            q65-storey10:ceiling_quantile=0.65,ceiling_storey=0.1 --variant
            q70:ceiling_quantile=0.7``, ``results/model_plans_ceiling_quantile.md``, 25
            captures per preset, layout stage 8) against the mode
            (``results/model_plans_ceiling_storey.md``'s default rows): area MAPE 5.00 / 4.04
            / 6.03 -> 4.72 / 4.14 / 5.33 % (classrooms / offices / labs; 0.7: 5.31 / 4.16 /
            5.49), aspect 2.45 / 1.57 / 1.72 -> 2.51 / 1.56 / 1.55 %; on 35 captures per
            preset (``--splits train val --limit 30 --variant default --variant
            mode:ceiling_quantile=mode``, ``results/model_plans_ceiling_quantile35.md``) 4.48
            / 4.06 / 5.85 -> 4.01 / 4.16 / 5.13 % area; but the gain did not hold up on the
            reported sets: worse in the layout plan check (5 test captures per preset: 3.63 /
            4.16 / 4.95 -> 4.06 / 4.56 / 4.98 %, classrooms / offices / labs), mixed on Table
            3's 15 floors per preset (6.84 / 5.47 / 6.21 -> 6.17 / 5.36 / 6.77 %), and a
            quantile is not robust to stray pairs the way the mode is (16:9 crops of 6 test
            captures, ``eval/capture_variants.py --variants wide``: 11.90 -> 18.01 %; as
            stored 4.46 -> 5.18 %), so the mode stays the default.
        ceiling_sigma: ``ceiling_level``: metres, the scatter of the rooms' ceiling heights
            about the storey's (the synthetic world's rooms differ by up to 2 cm); it does not
            average over a room's photos.
        ceiling_tilt: ``ceiling_level``: radians, the poses' tilt jitter, which moves each
            photo's ceiling height by its tilt derivatives times it.
        ceiling_photo_sigma: ``ceiling_level``: metres, each photo's own error of its
            ceiling height beyond the tilt's, which averages over a room's photos. None: 0.1
            for model layouts (a learned wall-floor boundary that stops at furniture measures
            the ceiling too low, by more in some photos than in others), 0 for oracle layouts.
            With the layout network, 0.1 against 0 (one-off runs of ``eval/model_plans.py``
            and ``eval/capture_variants.py``): area MAPE 3.02 / 4.33 / 4.84 against 3.17 /
            4.26 / 4.57 % on 20 train captures per preset (classrooms / offices / labs), 6.03
            / 7.27 / 7.72 against 5.69 / 7.27 / 7.85 % on the benchmark floors, and on the 6
            test captures of the capture variants 4.27 against 4.76 % as stored, 11.40
            against 12.80 % for portrait crops, 18.38 against 19.04 % for 16:9 crops, 5.88
            against 6.23 % at double resolution: a room measured by one photo no longer
            anchors the others.
    """

    local: bool = True
    global_: bool = True
    boundary: bool | None = None
    shared_walls: bool | None = None
    refine_corners: bool = True
    paper_floor_check: float | None = None
    use_door_photos: bool = True
    collinear_tolerance: float = 0.02
    boundary_tolerance: float = 0.1
    shared_wall_max_gap: float = 0.4
    shared_wall_resize: float | None = None
    shared_wall_drift: float = 0.1
    shared_wall_scale: float = 0.0
    shared_wall_target: float = 0.15
    shared_wall_overlap: float = 0.8
    wall_thickness: float | str | None = None
    min_segment_points: int = 8
    door_score: float = 0.55
    door_photo_score: float = 0.25
    door_corner_score: float | None = None
    door_corner_cut: bool = True
    door_cut_margin: float = 0.01
    door_frames: Literal["all", "door"] = "all"
    door_merge_radius: float = 0.5
    door_foot_in: float | None = 0.3
    door_foot_out: float | None = 0.6
    door_foot_frames: Literal["all", "corner"] = "all"
    floor: Literal["calibrate", "capture", "depth"] = "calibrate"
    floor_max_std: float = 0.04
    estimated_floor_std: float = 0.3
    estimated_floor: Literal["storey", "rooms"] = "storey"
    estimated_floor_start: float = 0.06
    floor_trend: bool = True
    floor_rate_prior: float | None = None
    floor_start_prior: float | None = None
    floor_tilt: bool | None = None
    floor_tilt_correct: bool = True
    floor_depth_sigma: float | None = None
    sensor_depth_sigma: float = 0.02
    floor_depth_bias: float | None = None
    camera_margin: float = 0.3
    yaw_correction: Literal["photo", "room", "none"] = "room"
    register_doors: bool = True
    resplit_walls: bool | None = None
    manhattan: Literal["boundary", "lines"] | None = None
    wall_support: Literal["points", "consensus"] | None = None
    wall_vote: Literal["photos", "support"] = "support"
    ceiling_rescue: bool | None = None
    ceiling_tolerance: float = 0.05
    ceiling_pull_in: float | None = None
    ceiling_fill: Literal["off", "photos", "columns"] | None = None
    ceiling_refine: bool | None = None
    ceiling_passes: int = 2
    ceiling_refine_guard: float | None = 0.1
    ceiling_level: bool = True
    ceiling_storey: float | None = None
    ceiling_height: float | None = None
    ceiling_depth_check: bool = False
    ceiling_depth_tolerance: float = 0.07
    ceiling_quantile: float | Literal["mode"] = "mode"
    ceiling_sigma: float = 0.015
    ceiling_tilt: float = 0.005
    ceiling_photo_sigma: float | None = None
    upright: bool = True
    max_photo_side: int | None = 1024
    corner_rays: bool = True
    corner_adjust: bool | None = None
    notches: bool | None = None
    notch_min_side: float = 0.6
    notch_widen: int | None = None
    notch_max: int = 4
    notch_corners: bool = True
    notch_corner_single: bool = True
    notch_corner_gap: float = 1.0
    corner_ray_sd: float = 0.01
    corner_wall_sd: float = 0.05
    wall_photo_offset: Literal["mean", "outer"] | float = "outer"
    wall_outer_gap: float | None = None
    wall_range_power: float = 0.0
    floor_range_power: float = 0.0
    layout_type_fit: float | None = None
    layout_floor_anchor: float | None = None
    layout_ceiling_anchor: float | None = None
    layout_floor_huber_low: float | None = None
    layout_map_offset: float | None = None
    layout_edge_snap: float | None = None
    layout_edge_snap_ceiling: float | None = None

    def resolved(self, method: str, layout: str | None = None,
                 depth: str | None = None) -> PlanOptions:
        """The options with method (and layout and depth source) defaults filled in."""
        if isinstance(self.ceiling_quantile, str) and self.ceiling_quantile != "mode":
            raise ValueError("PlanOptions.ceiling_quantile: expected a number in (0, 1) or "
                             f"'mode', got {self.ceiling_quantile!r}")
        if self.door_frames not in ("all", "door"):
            raise ValueError("PlanOptions.door_frames: expected 'all' or 'door', got "
                             f"{self.door_frames!r}")
        v = self.max_photo_side
        if v is not None and not (isinstance(v, (int, np.integer)) and not isinstance(v, bool)
                                  and v >= 16):
            raise ValueError(f"PlanOptions.max_photo_side: expected pixels >= 16 or None, "
                             f"got {v!r}")
        if self.door_foot_frames not in ("all", "corner"):
            raise ValueError("PlanOptions.door_foot_frames: expected 'all' or 'corner', got "
                             f"{self.door_foot_frames!r}")
        for name in ("door_foot_in", "door_foot_out"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, (int, float)) and np.isfinite(v) and v >= 0):
                raise ValueError(f"PlanOptions.{name}: expected metres >= 0 or None, got {v!r}")
        for name in ("wall_range_power", "floor_range_power"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v >= 0):
                raise ValueError(f"PlanOptions.{name}: expected a number >= 0, got {v!r}")
        for name in (*_LAYOUT_POST, "ceiling_refine_guard", "paper_floor_check"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, (int, float)) and np.isfinite(v) and v >= 0):
                raise ValueError(f"PlanOptions.{name}: expected a number >= 0 or None, "
                                 f"got {v!r}")
        if self.estimated_floor not in ("storey", "rooms"):
            raise ValueError("PlanOptions.estimated_floor: expected 'storey' or 'rooms', got "
                             f"{self.estimated_floor!r}")
        for name in ("notch_min_side", "notch_corner_gap", "estimated_floor_start"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise ValueError(f"PlanOptions.{name}: expected metres > 0, got {v!r}")
        v = self.notch_max
        if not (isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 4):
            raise ValueError(f"PlanOptions.notch_max: expected 1 to 4 corners, got {v!r}")
        v = self.notch_widen
        if v is not None and not (isinstance(v, int) and not isinstance(v, bool) and v >= 0):
            raise ValueError("PlanOptions.notch_widen: expected a whole number of photos >= 0 "
                             f"or None, got {v!r}")
        v = self.ceiling_height
        if v is not None and not (isinstance(v, (int, float)) and not isinstance(v, bool)
                                  and np.isfinite(v) and v > 0):
            raise ValueError(f"PlanOptions.ceiling_height: expected metres > 0 or None, got {v!r}")
        for name, none_ok in (("floor_depth_sigma", True), ("floor_depth_bias", True),
                              ("sensor_depth_sigma", False),
                              ("camera_margin", False), ("wall_outer_gap", True),
                              ("shared_wall_resize", True), ("shared_wall_overlap", False),
                              ("shared_wall_scale", False)):
            v = getattr(self, name)
            if (v is not None or not none_ok) and not (
                    isinstance(v, (int, float)) and np.isfinite(v) and v >= 0):
                raise ValueError(f"PlanOptions.{name}: expected metres >= 0"
                                 f"{' or None' if none_ok else ''}, got {v!r}")
        for name in ("shared_wall_drift", "shared_wall_target"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise ValueError(f"PlanOptions.{name}: expected metres > 0, got {v!r}")
        v = self.ceiling_depth_tolerance
        if not (isinstance(v, (int, float)) and 0 < v < 1):
            raise ValueError("PlanOptions.ceiling_depth_tolerance: expected a number in (0, 1), "
                             f"got {v!r}")
        return replace(
            self,
            resplit_walls=(layout == "model") if self.resplit_walls is None
            else self.resplit_walls,
            boundary=(method == "paper") if self.boundary is None else self.boundary,
            shared_walls=(method == "floorplane") if self.shared_walls is None
            else self.shared_walls,
            shared_wall_resize=(0.03 if layout == "model" else 0.0)
            if self.shared_wall_resize is None else self.shared_wall_resize,
            manhattan=("lines" if method == "floorplane" and layout == "model" else "boundary")
            if self.manhattan is None else self.manhattan,
            wall_support=("consensus" if layout == "model" else "points")
            if self.wall_support is None else self.wall_support,
            ceiling_rescue=(layout == "model") if self.ceiling_rescue is None
            else self.ceiling_rescue,
            ceiling_refine=(layout == "model") if self.ceiling_refine is None
            else self.ceiling_refine,
            ceiling_depth_check=bool(self.ceiling_depth_check),
            ceiling_fill=("columns" if layout == "model" else "photos")
            if self.ceiling_fill is None else self.ceiling_fill,
            ceiling_photo_sigma=(0.1 if layout == "model" else 0.0)
            if self.ceiling_photo_sigma is None else self.ceiling_photo_sigma,
            floor_tilt=(layout != "model") if self.floor_tilt is None else self.floor_tilt,
            floor_start_prior=(0.03 if layout == "model" else 0.015)
            if self.floor_start_prior is None else self.floor_start_prior,
            floor_rate_prior=(0.003 if layout == "model" else 0.01)
            if self.floor_rate_prior is None else self.floor_rate_prior,
            corner_adjust=(layout == "model") if self.corner_adjust is None
            else self.corner_adjust,
            notches=(layout != "model") if self.notches is None else self.notches,
            notch_widen=(0 if layout == "model" else 1) if self.notch_widen is None
            else self.notch_widen,
            floor_depth_sigma=(self.sensor_depth_sigma if depth == "oracle"
                               else 0.2 if layout == "model" else 0.0)
            if self.floor_depth_sigma is None else float(self.floor_depth_sigma),
        )


@dataclass
class Inputs:
    """Per-photo inputs of the geometry (frame id keyed).

    Attributes:
        layouts: (H, W) uint8 contract label maps.
        depths: (H, W) float32 Z depth in metres (empty when the method needs none).
        doors: door boxes ``{"box": [u0, v0, u1, v1], "score": s}`` per frame.
        floor_y: world Y of the floor (metres), from the capture or estimated.
        floor_y_source: ``"capture"`` or ``"estimated"``.
        room_floor_y: per room, the floor's world Y used for that room's rays (metres).
        sources: which source gave layout, depth, doors.
        seconds: time spent on each source (file reading or networks).
        images: the RGB photos read for the networks (empty with oracle inputs), kept so that
            later steps need not decode them again.
        stage1_key: what produced them (:func:`stage1_key`), which :func:`make_plan` checks
            before reusing them; None for inputs made by :func:`load_inputs` directly.
        warnings: what stage 1 found wrong with the photos (:func:`check_exposure`; frames
            naming one image file).
        derived: what the geometry extracted from each label map (boundary pixels, wall-wall
            edges), kept per ``(frame id, what)`` with the map it came from, so that later
            passes and plans from the same inputs do not scan full-size maps again
            (:func:`_from_layout`).
        depth_heights: per photo with depth, the camera's height above the floor that the
            depth of its layout's floor pixels shows (metres; None: too few), where the floor
            is estimated from depth or ``PlanOptions.floor_depth_sigma`` asks for it.
        layout_support: per photo with a learned layout, how firmly the layout network's
            wall-floor map supports the fitted wall-floor line, in [0, 1] (NaN: no such
            line; :func:`griha.models.layout_post.floor_line_support`); empty for the
            capture's own layouts.
    """

    layouts: dict[str, NDArray[np.uint8]]
    depths: dict[str, NDArray[np.float32]]
    doors: dict[str, list[dict[str, Any]]]
    floor_y: float | None
    floor_y_source: str
    sources: dict[str, str]
    seconds: dict[str, float] = field(default_factory=dict)
    room_floor_y: dict[str, float] = field(default_factory=dict)
    images: dict[str, NDArray[np.uint8]] = field(default_factory=dict)
    stage1_key: Stage1Key | None = None
    warnings: list[str] = field(default_factory=list)
    derived: dict[tuple[str, str], tuple[NDArray[np.uint8], Any]] = field(
        default_factory=dict, repr=False)
    depth_heights: dict[str, float | None] = field(default_factory=dict)
    layout_support: dict[str, float] = field(default_factory=dict)


def _wall_votes(inputs: Inputs, options: PlanOptions) -> dict[str, float] | None:
    """Each photo's vote in the choice of a room's walls (``PlanOptions.wall_vote``).

    None (one each), or per photo with a learned layout its wall-floor line's support; a
    photo without such a line votes 1 (its walls come from elsewhere, the ceiling).
    """
    if options.wall_vote not in ("photos", "support"):
        raise ValueError(f"wall_vote: expected 'photos' or 'support', got {options.wall_vote!r}")
    if options.wall_vote == "photos" or not inputs.layout_support:
        return None
    return {fid: (float(v) if np.isfinite(v) else 1.0) for fid, v in inputs.layout_support.items()}


def _from_layout(inputs: Inputs, fid: str, what: str, fn: Callable[[NDArray[np.uint8]], Any]):
    """``fn(inputs.layouts[fid])``, computed once per label map (a copy is returned).

    The result is kept in ``inputs.derived`` with the map it came from and recomputed when
    ``inputs.layouts[fid]`` is another array. ``fn`` returns an array or a dict of arrays.
    """
    lab = inputs.layouts[fid]
    hit = inputs.derived.get((fid, what))
    if hit is None or hit[0] is not lab:
        hit = (lab, fn(lab))
        inputs.derived[(fid, what)] = hit
    value = hit[1]
    if isinstance(value, dict):
        return {k: np.array(v, copy=True) for k, v in value.items()}
    return np.array(value, copy=True)


class Stage1Key(NamedTuple):
    """What stage 1 read (see :func:`stage1_key`); equal keys may share its inputs."""

    method: str
    depth: str
    layout: str
    doors: str
    upright: bool
    max_photo_side: int | None
    use_door_photos: bool
    floor_from_depth: bool
    reads_depth: bool
    door_score: float
    door_photo_score: float
    door_corner_score: float | None
    layout_post: tuple
    weights: tuple


def stage1_key(method: str, depth: str, layout: str, doors: str, opts: PlanOptions,
               weights: Mapping[str, str | Path] | None = None) -> Stage1Key:
    """What stage 1 (:func:`load_inputs`, the upright turns) reads: sources, weights, options.

    Calls of :func:`make_plan` on one capture whose keys agree may share stage 1's ``inputs``
    (``opts`` as given or resolved: they are resolved here, since whether depth is read
    depends on per-layout and per-depth-source defaults).
    """
    opts = opts.resolved(method, layout, depth)
    return Stage1Key(method, depth, layout, doors, opts.upright, opts.max_photo_side,
                     opts.use_door_photos,
                     opts.floor == "depth", _checks_depth(method, opts), opts.door_score,
                     opts.door_photo_score, opts.door_corner_score,
                     tuple(getattr(opts, name) for name in _LAYOUT_POST),
                     tuple(sorted((k, str(v)) for k, v in (weights or {}).items())))


def _reusable(made: Stage1Key | None, wanted: Stage1Key) -> bool:
    """Whether stage 1's inputs made under key ``made`` serve a plan whose key is ``wanted``.

    They do when the keys are the same, or the same but for depth read that the plan does
    not need (an ablation without the depth heights of a plan that read depth for them).
    """
    return made is not None and (made == wanted or (
        made.reads_depth and made._replace(reads_depth=False) == wanted))


@dataclass
class FrameObservation:
    """One photo's boundary in the plan.

    Attributes:
        frame: the frame.
        segments: floor-plane: one robust segment per wall label (plan metres).
        points: (N, 2) all boundary points before regularisation (plan metres).
        corner: paper: the photo's corner from Algorithm 1.
        yaw_correction: floor-plane: the photo's yaw error removed (radians).
        height: floor-plane: the camera's height above the floor its rays were intersected
            with (metres).
        floor_offset: floor-plane: metres the floor was raised under this photo by the floor
            calibration against the capture's floor (all passes together with
            ``ceiling_refine``).
        ceiling_only: floor-plane: boundary points taken from the wall-ceiling boundary in
            columns that show no wall-floor boundary (``ceiling_fill``).
        ceiling_measured: floor-plane with ``ceiling_level``: the ceiling's height above the
            floor from this photo's own floor/ceiling pairs with its ``height`` and its
            derivatives for the photo's tilt, ``(T, dT/dt_1, dT/dt_2)`` (metres, metres per
            radian, see :func:`griha.geometry.ceiling.photo_ceiling_height`; None: too few
            pairs).
        corner_rays: floor-plane: (2,) unit plan directions from the camera to the vertical
            corner edges where two walls of its layout meet.
        depth_height: floor-plane with ``floor_depth_sigma``: the camera's height above the
            floor from the depth of its floor pixels (metres; None: no depth or too few floor
            pixels).
        warnings: problems with this photo.
    """

    frame: Frame
    segments: list[WallSegment] = field(default_factory=list)
    points: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)))
    corner: CornerEstimate | None = None
    yaw_correction: float = 0.0
    height: float | None = None
    floor_offset: float = 0.0
    hidden_floor: float = float("nan")
    ceiling_height: float | None = None
    ceiling_only: int = 0
    ceiling_measured: tuple[float, float, float] | None = None
    corner_rays: list[NDArray[np.float64]] = field(default_factory=list)
    depth_height: float | None = None
    warnings: list[str] = field(default_factory=list)

    @property
    def usable(self) -> bool:
        """Whether the photo contributes to its room."""
        return bool(self.segments) or self.corner is not None


@dataclass
class RoomReport:
    """Per-room outcome: polygon (plan metres, CCW) or the reason it could not be solved."""

    id: str
    polygon: NDArray[np.float64] | None
    frames: list[str]
    warnings: list[str] = field(default_factory=list)
    error: str | None = None
    segments: list[WallSegment] = field(default_factory=list)
    floor: FloorCalibration | None = None
    ceiling_height: float | None = None
    hidden_floor: float | None = None

    @property
    def solved(self) -> bool:
        """Whether the room has a polygon."""
        return self.polygon is not None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: area (m²), side lengths (m), aspect ratio, frames, warnings."""
        out: dict[str, Any] = {"id": self.id, "solved": self.solved, "frames": self.frames,
                               "warnings": list(self.warnings)}
        if self.polygon is not None:
            from griha.metrics.plan import aspect_ratio, polygon_area

            p = self.polygon
            sides = np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)
            out.update(
                area=polygon_area(p),
                sides=[float(s) for s in sides],
                aspect=aspect_ratio(p),
                polygon=[[float(x), float(y)] for x, y in p],
            )
        else:
            out["error"] = self.error
        if self.hidden_floor is not None:
            out["ceiling_height"] = self.ceiling_height
            out["hidden_floor_share"] = self.hidden_floor
        if self.floor is not None:
            def num(x: float) -> float | None:
                return float(x) if np.isfinite(x) else None

            out["floor_offset"] = self.floor.offset
            out["floor_calibration"] = {
                "applied": self.floor.applied, "std": num(self.floor.std),
                "own": num(self.floor.own), "own_std": num(self.floor.own_std),
                "walls": self.floor.walls, "sigma": num(self.floor.sigma),
            }
            if self.floor.photo_errors:  # each photo's own pose errors that were removed
                out["floor_calibration"]["photo_errors"] = {
                    fid: {"yaw_deg": float(np.degrees(e[0])),
                          "tilt_deg": [float(np.degrees(e[1])), float(np.degrees(e[2]))],
                          "shift_m": [float(e[3]), float(e[4])]}
                    for fid, e in self.floor.photo_errors.items()}
        return out


@dataclass
class PlanResult:
    """Everything :func:`make_plan` produced.

    Attributes:
        plan: the floor plan (solved rooms and their doors).
        rooms: per-room reports in capture order (solved or not).
        warnings: capture-level warnings (also those of rooms and photos).
        observations: per-frame boundary observations (for dumps).
        inputs: the per-photo inputs used (for ``--dump``).
        theta: the building's Manhattan angle, radians.
        method: ``paper`` or ``floorplane``.
        options: the resolved options.
        seconds: ``inputs_*`` (file reading / networks), ``geometry`` (stages 2-4, wall clock),
            ``geometry_cpu`` (the same, CPU time of this process), ``total``.
        doors: the placed doors.
        turns: frame id -> quarter turns counter-clockwise that made the photo upright
            (``PlanOptions.upright``); ``inputs`` and ``observations`` are of the turned
            photos.
        floor_y: the floor's world Y the rays met before the floor calibration (metres):
            the capture's ``floor_y``, or the one estimated from depth (the storey's with
            ``PlanOptions.estimated_floor="storey"``; ``inputs.floor_y`` is then the median
            of the rooms' own).
        sizes: frame id -> ``(width, height)`` pixels at which the photo was planned, for the
            photos downscaled by ``PlanOptions.max_photo_side`` (``inputs`` and
            ``observations`` are at that size; upright, as ``turns`` says).
    """

    plan: Plan
    rooms: list[RoomReport]
    warnings: list[str]
    observations: dict[str, FrameObservation]
    inputs: Inputs
    theta: float
    method: str
    options: PlanOptions
    seconds: dict[str, float]
    doors: list[DoorEstimate] = field(default_factory=list)
    turns: dict[str, int] = field(default_factory=dict)
    floor_y: float | None = None
    sizes: dict[str, tuple[int, int]] = field(default_factory=dict)

    @property
    def ms_per_room(self) -> float:
        """Geometry time (stages 2-4) per room in milliseconds."""
        return 1000.0 * self.seconds["geometry"] / max(len(self.rooms), 1)


# ----------------------------------------------------------------------------- stage 1


def needs_depth(method: str, floor_y: float | None, floor: str = "capture") -> bool:
    """Whether a method needs depth for its geometry.

    The paper's always; ours only without a known floor, or when asked to re-estimate the
    floor per room from depth (``floor="depth"``). Ours also reads depth, where it is to be
    had, to check the feet of its floor/ceiling pairs (:func:`_checks_depth`).
    """
    return method == "paper" or floor_y is None or floor == "depth"


def _checks_depth(method: str, opts: PlanOptions) -> bool:
    """Whether stage 1 reads depth for the depth checks of the floor-plane method.

    :attr:`PlanOptions.floor_depth_sigma` serves the floor calibration;
    :attr:`PlanOptions.ceiling_depth_check` the ceiling height, measured only with
    ``ceiling_rescue`` (or a ceiling fill) or ``ceiling_level`` with the floor calibration.
    """
    if method == "floorplane" and opts.floor == "calibrate" and opts.floor_depth_sigma:
        return True
    return bool(method == "floorplane" and opts.ceiling_depth_check
                and (opts.ceiling_rescue or opts.ceiling_fill not in (None, "off")
                     or (opts.ceiling_level and opts.floor == "calibrate")))


def _predictor(kind: str, path: str | Path | None = None):
    """The network wrapper for ``kind`` (depth, layout, doors), imported lazily.

    Loaded from ``path`` (None: the bundled weights).
    """
    from griha.models import ModelUnavailableError

    module_name, cls_name = {
        "depth": ("griha.models.depth_infer", "DepthPredictor"),
        "layout": ("griha.models.layout_infer", "LayoutPredictor"),
        "doors": ("griha.models.door_infer", "DoorPredictor"),
    }[kind]
    try:
        import importlib

        module = importlib.import_module(module_name)
        return getattr(module, cls_name).from_weights(None if path is None else Path(path))
    except (ImportError, AttributeError, ModelUnavailableError, FileNotFoundError) as exc:
        raise PipelineError(
            f"no {kind} model available ({exc}); use --{kind} oracle to read the capture's "
            f"own {kind} files instead"
        ) from None


def check_exposure(image: NDArray[np.uint8], *, blank: float = 6.0,
                   low: float = 40.0) -> tuple[NDArray[np.uint8] | None, float]:
    """A photo as the networks should see it, judged by its grey levels' spread.

    The spread is the 1st to 99th percentile of the pixels' mean over the channels. Below
    ``blank`` levels the photo shows nothing (a lens cap, a black frame): None, so that no
    network invents a room in it. Below ``low`` (a very dark or washed-out photo) it is
    stretched linearly so that those percentiles become 0 and 255; the networks, trained on
    ordinary exposures, otherwise see no edges. Above, it is returned as it is (every photo
    of the synthetic world: their spread is 64 levels at least).

    Args:
        image: (H, W, 3) uint8 RGB.
        blank: grey levels.
        low: grey levels.

    Returns:
        ``(image or None, spread)``.

    >>> dark = (np.arange(100, dtype=np.uint8).reshape(10, 10, 1) // 10).repeat(3, 2)
    >>> out, spread = check_exposure(dark)
    >>> round(spread, 1), int(out.min()), int(out.max())
    (9.0, 0, 255)
    >>> check_exposure(np.full((4, 4, 3), 9, np.uint8))[0] is None
    True
    """
    step = max(1, int(np.sqrt(image.shape[0] * image.shape[1] / 250_000)))  # ~250k pixels
    grey = image[::step, ::step].mean(axis=2)
    p1, p99 = (float(v) for v in np.percentile(grey, [1, 99]))
    spread = p99 - p1
    if spread < blank:
        return None, spread
    if spread < low:
        out = (image.astype(np.float32) - p1) * (255.0 / spread)
        return np.clip(np.rint(out), 0, 255).astype(np.uint8), spread
    return image, spread


def load_inputs(
    capture: Capture,
    *,
    method: Method = "floorplane",
    depth: Source = "oracle",
    layout: Source = "oracle",
    doors: Source | Literal["none"] = "oracle",
    options: PlanOptions | None = None,
    weights: Mapping[str, str | Path] | None = None,
) -> Inputs:
    """Stage 1: per-photo layout, depth (only if needed) and door boxes.

    Network calls are batched: all the photos that need a model go in one ``predict`` call.
    ``weights`` maps ``depth`` / ``layout`` / ``doors`` to weights files used instead of the
    bundled ones.

    Raises:
        PipelineError: when a model is asked for but none is available.
        CaptureError: when an oracle file is missing (the message names frame and field).
    """
    opts = options or PlanOptions()
    weights = dict(weights or {})
    if method not in METHODS:
        raise PipelineError(f"unknown method {method!r}; expected one of {list(METHODS)}")
    for name, value in (("depth", depth), ("layout", layout)):
        if value not in SOURCES:
            raise PipelineError(f"unknown {name} source {value!r}; expected one of {SOURCES}")
    if doors not in (*SOURCES, "none"):
        raise PipelineError(f"unknown doors source {doors!r}; expected model, oracle or none")
    seconds: dict[str, float] = {}
    frames = list(capture.frames)
    layout_frames = [f for f in frames if f.kind == "corner" or opts.use_door_photos
                     or method == "paper"]
    images: dict[str, NDArray[np.uint8]] = {}
    blank: set[str] = set()  # photos that show nothing (check_exposure): outputs dropped
    notes: list[str] = []

    def image_batch(fs: list[Frame]) -> list[NDArray[np.uint8]]:
        for f in fs:
            if f.id not in images:
                img = capture.load_image(f)
                seen, spread = check_exposure(img)
                if seen is None:
                    blank.add(f.id)
                    notes.append(f"{f.id}: the photo is blank (grey levels within "
                                 f"{spread:.0f}); what the networks make of it is dropped, "
                                 "skipped")
                elif seen is not img:
                    notes.append(f"{f.id}: very low contrast (grey levels within "
                                 f"{spread:.0f}); stretched before the networks")
                images[f.id] = img if seen is None else seen
        return [images[f.id] for f in fs]

    net_depths: dict[str, NDArray[np.float32]] = {}  # the depth network's, by frame id
    file_depths: dict[str, NDArray[np.float32]] = {}  # the frames' depth files, by frame id
    depth_net: list = []  # the depth network, loaded on first use

    def network_depths(fs: list[Frame]) -> dict[str, NDArray[np.float32]]:
        """The depth network's metric depth of each frame (focal length applied), by id.

        Each frame is predicted once; PipelineError where no depth network is available.
        """
        todo = [f for f in fs if f.id not in net_depths]
        if todo:
            if not depth_net:
                depth_net.append(_predictor("depth", weights.get("depth")))
            preds = depth_net[0].predict(image_batch(todo), focal=[
                f.intrinsics.fx / f.intrinsics.width for f in todo])
            net_depths.update({f.id: np.asarray(p, dtype=np.float32)
                               for f, p in zip(todo, preds, strict=True)})
        return {f.id: net_depths[f.id] for f in fs}

    def file_depth(f: Frame) -> NDArray[np.float32]:
        if f.id not in file_depths:
            file_depths[f.id] = capture.load_depth(f)
        return file_depths[f.id]

    by_file: dict[str, list[str]] = {}
    for f in frames:
        by_file.setdefault(f.image, []).append(f.id)
    for name, ids in by_file.items():
        if len(ids) > 1:  # an authoring slip: different poses of one photo
            notes.append(f"{', '.join(ids)}: frames name the same image file {name}")
    t0 = time.perf_counter()
    layouts: dict[str, NDArray[np.uint8]] = {}
    layout_support: dict[str, float] = {}
    if layout == "oracle":
        for f in layout_frames:
            if f.kind == "door" and f.layout is None:
                continue  # door photos are optional support for walls
            lab = capture.load_layout(f)
            # a thin unlabelled line where two regions meet (annotation tools) would hide
            # every boundary: closed up to 2 % of the photo's height
            layouts[f.id] = close_unknown_gaps(lab, max(2, round(0.02 * lab.shape[0])))
    else:
        predictor = _predictor("layout", weights.get("layout"))
        for name, attr in _LAYOUT_POST.items():
            if getattr(opts, name) is not None:
                setattr(predictor, attr, float(getattr(opts, name)))
        layout_depths = None
        if getattr(predictor, "depth_input", False):
            # a depth-input layout network takes the depth the back end does: the frames'
            # depth files with --depth oracle (the depth network's where a frame has none),
            # else the depth network's maps, predicted once and reused by the depth stage
            own = {f.id: file_depth(f) for f in layout_frames
                   if depth == "oracle" and f.depth is not None}
            net = network_depths([f for f in layout_frames if f.id not in own])
            layout_depths = [own[f.id] if f.id in own else net[f.id] for f in layout_frames]
        from griha.models.layout_post import floor_line_support

        args = (image_batch(layout_frames),) + (() if layout_depths is None
                                                else (layout_depths,))
        if hasattr(predictor, "predict_full"):
            full = predictor.predict_full(*args)
            labels = [p.labels for p in full]
        else:  # a predictor that gives label maps only gives no support
            full, labels = [None] * len(layout_frames), predictor.predict(*args)
        for f, p, lab in zip(layout_frames, full, labels, strict=True):
            lab = np.asarray(lab, dtype=np.uint8)
            layouts[f.id] = np.zeros_like(lab) if f.id in blank else lab  # blank: all unknown
            if p is not None and f.id not in blank:
                layout_support[f.id] = floor_line_support(p.boundary, p.layout.label_map())
    seconds["layout"] = time.perf_counter() - t0

    floor_y, floor_src = capture.floor_y, "capture"
    room_floor: dict[str, float] = {}
    depth_heights: dict[str, float | None] = {}
    depths: dict[str, NDArray[np.float32]] = {}
    t0 = time.perf_counter()
    for_floor = needs_depth(method, capture.floor_y, opts.floor)
    if for_floor or _checks_depth(method, opts):
        depth_frames = [f for f in frames if f.id in layouts]
        if depth == "oracle":
            if method == "floorplane" and (not for_floor or
                                           any(f.depth is not None for f in depth_frames)):
                # depth only measures the floor (or checks feet) here: frames without a depth
                # file (optional per frame) are left out; the paper's back-projection needs
                # every one
                depth_frames = [f for f in depth_frames if f.depth is not None]
            depths = {f.id: file_depth(f) for f in depth_frames}
        else:
            try:
                depths = network_depths(depth_frames)
            except PipelineError as exc:
                if for_floor:
                    raise
                notes.append(f"depth checks (ceiling depth check, floor heights from depth) "
                             f"skipped: {exc}")
        floor_from_depth = floor_y is None or (method == "floorplane" and opts.floor == "depth")
        if depths and (floor_from_depth or (method == "floorplane" and opts.floor_depth_sigma)):
            depth_heights = _camera_heights(capture, layouts, depths,
                                            "mode" if depth == "oracle" else "top")
        if floor_from_depth:
            room_floor = _room_floors(capture, depth_heights)
            if floor_y is None:
                floor_y, floor_src = float(np.median(list(room_floor.values()))), "estimated"
            else:
                floor_src = "capture, re-estimated per room from depth"
    seconds["depth"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    boxes: dict[str, list[dict[str, Any]]] = {}
    door_frames = [f for f in frames if f.kind == "door" or f.doors]
    if doors == "oracle":
        for f in frames:
            if f.doors is None:
                if f.kind == "door":
                    i = frames.index(f)
                    from griha.io import CaptureError

                    raise CaptureError(
                        f"{capture.root / 'capture.json'}: frames[{i}].doors: door photo "
                        f"{f.id!r} has no door boxes (needed for oracle doors; use --doors "
                        "model or none)"
                    )
                continue
            boxes[f.id] = [{"box": [float(x) for x in b], "score": 1.0} for b in f.doors]
    elif doors == "model":
        predictor = _predictor("doors", weights.get("doors"))
        door_frames = list(frames)  # any photo may show a door
        # the detector's own floor is the lowest score any photo's boxes are kept at (its
        # default, 0.25, would otherwise hide a door photo's weaker best box)
        floor = min(v for v in (opts.door_score, opts.door_photo_score, opts.door_corner_score)
                    if v is not None)
        preds = predictor.predict(image_batch(door_frames), score_threshold=floor)
        for f, dets in zip(door_frames, preds, strict=True):
            found = [
                {"box": [float(x) for x in d["box"]], "score": float(d.get("score", 1.0))}
                for d in dets if d.get("class", "door") == "door"
            ]
            if f.id in blank:
                found = []
            boxes[f.id] = select_door_boxes(found, f.kind == "door", opts)
    seconds["doors"] = time.perf_counter() - t0
    if floor_y is not None:
        room_floor = {r: room_floor.get(r, floor_y) for r in capture.rooms}
    return Inputs(layouts, depths, boxes, floor_y, floor_src,
                  {"layout": layout, "depth": depth if depths else "unused", "doors": doors},
                  seconds, room_floor, images, warnings=notes, depth_heights=depth_heights,
                  layout_support=layout_support)


def select_door_boxes(found: list[dict[str, Any]], door_photo: bool,
                      opts: PlanOptions) -> list[dict[str, Any]]:
    """The detector boxes of one photo that place doors: those scoring ``opts.door_score``.

    A corner photo's boxes need ``opts.door_corner_score`` instead where that is set. A door
    photo shows a door by the capture protocol: when none of its boxes clears
    ``door_score``, its best box is kept if it scores at least ``opts.door_photo_score``.

    Args:
        found: the photo's detections, ``{"box": [u0, v0, u1, v1], "score": s}``.
        door_photo: whether the photo is a door photo (``kind == "door"``).
        opts: the plan's options.

    Returns:
        The kept detections, in ``found``'s order.
    """
    least = (opts.door_score if door_photo or opts.door_corner_score is None
             else opts.door_corner_score)
    kept = [b for b in found if b["score"] >= least]
    if not kept and door_photo and found:
        best = max(found, key=lambda b: b["score"])
        if best["score"] >= opts.door_photo_score:
            kept = [best]
    return kept


def _camera_heights(capture: Capture, layouts, depths,
                    estimator: str = "top") -> dict[str, float | None]:
    """Per photo, the camera's height above the floor from depth (None when unknown).

    ``estimator``: :func:`~griha.geometry.projection.camera_height_from_depth`'s, ``"mode"``
    for the capture's depth files (a sensor's: unbiased under ranging noise), ``"top"`` for
    the depth network's maps (its best per-photo estimate, fifth stop's findings).
    """
    heights: dict[str, float | None] = {}
    for fid, lab in layouts.items():
        if fid not in depths:
            continue
        f = capture.frame(fid)
        v, u = np.nonzero(lab == FLOOR)
        if len(u) > 4000:  # a regular subsample is plenty for a percentile
            step = len(u) // 4000 + 1
            u, v = u[::step], v[::step]
        heights[fid] = camera_height_from_depth(np.stack([u, v], -1), depths[fid],
                                                f.intrinsics.K, f.pose.q, estimator=estimator)
    return heights


def _photo_floors(capture: Capture, heights: dict[str, float | None]) -> dict[str, float]:
    """Per photo with a height, the floor's world Y it implies: camera Y minus the height."""
    return {fid: capture.frame(fid).pose.t[1] - h for fid, h in heights.items() if h is not None}


def _room_floors(capture: Capture, heights: dict[str, float | None]) -> dict[str, float]:
    """Per room, the floor's world Y: the median over its photos of camera Y minus height.

    Rooms without any photo with floor depth get the median of the other rooms.

    Raises:
        PipelineError: when no photo at all has floor pixels with depth.
    """
    per_room: dict[str, float] = {}
    photo_floor = _photo_floors(capture, heights)
    for room in capture.rooms:
        vals = [y for fid, y in photo_floor.items() if capture.frame(fid).room == room]
        if vals:
            per_room[room] = estimate_floor_y(vals)
    if not per_room:
        raise PipelineError(
            f"{capture.root}: the floor height is unknown (floor_y) and no photo has enough "
            "floor pixels with depth to estimate it"
        )
    fallback = float(np.median(list(per_room.values())))
    return {room: per_room.get(room, fallback) for room in capture.rooms}


# ----------------------------------------------------------------------------- stage 2


def observe_frames(
    capture: Capture, inputs: Inputs, method: Method, options: PlanOptions,
    *, theta: float | None = None, floor_offsets: dict[str, float] | None = None,
    ceiling_walls: bool = False,
) -> dict[str, FrameObservation]:
    """Stage 2: each photo's wall-floor boundary in plan coordinates.

    Photos without a visible wall-floor boundary are kept with a warning and contribute
    nothing (unless their wall-ceiling boundary gives their walls, ``options.ceiling_fill``).
    ``theta`` (radians): the building's Manhattan angle when known beforehand (see
    :func:`line_manhattan_angle`); None: from the boundaries. ``floor_offsets``: metres the
    floor is raised under each photo (frame id; the floor calibration's result of a first
    pass). ``ceiling_walls``: with ``options.ceiling_rescue``, every floor point that pairs
    with a wall-ceiling point is moved to the wall the ceiling shows, not only hidden ones.
    """
    obs: dict[str, FrameObservation] = {}
    for f in capture.frames:
        if f.id not in inputs.layouts:
            continue
        if method == "paper" and f.kind != "corner":
            continue
        o = FrameObservation(frame=f)
        lab = inputs.layouts[f.id]
        if lab.shape != (f.intrinsics.height, f.intrinsics.width):
            raise PipelineError(
                f"inputs: layout map of frame {f.id} is {lab.shape[1]}x{lab.shape[0]} px, the "
                f"photo is planned at {f.intrinsics.width}x{f.intrinsics.height} (inputs made "
                "from another view of the capture: use griha.pipeline.planning_view)")
        K, t, q = f.intrinsics.K, f.pose.t, f.pose.q
        cam = np.array([t[0], -t[2]])
        if method == "floorplane":
            floor_y = inputs.room_floor_y[f.room] + (floor_offsets or {}).get(f.id, 0.0)
            o.height = float(t[1] - floor_y)
            if o.height <= 0:
                o.warnings.append(
                    f"{f.id}: camera at y = {t[1]:.2f} m is not above the floor (floor_y "
                    f"{floor_y:.2f} m in capture.json, y up): no ray of it meets the floor")
            parts = []
            for label, uv in _from_layout(inputs, f.id, "floor_pixels", lambda m:
                                          floor_boundary_pixels(m, "vertical")).items():
                xy, ok = intersect_floor(uv, K, t, q, floor_y)
                parts.append(xy[ok])
                seg = segment_from_points(f.id, label, xy[ok], cam,
                                          min_points=options.min_segment_points)
                if seg is not None:
                    o.segments.append(seg)
            o.points = np.concatenate(parts) if parts else np.zeros((0, 2))
            if options.floor_depth_sigma:
                o.depth_height = inputs.depth_heights.get(f.id)
            # the corner rays serve the walls of re-split (learned) layouts, and with true
            # layouts only a side that no photo shows the foot of (solve_rooms)
            for uv in (_from_layout(inputs, f.id, "wall_wall", wall_wall_edges).values()
                       if options.corner_rays else ()):
                d = vertical_edge_direction(uv, K, q)
                if d is not None:
                    o.corner_rays.append(d)
            if not o.segments:
                o.warnings.append(
                    f"{f.id}: no wall-floor boundary visible; photo skipped"
                    if f.kind == "corner" else
                    f"{f.id}: door photo shows no wall-floor boundary (it only places doors)"
                )
        else:
            d = inputs.depths[f.id]
            edges = floor_boundary_edges(lab, "4")
            height = None
            if edges and options.paper_floor_check is not None:
                # stage 1's measurement where it made one (a floor estimated from depth)
                height = (inputs.depth_heights[f.id] if f.id in inputs.depth_heights
                          else _camera_heights(capture, {f.id: lab}, {f.id: d},
                                               "mode" if inputs.sources.get("depth") == "oracle"
                                               else "top")[f.id])
                if height is None:
                    o.warnings.append(f"{f.id}: too few floor pixels with depth for the "
                                      "floor check (paper_floor_check); its points unchecked")
            tries = []  # (points, their edges' u) to take the corner from, in order
            if edges:
                fl = np.concatenate([e[0] for e in edges.values()])
                ed = np.concatenate([e[1] for e in edges.values()])
                if height is not None:
                    xy, ok = backproject_floor_edges(
                        fl, ed, d, K, t, q, camera_height=height,
                        height_tolerance=options.paper_floor_check)
                    tries.append((xy[ok], ed[ok, 0]))
                xy, ok = backproject_floor_edges(fl, ed, d, K, t, q)
                if height is not None and len(tries[0][0]) < 6:
                    tries = []  # furniture along all its walls: too few points left
                tries.append((xy[ok], ed[ok, 0]))
            o.points, key = tries[0] if tries else (np.zeros((0, 2)), np.zeros(0))
            if len(o.points) < 6:
                o.warnings.append(f"{f.id}: no wall-floor boundary visible; photo skipped")
            else:
                error, used = None, None
                for k, (pts, key) in enumerate(tries):
                    try:
                        o.corner = corner_from_boundary(pts, key, refine=options.refine_corners,
                                                        perpendicular=options.local)
                    except ValueError as exc:
                        error = error or exc
                        continue
                    o.points, used = pts, k
                    break
                if o.corner is None:
                    o.warnings.append(f"{f.id}: no corner found ({error}); photo skipped")
                elif height is not None and (len(tries) == 1 or used == 1):
                    o.warnings.append(
                        f"{f.id}: the floor check (paper_floor_check) left too few wall-floor "
                        "points for a corner; the corner is the unchecked points'")
        obs[f.id] = o
    own_pairs = None  # pairs of the photos' own wall-floor boundaries (before fill or rescue)
    if method == "floorplane" and options.ceiling_level and options.floor == "calibrate":
        own_pairs = _room_ceilings(obs, inputs, {fid: o.points for fid, o in obs.items()},
                                   options)
        for fid, u in own_pairs[3].items():
            o = obs[fid]
            t = o.frame.pose.t
            o.ceiling_measured = photo_ceiling_height((t[0], -t[2]), o.points, u, o.height)
    if method == "floorplane" and not options.resplit_walls and options.ceiling_fill != "off":
        _fill_labels_from_ceiling(obs, inputs, options, own_pairs)
    if method == "floorplane" and options.resplit_walls and any(o.segments for o in obs.values()):
        polys = {fid: _boundary_plan_points(o, inputs) for fid, o in obs.items()}
        if options.ceiling_rescue:
            # tolerance -1: every paired point is moved to the ceiling's wall
            ceilings = _rescue_hidden_floor(obs, polys, inputs, options,
                                            -1.0 if ceiling_walls else options.ceiling_tolerance)
            for room, height in ceilings.items():
                if height is None:
                    first = next(o for o in obs.values() if o.frame.room == room)
                    first.warnings.append(
                        f"{room}: too few photo columns show both the wall-floor and the "
                        "wall-ceiling boundary to measure the ceiling height; floor boundary "
                        "hidden by furniture is not corrected")
        if theta is None:
            theta = _runs_angle(polys, _tangent_angle(list(polys.values())), options)
        for fid, o in obs.items():
            _resplit_segments(o, polys[fid], theta, options)
            if o.segments and len(o.points) == 0:  # its walls come from the ceiling alone
                _walls_from_ceiling_only(o)
    return obs


def _boundary_plan_points(o: FrameObservation, inputs: Inputs, max_points: int = 320):
    """A photo's floor upper boundary in the plan: ``(points (N, 2), sigma (N,), camera)``.

    At most ``max_points`` points (every k-th image column): the run splitting's dynamic
    programme grows with the square of the number of points, and a column every 1/320 of the
    image is plenty for walls.

    ``sigma`` (metres) is the noise of a point across its wall: it grows with the square of
    its distance from the camera (a pixel's footprint on the floor).
    """
    f = o.frame
    K, t, q = f.intrinsics.K, f.pose.t, f.pose.q
    cam = np.array([t[0], -t[2]])
    uv = _from_layout(inputs, f.id, "floor_top", floor_upper_boundary)
    step = max(1, -(-len(uv) // max_points))  # ceil: wider photos are thinned
    uv = uv[::step]
    xy, ok = intersect_floor(uv, K, t, q, float(t[1]) - o.height)
    xy = xy[ok]
    return xy, _point_sigma(xy, cam), cam


def _point_sigma(xy: NDArray[np.float64], cam: NDArray[np.float64]) -> NDArray[np.float64]:
    """(N,) metres: a floor-boundary point's noise across its wall.

    It grows with the square of its distance from the camera (a pixel's footprint on the floor).
    """
    r = np.linalg.norm(xy - cam, axis=1)
    return 0.01 + 0.004 * r**2


def _room_ceilings(
    obs: dict[str, FrameObservation], inputs: Inputs, floor_points: dict[str, NDArray],
    options: PlanOptions,
) -> tuple[dict[str, tuple[NDArray, NDArray]], dict[str, NDArray], dict[str, float | None],
           dict[str, NDArray]]:
    """Each photo's wall-ceiling boundary and each room's ceiling height from the pairs.

    Args:
        obs: stage 2's floor-plane observations (photos without ``height`` are left out).
        inputs: the layouts (and the depth maps, for ``ceiling_depth_check``).
        floor_points: frame id -> (N, 2) the photo's floor boundary in the plan, metres.
        options: how a room's height is taken from its pairs (``ceiling_quantile``,
            ``ceiling_storey``, ``ceiling_depth_check``).

    Returns:
        ``(ceiling, unit, heights, measuring)``: frame id -> ``(uv, xy)`` of its wall-ceiling
        boundary pixels and their plan points on the plane 1 m above the camera; frame id ->
        (N,) the unit-ceiling distance paired with each floor point (NaN: unpaired; photos
        with floor points only); room -> its ceiling height above the floor (metres; None
        when too few pairs), see :mod:`griha.geometry.ceiling`; frame id -> (N,) the same
        distances where the pair measures the height (NaN also where the depth map shows
        the foot hidden, ``ceiling_depth_check``).
    """
    ceiling: dict[str, tuple[NDArray, NDArray]] = {}
    unit: dict[str, NDArray] = {}
    measuring: dict[str, NDArray] = {}
    per_room: dict[str, list[NDArray[np.float64]]] = {}
    for fid, o in obs.items():
        f = o.frame
        per_room.setdefault(f.room, [])
        if o.height is None:
            continue
        uv = _from_layout(inputs, fid, "ceiling_bottom", ceiling_lower_boundary)
        cxy, ok = intersect_unit_ceiling(uv, f.intrinsics.K, f.pose.t, f.pose.q)
        ceiling[fid] = (uv[ok], cxy[ok])
        xy = floor_points[fid]
        if len(xy) == 0:
            continue
        cam = np.array([f.pose.t[0], -f.pose.t[2]])
        with np.errstate(invalid="ignore", divide="ignore"):
            measuring[fid] = unit[fid] = pair_by_azimuth(cam, xy, cxy[ok])
        depth = inputs.depths.get(fid)
        if options.ceiling_depth_check and depth is not None:
            seen = feet_seen_in_depth(
                xy, float(f.pose.t[1]) - o.height, uv[ok], depth, f.intrinsics.K, f.pose.t,
                f.pose.q, (f.intrinsics.width, f.intrinsics.height),
                tolerance=options.ceiling_depth_tolerance)
            measuring[fid] = np.where(seen, unit[fid], np.nan)
        with np.errstate(invalid="ignore", divide="ignore"):
            per_room[f.room].append(o.height + np.linalg.norm(xy - cam, axis=1)
                                    / measuring[fid])
    q = None if options.ceiling_quantile == "mode" else float(options.ceiling_quantile)
    heights = {room: room_ceiling_height(np.concatenate(v), quantile=q) if v else None
               for room, v in per_room.items()}
    if options.ceiling_storey is not None:
        heights = storey_ceiling_heights(heights, options.ceiling_storey)
    if options.ceiling_height is not None:
        heights = dict.fromkeys(heights, float(options.ceiling_height))
    return ceiling, unit, heights, measuring


def _walls_from_ceiling_only(o: FrameObservation) -> None:
    """A photo with no wall-floor boundary whose walls came from its ceiling: say so."""
    o.warnings = [w for w in o.warnings if "no wall-floor boundary" not in w]
    o.warnings.append(f"{o.frame.id}: no wall-floor boundary visible; walls from its "
                      "wall-ceiling boundary")


def _rescue_hidden_floor(
    obs: dict[str, FrameObservation], polys: dict, inputs: Inputs, options: PlanOptions,
    tolerance: float,
) -> dict[str, float | None]:
    """Move floor points hidden by furniture out to the wall the ceiling shows (in place).

    ``polys`` are :func:`_boundary_plan_points` outputs, replaced by the corrected points.
    ``tolerance``: see :func:`~griha.geometry.ceiling.rescue_hidden_floor` (-1: every paired
    point is moved). ``options.ceiling_fill``: columns with a wall-ceiling but no wall-floor
    boundary add points from the ceiling (:func:`~griha.geometry.ceiling.fill_from_ceiling`),
    in photos that give no wall segment from their floor (``"photos"``) or in all
    (``"columns"``); ``options.ceiling_pull_in``: see there. Returns each room's ceiling
    height above its floor (metres; None when too few pairs), see
    :mod:`griha.geometry.ceiling`.
    """
    ceiling, unit, heights, _ = _room_ceilings(
        obs, inputs, {fid: p[0] for fid, p in polys.items()}, options)
    fill, pull_in = options.ceiling_fill, options.ceiling_pull_in
    for fid, (_, cxy) in ceiling.items():
        o = obs[fid]
        height = o.ceiling_height = heights[o.frame.room]
        if height is None:
            continue
        xy, _, cam = polys[fid]
        if fid in unit:
            xy, moved = rescue_hidden_floor(cam, xy, unit[fid], o.height, height,
                                            tolerance=tolerance, pull_in=pull_in)
            o.hidden_floor = float(moved.mean()) if len(moved) else 0.0
        if fill == "columns" or (fill == "photos" and not o.segments):
            # thinned like the floor points (the run splitting grows with their square)
            step = max(1, -(-len(cxy) // 320))
            xy, added = fill_from_ceiling(cam, xy, cxy[::step], height - o.height)
            o.ceiling_only = int(added.sum())
        polys[fid] = (xy, _point_sigma(xy, cam), cam)
    return heights


def _fill_labels_from_ceiling(
    obs: dict[str, FrameObservation], inputs: Inputs, options: PlanOptions,
    pairs: tuple | None = None,
) -> None:
    """Per-label segments: walls' columns without a wall-floor boundary get ceiling points.

    For layouts whose wall labels are trusted: columns of a wall that show its wall-ceiling
    but not its wall-floor boundary add points from the ceiling (in place).

    Each room's ceiling height is the mode of its photos' floor/ceiling pairs (see
    :func:`_room_ceilings`); a wall label's floor points and its ceiling-only points
    (:func:`~griha.geometry.ceiling.fill_from_ceiling`) then make its segment. With
    ``options.ceiling_fill == "photos"`` only photos without any floor segment are filled.
    ``pairs``: :func:`_room_ceilings` of the photos' ``points`` when already made.
    """
    if options.ceiling_fill == "photos" and all(o.segments for o in obs.values()
                                                if o.height is not None):
        return  # nothing to fill: skip the ceiling boundaries of every photo
    ceiling, _, heights, _ = pairs or _room_ceilings(obs, inputs,
                                                  {fid: o.points for fid, o in obs.items()},
                                                  options)
    for fid, (uv, cxy) in ceiling.items():
        o = obs[fid]
        f = o.frame
        height = heights[f.room]
        if height is None or len(cxy) == 0 or (options.ceiling_fill == "photos" and o.segments):
            continue
        lab = inputs.layouts[fid]
        cam = np.array([f.pose.t[0], -f.pose.t[2]])
        # the edge lies half a pixel above the wall pixel under it
        below = lab[np.clip((uv[:, 1] + 0.5).astype(int), 0, lab.shape[0] - 1),
                    uv[:, 0].astype(int)]
        by_label = {s.label: s for s in o.segments}
        for label in np.unique(below[below >= FIRST_WALL]):
            seg = by_label.get(int(label))
            floor_xy = seg.points if seg is not None else np.zeros((0, 2))
            xy, added = fill_from_ceiling(cam, floor_xy, cxy[below == label], height - o.height)
            if not added.any():
                continue
            new = segment_from_points(f.id, int(label), xy, cam,
                                      min_points=options.min_segment_points)
            if new is not None:
                by_label[int(label)] = new
                o.ceiling_only += int(added.sum())
        if o.ceiling_only:
            o.ceiling_height = height
            had_floor = bool(o.segments)
            o.segments = list(by_label.values())
            if not had_floor:
                _walls_from_ceiling_only(o)


def _resplit_segments(o: FrameObservation, poly, theta: float, options: PlanOptions) -> None:
    """Replace a photo's per-label segments by axis-aligned runs of its floor boundary.

    ``poly`` is :func:`_boundary_plan_points`'s output; the runs are found by
    :func:`griha.geometry.runs.split_axis_runs` (a gap that grows with distance counts as an
    occlusion). Segment labels are ``100 + run index``; photos without runs keep their
    per-label segments.
    """
    xy, _, cam = poly
    if len(xy) < options.min_segment_points:
        return
    segs = []
    for k, (axis, idx) in enumerate(_axis_runs(poly, theta, options)):
        seg = segment_from_points(o.frame.id, 100 + k, xy[idx], cam,
                                  min_points=options.min_segment_points)
        if seg is not None:
            a = theta + axis * np.pi / 2
            # the run's direction is its Manhattan axis (a learned boundary's local
            # direction is far noisier than the building's frame)
            seg.line = Line(np.median(seg.points, axis=0), np.array([np.cos(a), np.sin(a)]))
            segs.append(seg)
    if segs:
        o.segments = segs


def _axis_runs(poly, theta: float, options: PlanOptions) -> list[tuple[int, NDArray[np.int64]]]:
    """A photo's boundary (:func:`_boundary_plan_points`) split into axis runs at ``theta``.

    A gap between consecutive points that grows with their distance from the camera (20 cm +
    10 %) counts as an occlusion.
    """
    xy, sigma, cam = poly
    r = np.linalg.norm(xy - cam, axis=1)
    gap = 0.2 + 0.1 * np.maximum(r[:-1], r[1:])
    return split_axis_runs(xy, theta, sigma=sigma, max_gap=gap,
                           min_points=options.min_segment_points)


def _runs_angle(polys, theta: float, options: PlanOptions, rounds: int = 2) -> float:
    """Refine a Manhattan angle from straight lines fitted to the photos' axis runs.

    The runs are split at ``theta`` (:func:`griha.geometry.runs.split_axis_runs`, as
    :func:`_resplit_segments` does); each run's robust line, weighted by its length, gives
    the directions (:func:`griha.geometry.manhattan.dominant_direction`). A line through a
    whole run averages the boundary's pixel steps, which bias the short chords of
    :func:`_tangent_angle` towards the perpendicular of the viewing ray (with true layouts
    and poses that angle was off by up to 2.7 degrees).
    """
    for _ in range(rounds):
        angles, weights = [], []
        for fid, poly in polys.items():
            xy, _, cam = poly
            if len(xy) < options.min_segment_points:
                continue
            for _, idx in _axis_runs(poly, theta, options):
                seg = segment_from_points(fid, 0, xy[idx], cam,
                                          min_points=options.min_segment_points)
                if seg is not None:
                    angles.append(seg.line.angle)
                    weights.append(seg.length)
        if not angles:
            break
        theta = dominant_direction(angles, weights)
    return theta


def _tangent_angle(polys, window: int = 6) -> float:
    """Manhattan angle from the local directions of all photos' boundary polylines.

    Each direction is the chord over ``window`` consecutive points, weighted by its length
    over the squared noise of its points (near, well-measured stretches count most); chords
    across occlusion gaps are dropped.
    """
    angles, weights = [], []
    for xy, sigma, _ in polys:
        if len(xy) <= window:
            continue
        d = xy[window:] - xy[:-window]
        length = np.linalg.norm(d, axis=1)
        sig = np.maximum(sigma[window:], sigma[:-window])
        ok = (length > 1e-3) & (length < 0.5 + 10 * sig)
        angles.append(np.arctan2(d[ok, 1], d[ok, 0]))
        weights.append(length[ok] / sig[ok] ** 2)
    if not angles or not np.concatenate(angles).size:
        raise PipelineError("no wall-floor boundary in any photo: nothing to build a plan from")
    return dominant_direction(np.concatenate(angles), np.concatenate(weights))


# ----------------------------------------------------------------------------- stage 3


def _manhattan_angle(obs: dict[str, FrameObservation]) -> float:
    angles, weights = [], []
    for o in obs.values():
        for s in o.segments:
            angles.append(s.line.angle)
            weights.append(s.length)
        if o.corner is not None:
            for ln in o.corner.lines:
                angles.append(ln.angle)
                weights.append(1.0)
    if not angles:
        raise PipelineError("no wall-floor boundary in any photo: nothing to build a plan from")
    return dominant_direction(angles, weights)


def line_manhattan_angle(
    capture: Capture, *, min_segments: int = 20, max_width: int = 320,
    images: dict[str, NDArray[np.uint8]] | None = None,
) -> tuple[float | None, int]:
    """The building's Manhattan angle from the straight edges in all photos.

    Each photo's line segments (:func:`griha.models.layout_lines.detect_segments`) are read as
    horizontal world lines through its pose (:func:`griha.geometry.vanishing.
    horizontal_directions`); their plan angles, weighted by length, give the angle
    (:func:`griha.geometry.manhattan.dominant_direction`). Photos wider than ``max_width``
    pixels are downscaled for the detector first (segments scaled back to the photo).
    ``images``: photos already read, by frame id (:attr:`Inputs.images`); the rest are read.

    Returns:
        ``(theta, n)``: radians (None when fewer than ``min_segments`` segments were usable)
        and the number of segments used.
    """
    import cv2

    from griha.geometry.vanishing import horizontal_directions
    from griha.models.layout_lines import detect_segments

    angles, weights = [], []
    for f in capture.frames:
        image = images[f.id] if images and f.id in images else capture.load_image(f)
        scale = min(1.0, max_width / image.shape[1])
        if scale < 1.0:  # edges' directions need no more pixels; LSD's time grows with them
            image = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
        a, w = horizontal_directions(detect_segments(image) / scale, f.intrinsics.K, f.pose.q)
        angles.append(a)
        weights.append(w)
    a, w = np.concatenate(angles), np.concatenate(weights)
    if a.size < min_segments:
        return None, int(a.size)
    return dominant_direction(a, w), int(a.size)


def path_lengths(capture: Capture) -> dict[str, float]:
    """Per frame id, the length of the path (metres) from the first photo, in capture order.

    The straight lines between consecutive camera positions (3-D): a lower bound of the path
    walked, which is what pose drift grows with.
    """
    t = np.stack([f.pose.t for f in capture.frames])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(t, axis=0), axis=1))])
    return {f.id: float(v) for f, v in zip(capture.frames, s, strict=True)}


def _photo_corners(room_obs: list[FrameObservation], segs: list[WallSegment], theta: float
                   ) -> list[PhotoCorner]:
    """The convex corner each corner photo of a room shows (:func:`photo_corner`).

    From the room's segments as fitted (calibrated, yaw-corrected) and each camera's line of
    sight, turned by the same yaw correction.
    """
    out = []
    for o in room_obs:
        if o.frame.kind != "corner":
            continue
        own = [s for s in segs if s.frame == o.frame.id]
        if len(own) < 2:
            continue
        ahead = quat_to_matrix(o.frame.pose.q) @ np.array([0.0, 0.0, -1.0])  # ARCore: -Z
        fwd = rotation_2d(-o.yaw_correction) @ world_to_plan(ahead)
        c = photo_corner(own, own[0].camera, fwd, theta)
        if c is not None:
            out.append(c)
    return out


def _room_segments(
    room_obs: list[FrameObservation], theta: float, options: PlanOptions
) -> list[WallSegment]:
    """Floor-plane: a room's wall segments from all its photos, each photo's yaw corrected."""
    segs: list[WallSegment] = []
    room_yaw = 0.0
    if options.local and options.yaw_correction == "room":
        room_yaw = photo_yaw_correction([x for o in room_obs for x in o.segments], theta)
    for o in room_obs:
        s = o.segments
        if options.local and s and options.yaw_correction != "none":
            o.yaw_correction = (photo_yaw_correction(s, theta)
                                if options.yaw_correction == "photo" else room_yaw)
            s = correct_photo_yaw(s, o.yaw_correction)
        segs.extend(s)
    return segs


def _blend_depth_heights(
    capture: Capture, obs: dict[str, FrameObservation], heights: dict[str, float],
    offsets: dict[str, float], cals: dict[str, FloorCalibration], options: PlanOptions,
) -> None:
    """Each room's floor offset: the inverse-variance mean of the calibration's and the depth's.

    Per room, the depth maps measure its offset as the median over its photos of
    ``heights[fid] - depth_height`` (the floor raised by as much as the camera is lower above
    it than the depth of its floor shows), with error ``options.floor_depth_sigma`` (metres);
    these measurements are smoothed into the capture's drift trend along the path walked
    (:func:`~griha.geometry.floorcal.offset_trend`, with the calibration's priors
    ``floor_start_prior`` and ``floor_rate_prior``), which averages over the rooms. The
    calibration's offset is the mean of the room's photos' ``offsets`` (0 where it gave
    none), with its reported standard error ``s``; the room moves ``s**2 / (s**2 + t**2)``
    of the way to the trend's value there (``t`` its standard error). Every photo of the room
    is shifted by the same amount, so the calibration's trend within the room is kept.
    ``offsets`` (frame id -> metres) and ``cals`` (their ``offset``) are updated in place;
    rooms whose calibration reports no finite standard error are left alone, and so is a
    capture in which no photo's depth shows its floor.
    """
    path = path_lengths(capture)
    fids = {room: [f.id for f in capture.frames_of(room) if f.id in obs and f.id in heights]
            for room in capture.rooms}
    at = {room: float(np.mean([path[fid] for fid in ids])) for room, ids in fids.items() if ids}
    measured, measured_at = [], []
    for room, ids in fids.items():
        depth = [heights[fid] - obs[fid].depth_height for fid in ids
                 if obs[fid].depth_height is not None]
        if depth:
            measured.append(float(np.median(depth)))
            measured_at.append(at[room])
    if not measured:
        return
    theta, cov = offset_trend(measured, measured_at, options.floor_depth_sigma,
                              prior_offset=options.floor_start_prior or 0.03,
                              prior_rate=options.floor_rate_prior or 0.003,
                              bias_prior=options.floor_depth_bias or None)
    for room, ids in fids.items():
        cal = cals.get(room)
        if cal is None or not np.isfinite(cal.std) or not ids:
            continue
        x = np.array([1.0, at[room]])
        trend, var = float(theta @ x), float(x @ cov @ x)
        calibrated = [offsets[fid] for fid in ids if fid in offsets]
        own = float(np.mean(calibrated)) if calibrated else 0.0
        shift = cal.std**2 / (cal.std**2 + var) * (trend - own)
        for fid in ids:
            offsets[fid] = offsets.get(fid, 0.0) + shift
        warning = cal.warning
        if warning and abs(shift) >= 0.0005:  # it quotes the calibration's own offset
            warning += (f"; {100 * (own + shift):+.1f} cm with the depth maps' drift trend "
                        f"({100 * trend:+.1f} cm)")
        cals[room] = replace(cal, offset=cal.offset + shift, applied=True, warning=warning)


def _storey_floor(capture: Capture, inputs: Inputs) -> Inputs:
    """``inputs`` with one floor for every room: the storey's, pooled over all photos.

    The floor's world Y is the median over the photos whose depth shows their floor of
    camera Y minus that height (``inputs.depth_heights``; stage 1 raised already where no
    photo has one); see ``PlanOptions.estimated_floor``. ``inputs`` itself is not changed
    (it stays reusable with the per-room floors).
    """
    y = estimate_floor_y(list(_photo_floors(capture, inputs.depth_heights).values()))
    return replace(inputs, floor_y=y, room_floor_y={room: y for room in inputs.room_floor_y})


def _guard_refined_rooms(capture: Capture, before: list[RoomReport], after: list[RoomReport],
                         margin: float) -> list[RoomReport]:
    """``after``, with a room that lost its own cameras taken back from ``before``.

    A room's cameras (its frames' positions in the plan) must lie inside its polygon by more
    than ``margin`` metres; a room whose ``before`` polygon passes and whose ``after`` one
    does not keeps ``before``'s report, with a warning.
    """
    cams: dict[str, list[NDArray[np.float64]]] = {}
    for f in capture.frames:
        cams.setdefault(f.room, []).append(world_to_plan(f.pose.t))
    first = {r.id: r for r in before}

    def outside(report: RoomReport) -> int:
        from shapely.geometry import Polygon

        pts = np.array(cams.get(report.id, []), np.float64).reshape(-1, 2)
        return int((~points_inside(pts, Polygon(report.polygon), on_tolerance=margin)).sum())

    out = []
    for r in after:
        b = first.get(r.id)
        if (r.polygon is not None and b is not None and b.polygon is not None
                and outside(b) == 0 and (n := outside(r)) > 0):  # fmt: skip
            b.warnings.append(f"room {r.id!r}: walls from the ceiling left {n} of its own "
                              f"cameras outside it (or within {margin:g} m of a wall); kept "
                              "the walls of the first pass")
            r = b
        out.append(r)
    return out


def solve_rooms(
    capture: Capture, obs: dict[str, FrameObservation], method: Method, options: PlanOptions,
    *, calibrate_floor: bool | None = None, theta: float | None = None,
    floor_prior: float | None = None, wall_votes: dict[str, float] | None = None,
) -> tuple[list[RoomReport], float, list[str]]:
    """Stage 3: room polygons, then the global steps.

    Args:
        capture: the capture.
        obs: stage 2's observations.
        method: ``floorplane`` or ``paper``.
        options: resolved options.
        calibrate_floor: floor-plane: self-calibrate each room's floor height (see
            :mod:`griha.geometry.floorcal`). None: when ``options.floor == "calibrate"``
            (:func:`make_plan` passes False when the floor came from sensor depth).
        floor_prior: metres; the calibration's prior standard deviation of a floor offset
            (None: :func:`griha.geometry.floorcal.calibrate_floors`' own, for a capture's
            ``floor_y``; ``options.estimated_floor_std`` for a floor from model depth).
        theta: the building's Manhattan angle (radians) when known beforehand (see
            :func:`line_manhattan_angle`); None: from the observations.
        wall_votes: each photo's vote in the choice of walls (frame id -> weight; see
            ``PlanOptions.wall_vote``); None: one each.

    Returns:
        ``(reports, theta, warnings)``: per-room reports in capture order, the Manhattan angle
        (radians) and capture-level warnings.
    """
    if theta is None:
        theta = _manhattan_angle(obs)
    if calibrate_floor is None:
        calibrate_floor = options.floor == "calibrate"
    warnings: list[str] = []
    room_segs: dict[str, list[WallSegment]] = {}
    floor_cals: dict[str, FloorCalibration] = {}
    if method == "floorplane":
        for room in capture.rooms:
            room_segs[room] = _room_segments(
                [obs[f.id] for f in capture.frames_of(room) if f.id in obs], theta, options)
        if calibrate_floor:
            heights = {o.frame.id: o.height for o in obs.values() if o.height is not None}
            with_segs = {r: sg for r, sg in room_segs.items() if sg}
            ceilings = ({o.frame.id: o.ceiling_measured for o in obs.values()
                         if o.ceiling_measured is not None} if options.ceiling_level else None)
            offsets, floor_cals = calibrate_floors(
                with_segs, heights, theta, ceilings=ceilings,
                ceiling_sigma=options.ceiling_sigma, ceiling_tilt=options.ceiling_tilt,
                ceiling_photo_sigma=options.ceiling_photo_sigma or 0.0,
                path=path_lengths(capture) if options.floor_trend else None,
                max_std=options.floor_max_std, support=options.wall_support,
                frame_weights=wall_votes,
                prior_rate=options.floor_rate_prior, range_power=options.floor_range_power,
                **({"prior_tilt": 0.007, "prior_shift": 0.015} if options.floor_tilt else {}),
                **({"prior_offset": floor_prior, "prior_room": floor_prior / 2,
                    "max_offset": 2 * floor_prior} if floor_prior is not None else
                   {"prior_offset": options.floor_start_prior}),
            )
            if options.floor_depth_sigma:
                _blend_depth_heights(capture, obs, heights, offsets, floor_cals, options)
            for r, sg in with_segs.items():
                errs = floor_cals[r].photo_errors if r in floor_cals else None
                if errs and options.floor_tilt_correct:
                    sg = correct_photo_errors(sg, heights, theta, errs)
                room_segs[r] = scale_segments(sg, heights, offsets)
            for fid, d in offsets.items():
                obs[fid].floor_offset = d
    reports: list[RoomReport] = []
    for room in capture.rooms:
        room_obs = [obs[f.id] for f in capture.frames_of(room) if f.id in obs]
        rep = RoomReport(room, None, [], [w for o in room_obs for w in o.warnings])
        tried = [o for o in room_obs if np.isfinite(o.hidden_floor)]
        if tried:  # the ceiling rescue ran: its height and the share of points it moved
            rep.ceiling_height = tried[0].ceiling_height
            rep.hidden_floor = float(np.mean([o.hidden_floor for o in tried]))
        try:
            if method == "floorplane":
                segs = room_segs[room]
                rep.floor = floor_cals.get(room)
                if rep.floor is not None and rep.floor.warning:
                    rep.warnings.append(f"room {room!r}: {rep.floor.warning}")
                rays = [(np.array([o.frame.pose.t[0], -o.frame.pose.t[2]]),
                         rotation_2d(-o.yaw_correction) @ d)
                        for o in room_obs for d in o.corner_rays] if options.corner_rays else []
                fit_args = dict(fixed_directions=options.local, support=options.wall_support,
                                frame_weights=wall_votes,
                                corner_adjust=bool(options.corner_adjust),
                                ray_sd=options.corner_ray_sd, wall_sd=options.corner_wall_sd,
                                photo_offset=options.wall_photo_offset,
                                outer_gap=options.wall_outer_gap,
                                range_power=options.wall_range_power,
                                cameras=([world_to_plan(f.pose.t)
                                          for f in capture.frames_of(room, "corner")]
                                         if options.camera_margin else None),
                                camera_margin=options.camera_margin)
                try:
                    fit = fit_room_rectangle(segs, theta,
                                             fill_missing=bool(options.resplit_walls),
                                             corner_rays=rays if options.resplit_walls else [],
                                             **fit_args)
                except RoomFitError as exc:
                    if (options.resplit_walls or not options.local
                            or len(exc.missing) != 1):
                        raise
                    # True layouts: one side whose foot no photo shows (a wide photo cuts it
                    # off) is filled from the room's other evidence (the corner rays, else
                    # the boundary points' percentile) rather than losing the room, which
                    # scores 100 %; with two sides unseen the room is reported unsolved.
                    fit = fit_room_rectangle(segs, theta, fill_missing=True,
                                             corner_rays=rays, **fit_args)
                    rep.warnings.append(f"room {room!r}: {exc}; filled in")
                rep.polygon, rep.frames = ensure_ccw(fit.polygon), fit.frames
                found = (find_notches(fit.polygon, segs, theta,
                                      min_side=options.notch_min_side,
                                      widen=int(options.notch_widen or 0),
                                      max_notches=int(options.notch_max))
                         if options.notches else None)
                if found is None and options.notch_corners:
                    found = notches_from_corners(
                        fit.polygon, _photo_corners(room_obs, segs, theta), segs, theta,
                        min_side=options.notch_min_side, single=options.notch_corner_single,
                        min_gap=options.notch_corner_gap)
                if found is not None:
                    notches, rect_m = found
                    rep.polygon = ensure_ccw(notch_plan_polygon(rect_m, notches, theta))
                    for notch in notches:
                        w, d = notch.size(rect_m)
                        rep.warnings.append(
                            f"room {room!r}: its {notch.corner_name} corner (building "
                            f"axes) cut away, {w:.2f} x {d:.2f} m; "
                            + {"xy": "both inner walls seen",
                               "corners": "both its ends photographed as corners",
                               "corner": "one end photographed as a corner, the other edge "
                                         "estimated"}.get(
                                   notch.seen, "one inner wall seen, the other edge estimated"))
                rep.segments = segs
                rep.warnings.extend(f"room {room!r}: {w}" for w in fit.warnings)
            else:
                corners = [o.corner.corner for o in room_obs if o.corner is not None]
                rep.frames = [o.frame.id for o in room_obs if o.corner is not None]
                if len(corners) < 3:
                    raise RoomFitError(
                        f"only {len(corners)} corner photo(s) with a corner; 3 are needed"
                    )
                if len(corners) == 3:
                    rep.warnings.append("3 corners: completed to a rectangle")
                rep.polygon = ensure_ccw(polygon_from_corners(np.stack(corners)))
        except RoomFitError as exc:
            rep.error = str(exc)
            rep.polygon = None
            rep.warnings.append(f"room {room!r} not solved: {exc}")
        reports.append(rep)

    solved = [r for r in reports if r.polygon is not None]
    polys = [r.polygon for r in solved]
    if polys and options.global_:
        if method == "paper":
            polys = [regularise_polygon(p, theta) for p in polys]
        polys = snap_collinear(polys, theta, tolerance=options.collinear_tolerance)
    if polys and options.shared_walls:
        if options.shared_wall_resize:
            before = [abs(signed_area(p)) for p in polys]
            polys, _ = resize_at_shared_walls(
                polys, theta, side_sigma=options.shared_wall_resize,
                drift_sigma=options.shared_wall_drift, scale_sigma=options.shared_wall_scale,
                thickness=options.shared_wall_target,
                max_overlap=options.shared_wall_overlap)
            for r, a0, p in zip(solved, before, polys, strict=True):
                a1 = abs(signed_area(p))
                if abs(a1 - a0) > 0.01 * a0:
                    r.warnings.append(
                        f"room {r.id!r}: sides moved where a shared wall with a neighbour "
                        f"came out too thin or the rooms overlapped: {a0:.2f} -> {a1:.2f} m²")
        polys, _ = make_shared_walls_consistent(
            polys, theta, max_gap=options.shared_wall_max_gap, thickness=options.wall_thickness
        )
    if len(polys) >= 2 and options.boundary:
        try:
            polys, _ = align_to_boundary(polys, theta, tolerance=options.boundary_tolerance)
        except ValueError as exc:
            warnings.append(f"boundary alignment skipped: {exc}")
    for r, p in zip(solved, polys, strict=True):
        p = ensure_ccw(p)
        from shapely.geometry import Polygon as ShpPolygon

        if not ShpPolygon(p).is_valid or ShpPolygon(p).area < 1e-3:
            r.error = "regularisation produced a degenerate polygon"
            r.warnings.append(f"room {r.id!r} not solved: {r.error}")
            r.polygon = None
        else:
            r.polygon = p
    return reports, theta, warnings


# ----------------------------------------------------------------------------- stage 4


def _foot_on_wall(box, K, t, q, height: float, polygon, side: int,
                  image_size: tuple[int, int], cut_margin: float, opts: PlanOptions) -> bool:
    """Whether a door box's foot meets the floor near the wall it was placed on.

    Within ``opts.door_foot_in`` in front of it and ``opts.door_foot_out`` beyond it; True
    where neither is set or the box's bottom is cut by the image border.
    """
    if opts.door_foot_in is None and opts.door_foot_out is None:
        return True
    off = door_foot_offset(box, K, t, q, height, polygon, side, image_size=image_size,
                           cut_margin=cut_margin)
    if off is None:
        return True
    return not ((opts.door_foot_in is not None and off < -opts.door_foot_in)
                or (opts.door_foot_out is not None and off > opts.door_foot_out))


def place_doors(
    capture: Capture, inputs: Inputs, reports: list[RoomReport], method: Method,
    observations: dict[str, FrameObservation] | None = None, theta: float = 0.0,
    options: PlanOptions | None = None,
) -> list[DoorEstimate]:
    """Stage 4: doors of each solved room from its photos' door boxes.

    ``options`` (default ``PlanOptions()``) gives the door fields this stage reads:
    ``register_doors``, ``door_frames``, ``door_cut_margin``, ``door_corner_cut``, the foot
    checks ``door_foot_in`` / ``door_foot_out`` / ``door_foot_frames`` and
    ``door_merge_radius`` (the radius of :func:`griha.geometry.doors.merge_doors`).

    Floor-plane method: each photo's pose is first corrected as the room fit saw it (the
    room's yaw correction) and registered onto the room's fitted walls (see
    :func:`griha.geometry.walls.photo_offset`), so that a door photo's own pose error does not
    move its doors along the wall.

    Returns:
        Merged door estimates; ``frame`` lists the contributing frames, and each estimate's
        room is the room of its photos (the attribute ``room`` is set on each).
    """
    from griha.geometry.camera import matrix_to_quat, quat_from_yaw_pitch_roll, quat_to_matrix

    opts = options if options is not None else PlanOptions()
    by_room = {r.id: r for r in reports if r.polygon is not None}
    # the foot checks sort a detector's boxes; a capture's own boxes are doors
    checked = inputs.sources.get("doors") != "oracle"
    out: list[DoorEstimate] = []
    for room, rep in by_room.items():
        ests: list[DoorEstimate] = []
        for f in capture.frames_of(room):
            if opts.door_frames == "door" and f.kind != "door":
                continue
            K, t, q = f.intrinsics.K, f.pose.t, f.pose.q
            o = observations.get(f.id) if observations else None
            if method == "floorplane" and o is not None and inputs.doors.get(f.id):
                # the photo as the room fit saw it: its yaw error removed, then registered
                # onto the room's walls (its own translation error removed)
                if o.yaw_correction:
                    R = quat_to_matrix(quat_from_yaw_pitch_roll(-o.yaw_correction))
                    q = matrix_to_quat(R @ quat_to_matrix(q))
                own = [s for s in rep.segments if s.frame == f.id]
                if opts.register_doors and own:
                    dx, dy = photo_offset(own, rep.polygon, theta)
                    t = t + np.array([dx, 0.0, -dy])
            size = (f.intrinsics.width, f.intrinsics.height)
            margin = max(1.5, opts.door_cut_margin * size[0])
            # the camera height the foot checks meet the floor with (None: this photo's boxes
            # are not checked)
            foot_height = (o.height if method == "floorplane" and checked and o is not None
                           and (opts.door_foot_frames == "all" or f.kind == "corner") else None)
            for det in inputs.doors.get(f.id, []):
                if method == "paper":
                    height = (inputs.floor_y + 1.0) if inputs.floor_y is not None else t[1]
                    e = place_door_ratio(det["box"], K, t, q, rep.polygon, height=height,
                                         frame=f.id, image_size=size)
                else:
                    e = place_door_rays(det["box"], K, t, q, rep.polygon, frame=f.id,
                                        image_size=size, cut_margin=margin)
                if e is None:
                    rep.warnings.append(f"{f.id}: a door box could not be placed on a wall")
                elif not (opts.door_corner_cut or f.kind != "corner" or not e.truncated):
                    continue
                elif foot_height is not None and not _foot_on_wall(
                        det["box"], K, t, q, foot_height, rep.polygon, e.side, size, margin, opts):
                    rep.warnings.append(f"{f.id}: a door box whose foot is off its wall "
                                        f"{[round(float(x)) for x in det['box']]} places no door")
                else:
                    ests.append(e)
        for e in merge_doors(ests, rep.polygon, radius=opts.door_merge_radius):
            e.room = room  # type: ignore[attr-defined]
            out.append(e)
    return out


# ----------------------------------------------------------------------------- stage 5


def planning_view(capture: Capture, options: PlanOptions | None = None) -> Capture:
    """The capture as :func:`make_plan` plans it: turned upright and downscaled.

    Photos stored sideways are turned upright (``options.upright``,
    :func:`griha.io.upright.upright_capture`), photos larger than ``options.max_photo_side``
    downscaled (:func:`griha.io.scaled.scaled_capture`). Stage-1 inputs made outside
    :func:`make_plan` (true layouts, say) and passed to it must be made from this view, at
    its sizes; ``capture`` itself when nothing changes.
    """
    return _planning_views(capture, options if options is not None else PlanOptions())[1]


def _planning_views(capture: Capture, opts: PlanOptions) -> tuple[Capture, Capture]:
    """``(upright, planned)``: the capture turned upright, then also downscaled."""
    if opts.upright:
        from griha.io.upright import upright_capture

        capture = upright_capture(capture)
    return capture, scaled_capture(capture, opts.max_photo_side)


def make_plan(
    capture: Capture,
    *,
    method: Method = "floorplane",
    depth: Source = "oracle",
    layout: Source = "oracle",
    doors: Source | Literal["none"] = "oracle",
    options: PlanOptions | None = None,
    weights: Mapping[str, str | Path] | None = None,
    inputs: Inputs | None = None,
) -> PlanResult:
    """Make a floor plan from a capture.

    Args:
        capture: a capture read with :func:`griha.io.read_capture`.
        method: ``floorplane`` (ours, default) or ``paper``.
        depth: ``oracle`` (the capture's depth files) or ``model`` (the network); read only
            when the method needs it (see :func:`needs_depth`).
        layout: ``oracle`` (the capture's layout files) or ``model``.
        doors: ``oracle`` (the frames' door boxes), ``model`` (the detector) or ``none``.
        options: :class:`PlanOptions` (defaults per method).
        weights: ``depth`` / ``layout`` / ``doors`` -> a weights file for that ``model``
            input instead of the bundled one.
        inputs: stage 1's result to reuse instead of reading files and running the networks
            again (``PlanResult.inputs`` of an earlier call on the same capture, for
            ablations of the later stages). Checked: the same sources and weights, options
            that agree on what stage 1 reads (``upright``, ``use_door_photos``,
            ``floor="depth"``, ``door_score``, ``door_photo_score``), the capture's corner
            frames covered.

    Returns:
        The :class:`PlanResult`.

    Raises:
        PipelineError: no model available, unknown option, nothing to build from.
        CaptureError: an oracle file is missing.
    """
    t_start = time.perf_counter()
    opts = (options or PlanOptions()).resolved(method, layout, depth)
    upright, capture = _planning_views(capture, opts)
    turns = dict(getattr(upright, "turns", {}))
    sizes = {f.id: (f.intrinsics.width, f.intrinsics.height)
             for f, g in zip(capture.frames, upright.frames, strict=True) if f is not g}
    key = stage1_key(method, depth, layout, doors, opts, weights)
    if inputs is None:
        inputs = load_inputs(capture, method=method, depth=depth, layout=layout, doors=doors,
                             options=opts, weights=weights)
        inputs.stage1_key = key
    else:
        if not _reusable(inputs.stage1_key, key):
            raise PipelineError(
                f"inputs: made with {inputs.stage1_key}, not reusable with {key}")
        missing = sorted({f.id for f in capture.frames if f.kind == "corner"} - set(inputs.layouts))
        if missing:
            raise PipelineError(f"inputs: no layout for frame(s) {', '.join(missing[:5])}")
    if method == "floorplane" and inputs.floor_y_source == "capture" and all(
            f.pose.t[1] <= inputs.room_floor_y.get(f.room, inputs.floor_y) for f in capture.frames):
        ys = [f.pose.t[1] for f in capture.frames]
        raise PipelineError(
            f"{capture.root / 'capture.json'}: floor_y: {inputs.floor_y:.3f} m is not below any "
            f"camera (cameras at y = {min(ys):.3f} .. {max(ys):.3f} m); ARCore's y axis points "
            "up, so the floor plane lies below the cameras")
    t_geo, cpu_geo = time.perf_counter(), time.process_time()
    from threadpoolctl import threadpool_limits

    if inputs.layouts and not any(lab.any() for lab in inputs.layouts.values()):
        raise PipelineError("no photo has any layout label: nothing to build a plan from"
                            + "".join(f"; {w}" for w in inputs.warnings[:3]))
    theta0, pre_warnings = None, list(inputs.warnings)
    if opts.manhattan == "lines":
        theta0, n_lines = line_manhattan_angle(capture, images=inputs.images)
        if theta0 is None:
            pre_warnings.append(f"only {n_lines} straight edges in the photos: the Manhattan "
                                "angle comes from the wall-floor boundaries")
    # A floor estimated from the network's depth is as uncertain as its scale: calibrate it
    # with a wide prior; one from sensor depth is kept.
    from_model_depth = inputs.floor_y_source == "estimated" and depth == "model"
    calibrate = opts.floor == "calibrate" and (inputs.floor_y_source == "capture"
                                               or from_model_depth)
    prior = opts.estimated_floor_std if from_model_depth else None
    stage2_inputs = inputs
    if from_model_depth and calibrate and method == "floorplane" and (
            opts.estimated_floor == "storey"):
        stage2_inputs, opts = _storey_floor(capture, inputs), replace(
            opts, floor_start_prior=opts.estimated_floor_start)
        prior = None
    with threadpool_limits(1):  # threads cost far more than they save on a few hundred points
        obs = observe_frames(capture, stage2_inputs, method, opts, theta=theta0)
    votes = _wall_votes(stage2_inputs, opts)
    reports, theta, warnings = solve_rooms(
        capture, obs, method, opts, theta=theta0, calibrate_floor=calibrate, floor_prior=prior,
        wall_votes=votes)
    if opts.ceiling_refine and opts.ceiling_rescue and calibrate and method == "floorplane":
        # Later passes: the calibrated camera heights measure the ceiling height afresh,
        # every column that shows the wall-ceiling boundary takes its wall from it (a learned
        # wall-ceiling boundary is several times more precise than the wall-floor one), and
        # the floor calibration removes what is left.
        earlier: dict[str, float] = {}  # room -> floor offset applied by the earlier passes
        first_pass = list(reports)
        for _ in range(max(1, opts.ceiling_passes - 1)):
            for r in reports:
                if r.floor is not None and r.floor.applied:
                    earlier[r.id] = earlier.get(r.id, 0.0) + r.floor.offset
            offsets = {fid: o.floor_offset for fid, o in obs.items()}
            with threadpool_limits(1):
                obs = observe_frames(capture, stage2_inputs, method, opts, theta=theta0,
                                     floor_offsets=offsets, ceiling_walls=True)
            reports, theta, warnings = solve_rooms(
                capture, obs, method, opts, theta=theta0, calibrate_floor=True,
                floor_prior=prior, wall_votes=votes)
            for fid, o in obs.items():
                o.floor_offset += offsets.get(fid, 0.0)
        for r in reports:  # the reports give the total offset of all passes
            if r.floor is not None and r.id in earlier:
                r.floor.offset += earlier[r.id]
        if opts.ceiling_refine_guard is not None:
            reports = _guard_refined_rooms(capture, first_pass, reports,
                                           opts.ceiling_refine_guard)
    warnings = pre_warnings + warnings
    door_ests = (place_doors(capture, stage2_inputs, reports, method, obs, theta, opts)
                 if doors != "none" else [])
    geometry = time.perf_counter() - t_geo
    geometry_cpu = time.process_time() - cpu_geo
    rooms = [Room(id=r.id, polygon=r.polygon) for r in reports if r.polygon is not None]
    plan_doors = [
        Door(room=e.room, center=e.center, width=e.width,  # type: ignore[attr-defined]
             extra={"frames": e.frame.split(",")})
        for e in door_ests
    ]
    all_warnings = warnings + [w for r in reports for w in r.warnings]
    if inputs.floor_y_source == "estimated":
        how = ("one for the storey, then calibrated" if stage2_inputs is not inputs
               else "per room")
        all_warnings.insert(0, f"floor_y unknown: estimated {stage2_inputs.floor_y:.3f} m "
                               f"from depth ({how})")
    plan = Plan(rooms=rooms, doors=plan_doors,
                extra={"method": method, "manhattan_deg": float(np.degrees(theta))})
    seconds = {**{f"inputs_{k}": v for k, v in inputs.seconds.items()}, "geometry": geometry,
               "geometry_cpu": geometry_cpu, "total": time.perf_counter() - t_start}
    if turns:
        all_warnings.append(f"{len(turns)} photo(s) stored sideways or upside down were turned "
                            f"upright by their poses: {', '.join(sorted(turns))}")
    return PlanResult(plan, reports, all_warnings, obs, inputs, theta, method, opts, seconds,
                      door_ests, turns, stage2_inputs.floor_y, sizes)

import numpy as np
import pytest

from griha.geometry.boundary import (
    FLOOR,
    close_unknown_gaps,
    floor_boundary_edges,
    floor_boundary_pixels,
    wall_labels,
    wall_side_boundary_pixels,
)

# 4 x 5 label map: wall 3 on the left, wall 4 on the right, floor below, one unknown pixel
LAB = np.array(
    [
        [3, 3, 4, 4, 4],
        [3, 3, 4, 4, 4],
        [1, 1, 1, 4, 0],
        [1, 1, 1, 1, 1],
    ],
    np.uint8,
)


def test_vertical_boundary_hand_worked():
    pts = floor_boundary_pixels(LAB, "vertical")
    assert sorted(pts) == [3, 4]
    np.testing.assert_array_equal(pts[3], [[0.0, 1.5], [1.0, 1.5]])
    np.testing.assert_array_equal(pts[4], [[2.0, 1.5], [3.0, 2.5]])


def test_four_adjacency_adds_side_neighbours():
    pts = floor_boundary_pixels(LAB, "4")
    # floor (2, 2) has wall 4 on its right and above: (2.5, 2) and (2, 1.5)
    assert [2.5, 2.0] in pts[4].tolist()
    assert [2.0, 1.5] in pts[4].tolist()
    assert len(pts[4]) == 3
    centres = floor_boundary_pixels(LAB, "4", subpixel=False)
    assert [2.0, 2.0] in centres[4].tolist()


def test_edges_pair_floor_pixels_with_edges():
    floor, edge = floor_boundary_edges(LAB, "vertical")[4]
    np.testing.assert_array_equal(floor, [[2, 2], [3, 3]])
    np.testing.assert_allclose(edge - floor, [[0.0, -0.5], [0.0, -0.5]])


def test_wall_side_pixels():
    pix = wall_side_boundary_pixels(LAB, "vertical")
    np.testing.assert_array_equal(pix[3], [[0, 1], [1, 1]])
    np.testing.assert_array_equal(pix[4], [[2, 1], [3, 2]])
    assert wall_labels(LAB) == [3, 4]


def test_no_floor_no_boundary():
    assert floor_boundary_pixels(np.full((4, 4), 3, np.uint8)) == {}


def test_bad_input():
    with pytest.raises(ValueError, match="label map"):
        floor_boundary_pixels(np.zeros((2, 2, 3), np.uint8))
    with pytest.raises(ValueError, match="adjacency"):
        floor_boundary_pixels(LAB, "8")
    with pytest.raises(ValueError, match="0..255"):
        floor_boundary_pixels(np.full((2, 2), 300))


def test_close_unknown_gaps_splits_thin_bands_and_keeps_wide_unknown_areas():
    lab = np.array([[3, 3, 4, 4],
                    [0, 0, 0, 4],
                    [0, 0, 0, 0],
                    [1, 1, 0, 1],
                    [1, 1, 0, 1]], np.uint8)
    out = close_unknown_gaps(lab, 2)
    # columns 0-1: the 2-row band splits in the middle (wall above, floor below); column 3:
    # a 1-row band takes the label below (upper half of a 1-gap is empty); column 2: 4 rows
    # of unknown down the column stay, then row-wise gaps of 1 between labels are closed
    np.testing.assert_array_equal(out, [[3, 3, 4, 4],
                                        [3, 3, 4, 4],
                                        [1, 1, 1, 1],
                                        [1, 1, 1, 1],
                                        [1, 1, 1, 1]])
    assert (close_unknown_gaps(lab, 0) == lab).all()
    full = np.array([[3, 4], [1, 1]], np.uint8)
    assert (close_unknown_gaps(full, 3) == full).all()


def test_a_plan_survives_an_unlabelled_line_along_the_wall_floor_boundary(tmp_path):
    """An annotation tool's 1-2 px unlabelled line between floor and walls (oracle layouts)."""
    from griha.geometry.fixtures import square_room, write_fixture_capture
    from griha.io import read_capture, read_layout_png, write_layout_png
    from griha.metrics.plan import score_plan
    from griha.pipeline import make_plan

    root = write_fixture_capture(tmp_path / "cap", square_room(), width=160, height=120,
                                 focal=131.25)
    capture = read_capture(root)
    before = score_plan(make_plan(capture).plan, capture.ground_truth).area_mape
    for path in (root / "layout").glob("*.png"):
        lab = read_layout_png(path)
        foot = np.zeros_like(lab, bool)  # floor pixels right under a wall pixel
        foot[1:] = (lab[1:] == FLOOR) & (lab[:-1] >= 3)
        band = foot.copy()
        band[:-1] |= foot[1:]  # and the wall pixel above: the band straddles the boundary
        lab[band] = 0
        write_layout_png(path, lab)
    capture = read_capture(root)
    assert (capture.load_layout(capture.frames[0]) == 0).sum() > 100
    after = score_plan(make_plan(capture).plan, capture.ground_truth).area_mape
    assert after == pytest.approx(before, abs=0.5)

"""LSUN layout metrics on hand-made cases."""

import numpy as np
import pytest

from griha.metrics.layout import (
    boundary_pixel_error,
    lsun_corner_error,
    lsun_pixel_error,
    room_type_accuracy,
)


def test_pixel_error_identical_and_relabelled():
    lab = np.zeros((10, 10), np.uint8)
    lab[:, :5], lab[:, 5:], lab[8:] = 3, 4, 1
    assert lsun_pixel_error(lab, lab) == 0.0
    assert lsun_pixel_error(np.where(lab == 3, 9, lab), lab) == 0.0  # labels are matched


def test_pixel_error_known_shift():
    true = np.zeros((10, 10), np.uint8)
    true[:, :5], true[:, 5:] = 3, 4
    pred = np.zeros_like(true)
    pred[:, :7], pred[:, 7:] = 3, 4  # wall-wall split 2 columns too far right
    assert lsun_pixel_error(pred, true) == pytest.approx(20 / 100)


def test_pixel_error_ignores_unknown_and_checks_shape():
    true = np.array([[0, 3, 3, 4]])
    assert lsun_pixel_error(np.array([[4, 3, 3, 4]]), true) == 0.0
    with pytest.raises(ValueError, match="shape"):
        lsun_pixel_error(np.zeros((2, 2)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="known"):
        lsun_pixel_error(np.zeros((2, 2)), np.zeros((2, 2)))


def test_corner_error_hand_worked():
    true = [[0.0, 0.0], [30.0, 40.0]]
    assert lsun_corner_error(true, true, (300, 400)) == 0.0
    # Order does not matter; a shift of (3, 4) px = 5 px on both corners; diagonal 500 px.
    pred = [[33.0, 44.0], [3.0, 4.0]]
    assert lsun_corner_error(pred, true, (300, 400)) == pytest.approx((10 / 500) / 2)
    # One extra keypoint costs 1/3, the error divides by the larger count.
    assert lsun_corner_error(true + [[100.0, 100.0]], true, (300, 400)) == pytest.approx(1 / 9)
    assert lsun_corner_error([], [], (3, 4)) == 0.0


def test_boundary_error_and_room_type_accuracy():
    t = np.zeros((3, 4, 5))
    t[1, 2, :] = 1.0
    p = t.copy()
    p[1, 2, 0] = 0.2  # one missed boundary pixel
    p[0, 0, 0] = 0.7  # one false boundary pixel
    assert boundary_pixel_error(t, t) == 0.0
    assert boundary_pixel_error(p, t) == pytest.approx(2 / 60)
    assert room_type_accuracy([5, 4, 1], [5, 5, -1]) == 0.5


def test_boundary_row_error_is_zero_for_identical_maps_and_counts_a_known_shift():
    from griha.metrics.layout import boundary_row_error

    lab = np.full((20, 10), 3, np.uint8)
    lab[:4] = 2  # ceiling rows 0-3
    lab[12:] = 1  # floor from row 12
    same = boundary_row_error(lab, lab)
    assert same == {"columns": 10, "mean_abs_px": 0.0, "median_px": 0.0, "below_share": 0.0,
                    "above_share": 0.0}
    pred = lab.copy()
    pred[12:15, :4] = 3  # furniture: the floor seen from row 15 in 4 of 10 columns
    pred[4:7, :] = 2  # the ceiling boundary 3 rows low everywhere
    floor = boundary_row_error(pred, lab, "floor")
    assert floor == {"columns": 10, "mean_abs_px": 1.2, "median_px": 0.0, "below_share": 0.4,
                     "above_share": 0.0}  # 6 of 10 columns right: the median is unmoved
    ceiling = boundary_row_error(pred, lab, "ceiling")
    assert ceiling["mean_abs_px"] == 3.0 and ceiling["below_share"] == 1.0
    assert ceiling["median_px"] == 3.0  # the ceiling's lower boundary 3 rows lower
    pred[12:13, :] = 3  # the floor one row lower in all columns, 3 more in 4 of them
    assert boundary_row_error(pred, lab, "floor")["median_px"] == 1.0
    with pytest.raises(ValueError, match="region"):
        boundary_row_error(pred, lab, "wall")

"""``ColorScale.levels``: a level per triangle, the inverted ones past the table, none without a measure."""

from __future__ import annotations

import numpy as np

from shapeinterp.app.colors import ColorScale
from shapeinterp.core import Distortion


def _distortion(det):
    det = np.asarray(det, dtype=np.float64)
    ones = np.ones_like(det)
    return Distortion(0 * ones, ones, det, det <= 0)


def test_levels_of_a_frame_without_a_measure_are_none_and_its_colors_plain():
    scale = ColorScale("area_ratio", extent=1.0)
    assert scale.levels(None, 8) is None
    plain = scale.colors(None, 3, 8)
    assert plain.shape == (3, 3) and (plain == plain[0]).all()


def test_levels_span_the_table_and_mark_inverted_triangles():
    scale = ColorScale("area_ratio", extent=1.0)  # 0.5x .. 2x
    levels = scale.levels(_distortion([0.5, 1.0, 2.0, -0.35]), 9)
    assert levels.dtype == np.int64
    assert levels.tolist() == [0, 4, 8, 9]

"""The numpy triangle rasteriser (app/raster/) on tiny analytic cases."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.app.raster import (
    Boundary,
    CanvasFill,
    fill_engine,
    fill_faces,
    premultiplied,
    rasterize,
    render_texture,
    sample_bilinear,
)
from shapeinterp.core.errors import ArrayError
from tests.conftest import skip_or_fail

SQUARE = np.array([[1.0, 1.0], [4.0, 1.0], [4.0, 3.0], [1.0, 3.0]])
HALVES = np.array([[0, 1, 2], [0, 2, 3]])


def centres_inside(x0, x1, y0, y1, width, height):
    """Pixels whose centres satisfy x0 <= cx < x1 and y0 <= cy < y1 (the top-left rule for a rectangle)."""
    cx, cy = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    return (cx >= x0) & (cx < x1) & (cy >= y0) & (cy < y1)


def cover_counts(P, F, width, height):
    """How many triangles cover each pixel, each triangle rasterised on its own."""
    counts = np.zeros((height, width), dtype=int)
    for f in range(len(F)):
        counts += rasterize(P, F[f:f + 1], width, height).face_image() >= 0
    return counts


def jittered_grid(nx, ny, box, jitter, seed=0):
    """A grid triangulation of ``box`` (x0, y0, x1, y1) with its inner vertices moved randomly."""
    x0, y0, x1, y1 = box
    x, y = np.meshgrid(np.linspace(x0, x1, nx), np.linspace(y0, y1, ny))
    V = np.column_stack([x.ravel(), y.ravel()])
    inner = (x.ravel() > x0) & (x.ravel() < x1) & (y.ravel() > y0) & (y.ravel() < y1)
    step = min((x1 - x0) / (nx - 1), (y1 - y0) / (ny - 1))
    V[inner] += np.random.default_rng(seed).uniform(-jitter, jitter, (inner.sum(), 2)) * step
    idx = np.arange(nx * ny).reshape(ny, nx)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    return V, np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


# ----------------------------------------------------------------------------- coverage


def test_a_unit_square_split_in_two_covers_exactly_its_pixels():
    faces = rasterize(SQUARE, HALVES, 6, 5).face_image()
    assert np.array_equal(faces >= 0, centres_inside(1, 4, 1, 3, 6, 5))
    assert set(np.unique(faces[faces >= 0])) == {0, 1}
    assert np.array_equal(cover_counts(SQUARE, HALVES, 6, 5), (faces >= 0).astype(int))


def test_pixel_centres_on_edges_follow_the_top_left_rule():
    # edges through pixel centres: the left and top ones are in, the right and bottom ones out
    square = np.array([[0.5, 0.5], [2.5, 0.5], [2.5, 2.5], [0.5, 2.5]])
    covered = rasterize(square, HALVES, 4, 4).face_image() >= 0
    assert np.array_equal(covered, centres_inside(0.5, 2.5, 0.5, 2.5, 4, 4))
    assert covered[:2, :2].all() and covered.sum() == 4


def test_a_pixel_is_covered_by_its_centre_only():
    around = np.array([[2.4, 1.4], [2.6, 1.4], [2.5, 1.6]])  # a tiny triangle around the centre of pixel (2, 1)
    beside = around + [0.3, 0.0]  # inside the same pixel, but off its centre
    assert np.argwhere(rasterize(around, [[0, 1, 2]], 5, 4).face_image() >= 0).tolist() == [[1, 2]]
    assert not (rasterize(beside, [[0, 1, 2]], 5, 4).face_image() >= 0).any()


def test_there_is_no_half_pixel_offset():
    # the box [10.2, 20.7] x [5.3, 9.6] covers the pixel centres inside it, wherever they fall
    box = np.array([[10.2, 5.3], [20.7, 5.3], [20.7, 9.6], [10.2, 9.6]])
    covered = rasterize(box, HALVES, 32, 16).face_image() >= 0
    rows, cols = np.nonzero(covered)
    assert (cols.min(), cols.max(), rows.min(), rows.max()) == (10, 20, 5, 9)  # centres 10.5 .. 20.5, 5.5 .. 9.5


@pytest.mark.parametrize("seed", range(4))
def test_neighbouring_triangles_leave_no_gap_and_no_overlap(seed):
    box = (0.37, 0.71, 23.3, 17.9)
    V, F = jittered_grid(7, 6, box, 0.35, seed)
    counts = cover_counts(V, F, 26, 20)
    assert counts.max() == 1
    assert np.array_equal(counts == 1, centres_inside(box[0], box[2], box[1], box[3], 26, 20))
    together = rasterize(V, F, 26, 20).face_image() >= 0
    assert np.array_equal(together, counts == 1)


def test_shared_vertices_and_edges_through_pixel_centres_are_covered_once():
    # a fan of 8 triangles around a vertex on a pixel centre, with spokes through pixel centres
    centre = np.array([[8.5, 8.5]])
    angles = np.arange(8) * np.pi / 4
    rim = centre + 6 * np.column_stack([np.cos(angles), np.sin(angles)]) * np.where(np.arange(8) % 2, np.sqrt(2), 1)[:, None]
    V = np.vstack([centre, rim])
    F = np.array([[0, 1 + k, 1 + (k + 1) % 8] for k in range(8)])
    counts = cover_counts(V, F, 17, 17)
    assert counts.max() == 1
    assert counts[8, 8] == 1  # the shared vertex's pixel, once
    diagonal = [(k, k) for k in range(3, 14)]  # centres on two spokes, inside the fan
    assert all(counts[j, i] == 1 for i, j in diagonal)


def test_an_inverted_triangle_covers_what_its_mirror_image_does():
    tri = np.array([[1.2, 0.7], [7.9, 2.3], [3.1, 6.6]])
    ccw = rasterize(tri, [[0, 1, 2]], 10, 8).face_image()
    cw = rasterize(tri, [[0, 2, 1]], 10, 8).face_image()
    assert (ccw >= 0).sum() > 10
    assert np.array_equal(ccw, cw)


def test_degenerate_and_broken_triangles_cover_nothing():
    V = np.array([[0.5, 0.5], [4.5, 4.5], [2.5, 2.5], [8.0, 1.0], [np.nan, 1.0], [5.0, np.inf]])
    F = np.array([[0, 1, 2],  # collinear through pixel centres
                  [3, 3, 1],  # a repeated corner
                  [0, 3, 4],  # a NaN corner
                  [0, 3, 5]])  # an infinite corner
    raster = rasterize(V, F, 10, 10)
    assert len(raster.index) == 0 and not (raster.face_image() >= 0).any()


def test_triangles_beyond_the_picture_are_clipped():
    tri = np.array([[-7.3, -2.1], [14.6, 3.3], [2.2, 13.8]])
    inside = rasterize(tri, [[0, 1, 2]], 8, 6).face_image()
    big = rasterize(tri + [20, 20], [[0, 1, 2]], 48, 46).face_image()
    assert np.array_equal(inside >= 0, big[20:26, 20:28] >= 0)
    assert not (rasterize(tri + [100, 0], [[0, 1, 2]], 8, 6).face_image() >= 0).any()
    huge = np.array([[-1e12, -1e12], [1e12, -1e12], [0.0, 1e12]])
    assert (rasterize(huge, [[0, 1, 2]], 8, 6).face_image() >= 0).all()


def test_where_triangles_overlap_the_later_one_in_drawing_order_wins():
    V = np.vstack([SQUARE, SQUARE + [1, 0]])
    F = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    faces = rasterize(V, F, 7, 5).face_image()
    assert set(faces[1:3, 2:4].ravel()) <= {2, 3}  # the second square on top
    faces = rasterize(V, F, 7, 5, order=[2, 3, 0, 1]).face_image()
    assert set(faces[1:3, 2:4].ravel()) <= {0, 1}
    assert faces[1, 4] in (2, 3)  # the part of the second square not under the first


def test_supersampling_measures_the_area():
    box = np.array([[1.25, 0.5], [3.75, 0.5], [3.75, 2.0], [1.25, 2.0]])
    cover = rasterize(box, HALVES, 5, 3, samples=4).coverage()
    assert cover.sum() == pytest.approx(2.5 * 1.5)
    assert cover[1, 2] == 1.0 and cover[1, 0] == 0.0 and cover[0, 2] == 0.5 and cover[1, 1] == cover[1, 3] == 0.75


# ----------------------------------------------------------------------------- barycentric and interpolation


def test_barycentric_coordinates_reproduce_the_sample_positions():
    V, F = jittered_grid(4, 4, (0.3, 0.2, 11.7, 9.6), 0.3)
    raster = rasterize(V, F, 12, 10)
    w = raster.barycentric()
    assert np.allclose(w.sum(axis=1), 1) and (w > -1e-9).all() and (w < 1 + 1e-9).all()
    corners = V[F[raster.face]]
    assert np.allclose((w[:, :, None] * corners).sum(axis=1), raster.sample_xy())


def test_interpolated_values_are_linear_in_each_triangle():
    V, F = jittered_grid(5, 4, (0.3, 0.2, 15.7, 9.6), 0.3)
    values = np.column_stack([2 * V[:, 0] - V[:, 1] + 3, V[:, 1] ** 2])
    raster = rasterize(V, F, 16, 10)
    got = raster.interpolate(values, dtype=np.float64)
    xy = raster.sample_xy()
    assert np.allclose(got[:, 0], 2 * xy[:, 0] - xy[:, 1] + 3)  # exact for an affine function
    w = raster.barycentric()
    assert np.allclose(got[:, 1], (w * values[F[raster.face], 1]).sum(axis=1))
    # the same with overlapping triangles (per-sample path instead of per-span)
    V2, F2 = np.vstack([V, V + 0.5]), np.vstack([F, F + len(V)])
    raster = rasterize(V2, F2, 17, 11)
    values2 = np.vstack([values, values])
    w = raster.barycentric()
    assert np.allclose(raster.interpolate(values2, dtype=np.float64)[:, 1],
                       (w * values2[F2[raster.face], 1]).sum(axis=1))


# ----------------------------------------------------------------------------- anti-aliased outline


def disc(n=48, radius=9.3, centre=(12.2, 11.7)):
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    V = np.vstack([centre, np.asarray(centre) + radius * np.column_stack([np.cos(angles), np.sin(angles)])])
    F = np.array([[0, 1 + k, 1 + (k + 1) % n] for k in range(n)])
    return V, F


def test_the_outline_fringe_approximates_the_true_coverage():
    V, F = disc()
    alpha = fill_faces(rasterize(V, F, 25, 24), np.full((len(F), 4), 255, np.uint8), Boundary.of(F))[..., 3] / 255
    exact = rasterize(V, F, 25, 24, samples=16).coverage()
    edge = (exact > 0) & (exact < 1)
    assert edge.sum() > 40
    assert np.abs(alpha - exact)[edge].mean() < 0.06
    assert np.abs(alpha - exact).max() < 0.3
    hard = fill_faces(rasterize(V, F, 25, 24), np.full((len(F), 4), 255, np.uint8))[..., 3] / 255
    assert np.abs(hard - exact)[edge].mean() > 2 * np.abs(alpha - exact)[edge].mean()


def test_an_outline_lying_over_another_part_leaves_no_seam():
    # two squares, the second half over the first: its left edge crosses the first square's inside
    V = np.vstack([SQUARE * 3, SQUARE * 3 + [4.3, 0.4]])
    F = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    alpha = fill_faces(rasterize(V, F, 22, 12), np.full((4, 4), 255, np.uint8), Boundary.of(F))[..., 3]
    inner = rasterize(V, F, 22, 12).face_image() >= 0
    strictly_inside = inner & np.roll(inner, 1, 0) & np.roll(inner, -1, 0) & np.roll(inner, 1, 1) & np.roll(inner, -1, 1)
    assert (alpha[strictly_inside] == 255).all()


def test_boundary_edges_know_their_face_and_inside():
    b = Boundary.of(HALVES)
    assert sorted(map(sorted, b.edges.tolist())) == [[0, 1], [0, 3], [1, 2], [2, 3]]
    for (p, q), f, c in zip(b.edges, b.face, b.third):
        assert {p, q, c} == set(HALVES[f])


# ----------------------------------------------------------------------------- textures


def test_bilinear_sampling_follows_the_obj_convention():
    tex = np.zeros((2, 3, 4), np.float32)
    tex[0, 0] = 1.0  # the top-left texel
    tex[1, 2, 0] = 0.5  # the bottom-right texel, red only
    uv = np.array([[0.5 / 3, 1 - 0.5 / 2], [2.5 / 3, 0.5 / 2], [0.0, 1.0], [1 / 3, 1 - 0.5 / 2]])
    got = sample_bilinear(tex, uv)
    assert np.allclose(got[0], 1.0) and np.allclose(got[1], [0.5, 0, 0, 0]) and np.allclose(got[2], 1.0)
    assert np.allclose(got[3], 0.5)  # halfway between the first two texels of the top row


def test_textured_triangles_reproduce_the_texture_at_its_own_size():
    rng = np.random.default_rng(1)
    tex = rng.integers(0, 256, (20, 30, 4), dtype=np.uint8)
    tex[..., 3] = 255
    V, F = jittered_grid(6, 5, (0.0, 0.0, 30.0, 20.0), 0.3)
    uv = np.column_stack([V[:, 0] / 30, 1 - V[:, 1] / 20])
    out = render_texture(V, F, uv, tex, (30, 20), antialias=False)
    assert np.abs(out.astype(int) - tex).max() <= 1


def test_texture_edges_are_smooth_and_the_background_transparent():
    V, F = disc()
    uv = np.column_stack([(V[:, 0] - 2) / 21, 1 - (V[:, 1] - 1) / 21])
    tex = np.full((8, 8, 4), 200, np.uint8)
    tex[..., 3] = 255
    out = render_texture(V, F, uv, tex, (25, 24))
    exact = rasterize(V, F, 25, 24, samples=16).coverage()
    assert (out[exact == 0, 3] == 0).all()
    assert ((out[..., 3] > 0) & (out[..., 3] < 255)).sum() > 30
    assert np.abs(out[..., 3] / 255 - exact).mean() < 0.02
    covered = out[..., 3] > 0
    assert (out[covered, :3] == 200).all()  # straight alpha: the color stays, only alpha fades


def test_premultiplied_colors():
    got = premultiplied(np.array([[255, 128, 0, 128]], np.uint8))
    assert np.allclose(got, [[128 / 255, 128 / 255 * 128 / 255, 0, 128 / 255]])


# ----------------------------------------------------------------------------- the app's canvas fill


@pytest.fixture(params=["numba", "numpy"])
def engine(request):
    """Each engine of CanvasFill: the compiled loop (app/fastfill.py) and the numpy passes."""
    if request.param == "numba" and fill_engine() != "numba":
        skip_or_fail("numba is not installed (the fast extra)")
    return request.param


def test_the_canvas_fill_paints_each_frame_without_leftovers(engine):
    fill = CanvasFill(12, 9, antialias=False, engine=engine)
    colors = np.array([[1, 0, 0, 1], [0, 0, 1, 1]], np.float32)
    fill.paint_faces(SQUARE, HALVES, colors)
    pixels = fill.buffer.reshape(9, 12, 4)
    assert np.array_equal(pixels[..., 3] > 0, centres_inside(1, 4, 1, 3, 12, 9))
    fill.paint_faces(SQUARE + [6, 4], HALVES, colors)
    assert np.array_equal(pixels[..., 3] > 0, centres_inside(7, 10, 5, 7, 12, 9))


@pytest.mark.parametrize("antialias", [False, True])
def test_a_canvas_fill_repainted_equals_a_fresh_one(antialias, engine):
    """One fill painting frame after frame (its buffers reused) gives what a new fill paints, bit for bit."""
    V, F = jittered_grid(12, 8, (3, 2, 57, 31), 0.3)
    colors = np.random.default_rng(1).uniform(0.2, 1, (len(F), 4)).astype(np.float32)
    reused = CanvasFill(64, 40, antialias=antialias, engine=engine)
    for k, (shift, turn) in enumerate([((0, 0), 0.0), ((2.3, 1.7), 0.2), ((-1.1, 3.2), -0.3), ((0.4, 0.2), 0.1)]):
        c, s = np.cos(turn), np.sin(turn)
        P = (V - [30, 16]) @ np.array([[c, -s], [s, c]]).T * 0.9 + [30, 18] + shift
        reused.paint_faces(P, F, colors)
        fresh = CanvasFill(64, 40, antialias=antialias, engine=engine)
        fresh.paint_faces(P, F, colors)
        assert np.array_equal(reused.buffer, fresh.buffer), f"frame {k}"


def test_the_canvas_fill_downscaled_covers_the_same_area(engine):
    fill = CanvasFill(24, 18, downscale=2, antialias=False, engine=engine)
    fill.paint_faces(SQUARE * 2, HALVES, np.ones((2, 4), np.float32))
    assert np.array_equal(fill.buffer.reshape(9, 12, 4)[..., 3] > 0, centres_inside(1, 4, 1, 3, 12, 9))


def test_the_canvas_fill_samples_a_texture(engine):
    tex = np.zeros((2, 2, 4), np.uint8)
    tex[..., 3] = 255
    tex[0, 0, 0] = 255  # top-left red
    tex[1, 1, 2] = 255  # bottom-right blue
    fill = CanvasFill(8, 8, antialias=False, engine=engine)
    fill.set_texture(tex)
    square = np.array([[0.0, 0.0], [8.0, 0.0], [8.0, 8.0], [0.0, 8.0]])
    uv = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], float)
    for mode in ("nearest", "bilinear"):
        fill.paint_texture(square, HALVES, uv, mode)
        pixels = fill.buffer.reshape(8, 8, 4)
        assert np.allclose(pixels[0, 0], [1, 0, 0, 1]) and np.allclose(pixels[7, 7], [0, 0, 1, 1])


# ----------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("args, words", [
    ((np.zeros((3, 3)), [[0, 1, 2]], 4, 4), "shape (n, 2)"),
    ((np.zeros((3, 2)), [[0, 1, 3]], 4, 4), "outside 0..2"),
    ((np.zeros((3, 2)), [[0, 1, 2]], 0, 4), "width must be an integer >= 1; got 0"),
    ((np.zeros((3, 2)), [[0, 1, 2]], 4, 4, 0), "samples must be an integer >= 1; got 0"),
])
def test_bad_input_is_refused_clearly(args, words):
    with pytest.raises(ArrayError, match=words.replace("(", r"\(").replace(")", r"\)")):
        rasterize(*args)


def test_a_bad_texture_or_uv_is_refused_clearly():
    with pytest.raises(ArrayError, match="uint8 RGBA"):
        render_texture(SQUARE, HALVES, np.zeros((4, 2)), np.zeros((4, 4, 3), np.uint8), (8, 8))
    with pytest.raises(ArrayError, match="uv must have shape"):
        render_texture(SQUARE, [[0, 1, 2]], np.zeros((3, 2)), np.zeros((4, 4, 4), np.uint8), (8, 8))
    with pytest.raises(ArrayError, match="uv row 1 is not finite"):
        render_texture(SQUARE, HALVES, [[0, 0], [np.nan, 0], [0, 0], [0, 0]], np.zeros((4, 4, 4), np.uint8), (8, 8))


def test_a_mesh_of_only_degenerate_triangles_has_no_fringe():
    V = np.array([[0.5, 0.5], [4.5, 4.5], [2.5, 2.5]])
    out = fill_faces(rasterize(V, [[0, 1, 2]], 6, 6), [[255, 255, 255, 255]], Boundary.of([[0, 1, 2]]))
    assert out[..., 3].max() <= 128  # at most the outside fringe of the zero-area sliver

"""The compiled canvas fill (app/fastfill.py) paints the pixels the numpy passes of app/raster/ paint."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
import sys
import warnings

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
import pytest

from shapeinterp.app import raster
from shapeinterp.app.raster import engines
from shapeinterp.app.raster import CanvasFill, TexturePainter, fill_engine
from shapeinterp.core.errors import ArrayError
from shapeinterp.core.optional import MissingDependencyError
from tests.conftest import skip_or_fail
from tests.test_raster import HALVES, SQUARE, jittered_grid


@pytest.fixture(autouse=True)
def _numba():
    if fill_engine() != "numba":
        skip_or_fail("numba is not installed (the fast extra)")


def folded_strip(n=40):
    """A strip of triangles bent a full turn and more, so that it lies over itself (later triangles win)."""
    V, F = jittered_grid(n, 4, (0.0, 0.0, 1.0, 0.08), 0.0)
    angle = V[:, 0] * 2.4 * np.pi
    radius = 20 + 80 * V[:, 1] / 0.08 + 6 * V[:, 0]
    return np.column_stack([60 + radius * np.cos(angle), 55 + radius * np.sin(angle)]), F


def soup(count=300, seed=3):
    """Random overlapping triangles of all sizes and orientations, some reaching beyond a 120 x 110 canvas."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform(-20, 140, (count, 1, 2))
    P = (centres + rng.normal(0, 1, (count, 3, 2)) * rng.uniform(0.3, 25, (count, 1, 1))).reshape(-1, 2)
    return P, np.arange(3 * count).reshape(-1, 3)


def on_centres():
    """A grid whose vertices and edges lie exactly on pixel centres and rows (the top-left rule decides)."""
    V, F = jittered_grid(9, 7, (10.5, 20.5, 90.5, 80.5), 0.0)
    return V, F


def with_bad_corners():
    """The soup with a non-finite corner and triangles of zero area (both skipped)."""
    P, F = soup(60, seed=4)
    P[5] = np.nan
    P[7] = np.inf
    P[F[10, 1]] = P[F[10, 0]]  # a degenerate edge
    P[F[11, 2]] = (P[F[11, 0]] + P[F[11, 1]]) / 2  # collinear corners
    return P, F


def overflowing_slope():
    """An edge whose slope overflows (x spans 1e300 over 1e-10 in y), crossed by a pixel row at its end: 0 * inf
    is NaN there, which must clip like any other crossing, not become an index."""
    P = np.array([[0.0, 10.5], [1e300, 10.5 + 1e-10], [0.0, 30.0], [20.0, 20.0], [60.0, 25.0], [30.0, 70.0]])
    return P, np.array([[0, 1, 2], [3, 4, 5]])


CASES = {"folded strip": folded_strip, "triangle soup": soup, "edges on pixel centres": on_centres,
         "non-finite and zero-area triangles": with_bad_corners, "an overflowing slope": overflowing_slope}


def painted(engine, P, F, colors, size=(120, 110), downscale=1):
    fill = CanvasFill(*size, downscale=downscale, engine=engine)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # (numpy's overflow and invalid-value warnings among them)
        fill.paint_faces(P, F, colors)
    return fill.buffer.copy()


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("downscale", [1, 2])
def test_flat_colors_are_the_numpy_passes_bit_for_bit(case, downscale):
    P, F = CASES[case]()
    colors = np.random.default_rng(0).uniform(0.1, 1, (len(F), 4)).astype(np.float32)  # a color per face
    fast, slow = (painted(engine, P, F, colors, downscale=downscale) for engine in ("numba", "numpy"))
    assert (fast.reshape(-1, 4)[:, 3] > 0).sum() > 100  # the case covers something
    assert np.array_equal(fast, slow)


def test_the_texture_is_the_numpy_passes_up_to_rounding_at_texel_edges():
    """The same coverage; the texel under a pixel centre differs only where u or v lands within rounding of a
    texel's edge (the numpy passes interpolate in float32, the compiled loop in float64)."""
    V, F = jittered_grid(30, 20, (0.0, 0.0, 1.0, 1.0), 0.3, seed=2)
    P = V @ np.array([[90.0, 25.0], [-20.0, 80.0]]) + [20, 10]
    rng = np.random.default_rng(5)
    texture = rng.integers(0, 256, (37, 53, 4), dtype=np.uint8)
    texture[..., 3] = rng.integers(1, 256, (37, 53))
    buffers = []
    for engine in ("numba", "numpy"):
        fill = CanvasFill(140, 120, engine=engine)
        fill.set_texture(texture)
        fill.paint_texture(P, F, V)
        buffers.append(fill.buffer.reshape(-1, 4))
    fast, slow = buffers
    covered = slow[:, 3] > 0
    assert np.array_equal(fast[:, 3] > 0, covered) and covered.sum() > 5000
    differ = (fast != slow).any(axis=1)
    assert differ.sum() <= 0.002 * covered.sum()


def test_a_texture_shown_texel_for_pixel_is_copied_exactly():
    """A 16 x 12 texture on a 16 x 12 pixel rectangle: each pixel centre is a texel centre."""
    texture = np.random.default_rng(6).integers(1, 256, (12, 16, 4), dtype=np.uint8)
    fill = CanvasFill(20, 15, engine="numba")
    fill.set_texture(texture)
    rect = np.array([[2.0, 1.0], [18.0, 1.0], [18.0, 13.0], [2.0, 13.0]])
    fill.paint_texture(rect, HALVES, np.array([[0, 1], [1, 1], [1, 0], [0, 0]], float))
    shown = fill.buffer.reshape(15, 20, 4)[1:13, 2:18]
    assert np.array_equal(shown, texture.astype(np.float32) * np.float32(1 / 255))


def test_switching_between_flat_colors_and_the_bilinear_texture_leaves_nothing_behind():
    """The compiled loop (flat colors) and the numpy passes (bilinear texture) clear each other's pixels."""
    texture = np.full((4, 4, 4), 255, np.uint8)
    uv = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], float)
    fill = CanvasFill(12, 9, engine="numba")
    fill.set_texture(texture)
    fill.paint_faces(SQUARE, HALVES, np.ones((2, 4), np.float32))
    fill.paint_texture(SQUARE + [6, 4], HALVES, uv, "bilinear")
    fill.paint_faces(SQUARE + [3, 5], HALVES, np.ones((2, 4), np.float32))
    fresh = CanvasFill(12, 9, engine="numpy")
    fresh.paint_faces(SQUARE + [3, 5], HALVES, np.ones((2, 4), np.float32))
    assert np.array_equal(fill.buffer, fresh.buffer)


def test_face_colors_of_the_wrong_shape_are_refused_not_read_past():
    fill = CanvasFill(12, 9, engine="numba")
    with pytest.raises(ArrayError, match=r"face colors must have shape \(2, 4\)"):
        fill.paint_faces(SQUARE, HALVES, np.ones((1, 4), np.float32))


def test_engines_are_checked_and_numba_asked_for_without_it_says_how_to_install_it(monkeypatch):
    with pytest.raises(ArrayError, match="engine must be one of auto, numba, numpy"):
        CanvasFill(8, 8, engine="gpu")
    assert CanvasFill(8, 8, engine="numpy").engine == "numpy"
    assert CanvasFill(8, 8).engine == "numba"
    monkeypatch.setitem(sys.modules, "numba", None)  # as if it were not installed
    assert CanvasFill(8, 8).engine == "numpy"
    with pytest.raises(MissingDependencyError, match=r"pip install 'shapeinterp\[fast\]'"):
        CanvasFill(8, 8, engine="numba")


def test_warming_up_compiles_what_the_canvas_fill_then_calls():
    """The app's warm-up thread leaves nothing to compile for the first rasterised frame (a fresh process)."""
    code = """if True:
        import numpy as np
        from shapeinterp.app import fastfill
        from shapeinterp.app.raster import CanvasFill, TexturePainter, warm_fill
        kernels = (fastfill._paint_triangles, fastfill._clear_rows, fastfill._shade_bilinear)
        assert not any(k.signatures for k in kernels)
        warm_fill()
        warmed = [len(k.signatures) for k in kernels]
        fill = CanvasFill(16, 16)
        fill.set_texture(np.zeros((3, 5, 4), np.uint8))
        P, F, uv = np.array([[1.0, 1.0], [9.0, 2.0], [3.0, 12.0]]), np.array([[0, 1, 2]]), np.zeros((3, 2))
        fill.paint_faces(P, F, np.ones((1, 4), np.float32))
        fill.paint_texture(P, F.astype(np.int32), uv)
        document_texture = np.zeros((3, 5, 4), np.uint8)
        document_texture.setflags(write=False)  # as a document's texture is: numba compiles it apart
        fill.set_texture(document_texture)
        fill.paint_texture(P, F, uv)
        TexturePainter(F, uv, np.zeros((3, 5, 4), np.uint8)).render(P, (16, 16))
        print(warmed, [len(k.signatures) for k in kernels])
    """
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    # the fill's kernel for flat colours, writable and read-only textures; each other kernel once: all by the warm-up
    assert out.stdout.split() == ["[2,", "1,", "1]"] * 2


def _import_fails(monkeypatch):
    import shapeinterp.app
    monkeypatch.setitem(sys.modules, "shapeinterp.app.fastfill", None)  # importing it now raises ImportError
    monkeypatch.delattr(shapeinterp.app, "fastfill", raising=False)  # (not found as the package's attribute)


def _compile_fails(monkeypatch):
    from shapeinterp.app import fastfill

    def fail():
        raise RuntimeError("LLVM ERROR: cannot compile here")

    monkeypatch.setattr(fastfill, "warm", fail)


@pytest.mark.parametrize("breaks", [_import_fails, _compile_fails])
def test_numba_installed_but_broken_falls_back_to_numpy_and_says_so(breaks, monkeypatch, caplog):
    """numba present but failing to import (built for another numpy) or to compile: the fill paints with numpy,
    logged once, and Pose mode's drag budget is numpy's."""
    from shapeinterp.app.posing import drag_budget
    breaks(monkeypatch)
    engines.compiled_fill.cache_clear()
    try:
        with caplog.at_level("WARNING", logger="shapeinterp.app.raster"):
            raster.warm_fill()  # the app's warm-up thread does not fail
            assert fill_engine() == "numpy" and fill_engine(load=False) == "numba"
            for engine in ("auto", "numba"):
                fill = CanvasFill(12, 9, engine=engine)
                assert fill.engine == "numpy"
                fill.paint_faces(SQUARE, HALVES, np.ones((2, 4), np.float32))
                assert (fill.buffer.reshape(9, 12, 4)[..., 3] > 0).sum() == 6
            assert drag_budget(10_000) == drag_budget(10_000, "numpy")
        assert caplog.text.count("numba is installed but does not work here") == 1
    finally:
        engines.compiled_fill.cache_clear()


@pytest.mark.slow  # compiles in a fresh process / 300 hypothesis cases
def test_the_kernels_work_where_numba_has_nowhere_to_cache_them():
    """A read-only install and no writable home: numba refuses cache=True there; compiled in each process."""
    code = """if True:
        import numpy as np
        from numba.core import caching
        caching.CacheImpl._locator_classes = []  # as when no folder can be written: "no locator available"
        from shapeinterp.app.raster import CanvasFill
        fill = CanvasFill(12, 9)
        fill.paint_faces(np.array([[1.0, 1.0], [4.0, 1.0], [4.0, 3.0], [1.0, 3.0]]), np.array([[0, 1, 2], [0, 2, 3]]),
                         np.ones((2, 4), np.float32))
        print(fill.engine, int((fill.buffer.reshape(9, 12, 4)[..., 3] > 0).sum()))
    """
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["numba", "6"]


@pytest.mark.slow  # compiles in a fresh process
def test_the_compiled_kernels_are_cached_in_the_user_cache_directory_not_the_package(tmp_path):
    import shapeinterp.app.fastfill as module

    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    package_cache = Path(module.__file__).parent / "__pycache__"
    before = set(package_cache.glob("fastfill.*")) if package_cache.is_dir() else set()
    out = subprocess.run([sys.executable, "-c", "from shapeinterp.app import fastfill; fastfill.warm()"],
                         capture_output=True, text=True, timeout=120, env=env)
    assert out.returncode == 0, out.stderr
    cached = list((tmp_path / "shapeinterp" / "numba").rglob("fastfill.*.nbi"))
    assert cached, "no kernel cached in the user cache directory"
    after = set(package_cache.glob("fastfill.*")) if package_cache.is_dir() else set()
    assert after == before, f"numba wrote into the package: {sorted(after - before)}"


coordinate = st.one_of(
    st.floats(-40, 60),  # on and around a 16 x 12 canvas
    st.integers(-3, 20).map(lambda k: k + 0.5),  # on pixel centres
    st.floats(-1e150, 1e150),  # the largest coordinates a mesh may have (core.mesh.MAX_COORDINATE)
    st.sampled_from([0.5 + 1e-12, -1e-300, 1e-300, 5e-324]),
)


@pytest.mark.slow  # compiles in a fresh process / 300 hypothesis cases
@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coordinate, coordinate), min_size=3, max_size=18).filter(lambda c: len(c) % 3 == 0))
def test_any_finite_corners_paint_as_the_numpy_passes_do(corners):
    """Whatever the corners (huge, tiny, on centres, overflowing slopes), the compiled loop writes only inside
    the buffer and exactly the numpy passes' pixels."""
    P = np.array(corners, dtype=np.float64)
    F = np.arange(len(P)).reshape(-1, 3)
    colors = np.linspace(0.1, 1.0, 4 * len(F), dtype=np.float32).reshape(-1, 4)
    fast, slow = (painted(engine, P, F, colors, size=(16, 12)) for engine in ("numba", "numpy"))
    assert np.array_equal(fast, slow)


@pytest.mark.parametrize("engine", ["numba", "numpy"])
def test_the_same_faces_with_fewer_points_are_checked_again(engine):
    """The face check is kept per faces array and point count: fewer points than an index names is refused
    (the compiled loop would read past the points' end)."""
    V, F = jittered_grid(4, 3, (1.0, 1.0, 10.0, 7.0), 0.0)
    fill = CanvasFill(12, 9, engine=engine)
    fill.paint_faces(V, F, np.ones((len(F), 4), np.float32))
    with pytest.raises(ArrayError, match="outside"):
        fill.paint_faces(V[:5], F, np.ones((len(F), 4), np.float32))


def test_texture_maps_that_overflow_paint_texels_of_the_image_in_both_engines():
    """Finite but huge texture coordinates overflow the affine maps (inf, NaN): every pixel still shows one of
    the image's texels (it read garbage past the texture, or raised in the numpy passes)."""
    texture = np.arange(4 * 5 * 4, dtype=np.uint8).reshape(4, 5, 4) * 3 + 1
    texels = {tuple(t) for t in texture.reshape(-1, 4).astype(np.float32) * np.float32(1 / 255)}
    P = np.array([[1.0, 1.0], [15.0, 1.0], [1.0, 15.0]])
    uv = np.array([[0.0, 0.0], [1.7e308, 0.0], [-1.7e308, 1.0]])
    coverage = []
    for engine in ("numba", "numpy"):
        fill = CanvasFill(16, 16, engine=engine)
        fill.set_texture(texture)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # the overflow itself, in the maps
            fill.paint_texture(P, [[0, 1, 2]], uv)
        pixels = fill.buffer.reshape(-1, 4)
        covered = pixels[:, 3] > 0
        assert covered.sum() > 50 and all(tuple(p) in texels for p in pixels[covered]), engine
        coverage.append(covered)
    assert np.array_equal(*coverage)


def test_a_paint_that_fails_leaves_no_stale_pixels_behind():
    """The numpy passes' scratch image is reset when shading raises (it kept ranks that later paints took
    as their own pixels)."""
    texture = np.full((4, 4, 4), 255, np.uint8)
    fill = CanvasFill(12, 9, engine="numpy")
    fill.set_texture(texture)
    with pytest.raises(ArrayError, match="uv must have shape"):
        fill.paint_texture(SQUARE, HALVES, np.zeros((3, 2)))
    twice = np.array([[0, 1, 2], [0, 1, 2]])
    fill.paint_faces(SQUARE, twice, np.ones((2, 4), np.float32))
    fresh = CanvasFill(12, 9, engine="numpy")
    fresh.paint_faces(SQUARE, twice, np.ones((2, 4), np.float32))
    assert np.array_equal(fill.buffer, fresh.buffer)


def test_the_kernels_refuse_arrays_that_do_not_fit_each_other():
    from shapeinterp.app import fastfill
    S, F = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]), np.array([[0, 1, 2]])
    pixels, lo, hi = np.zeros((16, 4), np.float32), np.full(4, 4, np.int64), np.zeros(4, np.int64)
    colors = np.ones((1, 4), np.float32)
    fastfill.paint(S, F, 4, 4, pixels, lo, hi, colors=colors)
    assert (pixels[:, 3] > 0).sum() == 6  # the centres with x + y < 4
    bad = [dict(width=3000, height=3000), dict(F=np.array([[0, 1, 3]])), dict(colors=np.ones((2, 4), np.float32)),
           dict(lo=np.full(4, 4, np.int32)), dict(hi=np.full(4, 9, np.int64)), dict(pixels=np.zeros((16, 4)))]
    for change in bad:
        args = dict(S=S, F=F, width=4, height=4, pixels=pixels, lo=lo, hi=hi, colors=colors)
        args.update(change)
        with pytest.raises(ValueError, match="do not fit"):
            fastfill.paint(**args)
    with pytest.raises(ValueError, match="do not fit"):
        fastfill.clear(pixels, lo, np.full(4, 5, np.int64))
    fastfill.clear(pixels, lo, hi)
    assert not pixels.any()


@pytest.mark.parametrize("samples", [1, 2])
def test_textured_pictures_colored_by_the_compiled_lookup_are_numpys_to_a_level(samples):
    """render --texture's pixels: the same coverage and fringe, colors within one level of numpy's float32
    passes, in a few pixels in a thousand."""
    V, F = jittered_grid(30, 20, (0.0, 0.0, 1.0, 1.0), 0.3, seed=7)
    P = V @ np.array([[90.0, 25.0], [-20.0, 80.0]]) + [20, 10]
    rng = np.random.default_rng(8)
    texture = rng.integers(0, 256, (37, 53, 4), dtype=np.uint8)
    texture[..., 3] = rng.integers(0, 256, (37, 53))  # transparent texels too
    fast, slow = (TexturePainter(F, V, texture, engine=engine).render(P, (140, 120), samples=samples).astype(int)
                  for engine in ("numba", "numpy"))
    covered = slow[..., 3] > 0
    assert covered.sum() > 5000
    assert np.abs(fast - slow).max() <= 1 and (fast != slow).any(axis=2).sum() <= 0.005 * covered.sum()


def test_the_compiled_lookup_is_the_texture_at_texel_centres():
    """A texture shown texel for pixel (each pixel centre on a texel centre) comes back exactly, straight alpha."""
    texture = np.random.default_rng(9).integers(1, 256, (12, 16, 4), dtype=np.uint8)
    texture[..., 3] = 255
    rect = np.array([[2.0, 1.0], [18.0, 1.0], [18.0, 13.0], [2.0, 13.0]])
    uv = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], float)
    painter = TexturePainter(HALVES, uv, texture, antialias=False, engine="numba")
    assert painter.engine == "numba"
    picture = painter.render(rect, (20, 15))
    assert np.array_equal(picture[1:13, 2:18], texture)

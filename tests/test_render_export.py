"""Rendering (app.render), all-or-nothing output (app.atomic) and exports (app.export)."""

from __future__ import annotations

import json

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

from shapeinterp.app.atomic import OutputError, atomic_dir, atomic_file
from shapeinterp.app.export import ExportCancelled, ExportJob, ExportOptionError, export_animation, format_for_path, frame_times
from shapeinterp.app.loading import load_input
from shapeinterp.app.render import (
    INVERTED_COLOR,
    ColorScale,
    FrameRenderer,
    Panel,
    bounds_of,
)
from shapeinterp.core import AnchorError, ARAPInterpolator, read_mesh, read_pose
from shapeinterp.core import objwrite as core_obj_writer
from shapeinterp.core.geometry import boundary_edges

SMALL = (160, 120)


@pytest.fixture(scope="module")
def seed(seed_dir):
    """The report's seed data (mirrored pose, one inverted end triangle)."""
    return load_input(seed_dir / "man.obj", seed_dir / "keyframe.txt")


def job_for(loaded, out, **options):
    options.setdefault("frames", 6)
    options.setdefault("size", SMALL)
    return ExportJob(mesh=loaded.mesh, Q=loaded.pose.positions, out=out, **options)


def listing(directory):
    return sorted(p.name for p in directory.iterdir())


# ----------------------------------------------------------------------------- render


def test_boundary_edges_and_bounds():
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    edges = {tuple(e) for e in boundary_edges(faces).tolist()}
    assert edges == {(0, 1), (1, 2), (2, 3), (0, 3)}
    box = bounds_of([np.array([[0.0, 1.0], [2.0, -1.0]]), np.array([[-3.0, 0.0]])])
    assert box.tolist() == [-3.0, -1.0, 2.0, 1.0]


def test_color_scale_maps_measures_and_marks_inverted(man):
    arap = ARAPInterpolator(man.mesh.vertices, man.pose.positions, man.mesh.faces)
    d = arap.distortion(arap.at(0.5), 0.5)
    for color in ("plain", "deviation", "conformal", "area_ratio"):
        colors = ColorScale(color, 1.0).colors(d, man.mesh.n_faces)
        assert colors.shape == (man.mesh.n_faces, 3) and colors.dtype == np.uint8
    flipped = type(d)(d.deviation, d.conformal, -d.area_ratio, np.ones_like(d.inverted))
    assert (ColorScale("area_ratio", 1.0).colors(flipped, man.mesh.n_faces) == INVERTED_COLOR).all()
    assert ColorScale("deviation", 2.0, clipped=True).ticks()[-1][1] == ">=2"


def test_renderer_draws_y_up_with_labels(man):
    P, F = man.mesh.vertices, man.mesh.faces
    renderer = FrameRenderer(F, bounds_of([P]), (200, 200), panels=2)
    image = renderer.render([Panel(P, "linear"), Panel(P, "ARAP")], t=0.5)
    assert image.size == (400, 200) and image.mode == "RGB"
    pixels = np.asarray(image).astype(int)
    header = pixels[:12]
    for half in (header[:, :200], header[:, 200:]):
        assert (half.sum(axis=2) < 200).any(), "a dark label in each panel's header"
    # y up: the head (top of the mesh, largest y) is drawn near the top of the picture.
    mesh_rows = np.flatnonzero((np.abs(pixels[20:, :200] - 255).sum(axis=2) > 30).any(axis=1)) + 20
    head = P[np.argmax(P[:, 1])]
    feet = P[np.argmin(P[:, 1])]
    assert head[1] > feet[1] and mesh_rows.min() < 60 and mesh_rows.max() > 150


def test_inverted_end_triangle_is_drawn_in_its_color(seed):
    P, F, Q = seed.mesh.vertices, seed.mesh.faces, seed.pose.positions
    arap = ARAPInterpolator(P, Q, F)
    X = arap.at(1.0)
    d = arap.distortion(X, 1.0)
    assert d.inverted.sum() == 1
    renderer = FrameRenderer(F, bounds_of([X]), (800, 800), scale=ColorScale("deviation", 0.3), supersample=1)
    pixels = np.asarray(renderer.render([Panel(X, "ARAP", d)], t=1.0))
    body = pixels[: 800 - renderer._legend_h]
    assert (body == INVERTED_COLOR).all(axis=2).any()


# ----------------------------------------------------------------------------- images


def test_gif_has_every_frame(man, tmp_path):
    out = export_animation(job_for(man, tmp_path / "a.gif", format="gif", color="deviation", onion=True))
    with Image.open(out) as image:
        assert image.n_frames == 6 and image.size == SMALL
    assert listing(tmp_path) == ["a.gif"]


def test_mp4_has_every_frame(man, tmp_path):
    out = export_animation(job_for(man, tmp_path / "a.mp4", format="mp4", size=(161, 121), fps=10))
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 6
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    reader.close()
    assert tuple(meta["size"]) == (162, 122)  # padded to even for yuv420p
    assert listing(tmp_path) == ["a.mp4"]


def test_png_dir_and_side_by_side(man, tmp_path):
    calls = []
    out = export_animation(
        job_for(man, tmp_path / "frames", format="png", side_by_side=True, color="area_ratio"),
        progress=lambda done, total: calls.append((done, total)),
    )
    assert listing(out) == [f"frame_{i:04d}.png" for i in range(6)]
    with Image.open(out / "frame_0003.png") as image:
        assert image.size == (2 * SMALL[0], SMALL[1])
    assert calls[-1] == (6, 6) and len(calls) == 6


def test_format_for_path(tmp_path):
    assert format_for_path(tmp_path / "x.GIF") == "gif"
    assert format_for_path(tmp_path / "x.mp4") == "mp4"
    assert format_for_path(tmp_path / "frames") == "png"
    assert format_for_path(tmp_path) == "png"
    with pytest.raises(ExportOptionError):
        format_for_path(tmp_path / "x.avi")


# ----------------------------------------------------------------------------- frame files


@pytest.mark.parametrize("method", ["arap", "linear"])
def test_obj_frames_round_trip(man, tmp_path, method):
    out = export_animation(job_for(man, tmp_path / "objs", format="obj", method=method))
    names = listing(out)
    assert names == [f"frame_{i:04d}.obj" for i in range(6)]
    first, last = read_mesh(out / names[0]), read_mesh(out / names[-1])
    np.testing.assert_array_equal(first.faces, man.mesh.faces)
    np.testing.assert_allclose(first.vertices, man.mesh.vertices, atol=1e-9)
    np.testing.assert_allclose(last.vertices, man.pose.positions, atol=1e-9)


def test_txt_frames_round_trip(man, tmp_path):
    out = export_animation(job_for(man, tmp_path / "txts", format="txt", anchor="centroid", weights="area"))
    names = listing(out)
    assert len(names) == 6
    first = read_pose(out / names[0], man.mesh, mirror="never")
    last = read_pose(out / names[-1], man.mesh, mirror="never")
    np.testing.assert_allclose(first, man.mesh.vertices, atol=1e-9)
    np.testing.assert_allclose(last, man.pose.positions, atol=1e-9)
    middle = ARAPInterpolator(man.mesh.vertices, man.pose.positions, man.mesh.faces, "centroid", "area").at(0.4)
    np.testing.assert_array_equal(read_pose(out / names[2], man.mesh, mirror="never"), middle)


def test_json_round_trip(man, tmp_path):
    out = export_animation(job_for(man, tmp_path / "all.json", format="json", frames=5))
    doc = json.loads(out.read_text())
    assert doc["faces"] == man.mesh.faces.tolist()
    assert [f["t"] for f in doc["frames"]] == frame_times(5).tolist() == [0, 0.25, 0.5, 0.75, 1]
    np.testing.assert_allclose(doc["frames"][0]["vertices"], man.mesh.vertices, atol=1e-9)
    np.testing.assert_allclose(doc["frames"][-1]["vertices"], man.pose.positions, atol=1e-9)
    # A directory as out, existing or not, means out/frames.json.
    (tmp_path / "d").mkdir()
    assert export_animation(job_for(man, tmp_path / "d", format="json")) == tmp_path / "d" / "frames.json"
    assert export_animation(job_for(man, tmp_path / "new", format="json")) == tmp_path / "new" / "frames.json"
    assert listing(tmp_path / "new") == ["frames.json"]


# ----------------------------------------------------------------------------- nothing partial


ALL = [("gif", "a.gif"), ("mp4", "a.mp4"), ("png", "pngs"), ("obj", "objs"), ("txt", "txts"), ("json", "a.json"),
       ("json", "jsondir")]


@pytest.mark.parametrize("fmt,name", ALL + [("apng", "a.apng"), ("webm", "a.webm")])  # the transparent ones too
def test_cancel_leaves_nothing(man, tmp_path, fmt, name):
    polls = []

    def cancelled():
        polls.append(1)
        return len(polls) > 4

    with pytest.raises(ExportCancelled):
        export_animation(job_for(man, tmp_path / name, format=fmt, frames=10), cancelled=cancelled)
    assert listing(tmp_path) == []


@pytest.mark.parametrize("fmt,name", ALL)
@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt])
def test_failure_midway_leaves_nothing(man, tmp_path, fmt, name, error):
    def progress(done, total):
        if done == 3:
            raise error("disk on fire")

    with pytest.raises(error):
        export_animation(job_for(man, tmp_path / name, format=fmt, frames=8), progress=progress)
    assert listing(tmp_path) == []


def test_failing_writer_keeps_the_old_file(man, tmp_path, monkeypatch):
    target = tmp_path / "a.gif"
    target.write_bytes(b"old")

    def broken_save(self, *args, **kwargs):
        raise OSError("no space left on device")

    monkeypatch.setattr(Image.Image, "save", broken_save)
    with pytest.raises(OSError, match="no space"):
        export_animation(job_for(man, target, format="gif"))
    assert listing(tmp_path) == ["a.gif"] and target.read_bytes() == b"old"


def test_failing_frame_writer_keeps_the_old_dir(man, tmp_path, monkeypatch):
    out = tmp_path / "objs"
    out.mkdir()
    (out / "frame_0000.obj").write_text("old")
    calls = []
    real = core_obj_writer.write_text

    def flaky(path, text):
        calls.append(path)
        if len(calls) == 3:
            raise OSError("disk full")
        return real(path, text)

    monkeypatch.setattr(core_obj_writer, "write_text", flaky)
    with pytest.raises(OSError, match="disk full"):
        export_animation(job_for(man, out, format="obj"))
    assert listing(tmp_path) == ["objs"] and listing(out) == ["frame_0000.obj"]
    assert (out / "frame_0000.obj").read_text() == "old"


def test_existing_frame_dir_is_replaced_whole(man, tmp_path):
    out = tmp_path / "pngs"
    out.mkdir()
    (out / "frame_0099.png").write_bytes(b"stale")
    export_animation(job_for(man, out, format="png", frames=3))
    assert listing(out) == ["frame_0000.png", "frame_0001.png", "frame_0002.png"]
    assert listing(tmp_path) == ["pngs"]


def test_dir_with_other_files_is_refused_before_work(man, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    progress = []
    with pytest.raises(OutputError, match="other files"):
        export_animation(job_for(man, out, format="png"), progress=lambda d, t: progress.append(d))
    assert progress == [] and listing(out) == ["notes.txt"]


def test_atomic_helpers_clean_up(tmp_path):
    with pytest.raises(ValueError):
        with atomic_file(tmp_path / "x.bin") as tmp:
            tmp.write_bytes(b"partial")
            raise ValueError
    with pytest.raises(ValueError):
        with atomic_dir(tmp_path / "d") as tmp:
            (tmp / "frame_0000.txt").write_text("partial")
            raise ValueError
    assert listing(tmp_path) == []
    with atomic_file(tmp_path / "x.bin") as tmp:
        tmp.write_bytes(b"done")
    assert (tmp_path / "x.bin").read_bytes() == b"done" and listing(tmp_path) == ["x.bin"]
    with pytest.raises(OutputError, match="does not exist"):
        with atomic_file(tmp_path / "missing" / "x.bin"):
            pass


@pytest.mark.parametrize(
    "option,value",
    [("format", "bmp"), ("frames", 1), ("frames", 2.5), ("size", (10, 10)),
     ("size", "800x800"), ("fps", 0), ("color", "rainbow"), ("method", "cubic"), ("weights", "cotan")],
)
def test_bad_job_options(man, tmp_path, option, value):
    job = job_for(man, tmp_path / "a.gif", **{option: value})
    with pytest.raises(ExportOptionError) as info:
        export_animation(job)
    assert info.value.option == option
    assert listing(tmp_path) == []


@pytest.mark.parametrize("anchor", [99999, "middle", 1.0])
def test_bad_anchor_is_refused_by_the_core_before_anything_is_written(man, tmp_path, anchor):
    with pytest.raises(AnchorError, match="anchor"):
        export_animation(job_for(man, tmp_path / "a.gif", anchor=anchor))
    assert listing(tmp_path) == []


def test_gif_delays_add_up_to_the_animations_length():
    from shapeinterp.app.export.writers import gif_delays
    delays = gif_delays(90, 30.0)
    assert sum(delays) == 3000 and set(delays) == {30, 40}  # 3.0 s, not 90 x 30 ms = 2.7 s
    assert gif_delays(4, 25.0) == [40, 40, 40, 40]
    assert sum(gif_delays(7, 24.0)) == round(7 / 24 * 100) * 10
    assert min(gif_delays(10, 240.0)) == 10  # faster than a GIF can show: 1 cs each


def test_a_gif_lasts_frames_over_fps(man, tmp_path):
    from PIL import Image
    out = export_animation(job_for(man, tmp_path / "a.gif", format="gif", frames=30, fps=30.0, size=(48, 48)))
    with Image.open(out) as gif:
        total = 0
        for k in range(gif.n_frames):
            gif.seek(k)
            total += gif.info["duration"]
    assert total == 1000

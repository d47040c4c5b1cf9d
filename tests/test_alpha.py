"""Pictures with transparency: the renderer's transparent background, animated PNG and WebM (VP9 with alpha)."""

from __future__ import annotations

import subprocess

import imageio_ffmpeg
import numpy as np
import pytest
from PIL import Image

from shapeinterp.app.atomic import WriteError
from shapeinterp.app.export import ExportJob, export_animation, format_for_path
from shapeinterp.app.export.frames_io import frame_durations, gif_delays
from shapeinterp.app.export.video import check_webm
from shapeinterp.app.render import FrameRenderer, Panel, bounds_of
from tests.support.cli import one_error, run

SIZE = (160, 120)


def _job(man, out, **options):
    options.setdefault("frames", 6)
    options.setdefault("size", SIZE)
    return ExportJob(mesh=man.mesh, Q=man.pose.positions, out=out, **options)


def _apng_frames(path):
    with Image.open(path) as image:
        assert image.format == "PNG" and image.is_animated
        frames, durations = [], []
        for i in range(image.n_frames):
            image.seek(i)
            durations.append(image.info["duration"])
            frames.append(np.asarray(image.convert("RGBA")))
    return frames, durations


def _webm_frames(path, size):
    """Decode with libvpx-vp9 (ffmpeg's own VP9 decoder ignores the alpha) to RGBA."""
    raw = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-c:v", "libvpx-vp9", "-i", str(path),
                          "-pix_fmt", "rgba", "-f", "rawvideo", "-"], capture_output=True, check=True, timeout=60).stdout
    w, h = size
    return np.frombuffer(raw, np.uint8).reshape(-1, h + h % 2, w + w % 2, 4)


def _below_labels(renderer):
    return renderer._header // renderer.ss + 1


def _over_white(rgba):
    a = rgba[..., 3:].astype(float) / 255
    return rgba[..., :3] * a + 255 * (1 - a)


def test_frame_durations_accumulate_whole_ticks():
    assert frame_durations(3, 30) == [33, 34, 33]  # starts at 0, 33, 67, 100 ms: no drift
    assert sum(frame_durations(240, 30)) == 8000
    assert frame_durations(4, 240) == [4, 4, 4, 5]  # 0, 4.17, 8.33, 12.5, 16.67 ms, each to the nearest
    assert frame_durations(3, 5000) == [1, 1, 1]  # at least one tick
    assert gif_delays(3, 30) == [30, 40, 30]  # the GIF's centiseconds, as before


def test_transparent_renderer_draws_the_same_mesh_on_alpha_zero(man):
    P, F = man.mesh.vertices, man.mesh.faces
    renderer = FrameRenderer(F, bounds_of([P]), SIZE)
    opaque = renderer.render([Panel(P, "ARAP")], t=0.5)
    clear = FrameRenderer(F, bounds_of([P]), SIZE, transparent=True).render([Panel(P, "ARAP")], t=0.5)
    assert opaque.mode == "RGB" and clear.mode == "RGBA" and clear.size == opaque.size
    rgba = np.asarray(clear)
    assert rgba[0, 0, 3] == 0 and rgba[-1, -1, 3] == 0  # corners: nothing drawn
    assert (rgba[..., 3] == 0).mean() > 0.5 and (rgba[..., 3] == 255).any()
    # over white it is the opaque picture (within the rounding of premultiplied alpha) below the labels,
    # whose anti-aliased letters Pillow blends into the alpha a little differently
    below = _below_labels(renderer)
    assert np.abs(_over_white(rgba) - np.asarray(opaque))[below:].max() <= 2
    assert (rgba[:below, :, 3] > 0).any()  # the labels are drawn


@pytest.mark.parametrize("fmt,name", [("gif", "a.gif"), ("png", "frames")])
def test_opaque_formats_stay_opaque(man, tmp_path, fmt, name):
    out = export_animation(_job(man, tmp_path / name, format=fmt))
    picture = out / "frame_0000.png" if fmt == "png" else out
    with Image.open(picture) as image:
        assert image.mode in ("RGB", "P") and "transparency" not in image.info


def test_apng_has_every_frame_its_duration_and_alpha(man, tmp_path):
    out = export_animation(_job(man, tmp_path / "a.apng", format="apng", frames=7, fps=30))
    frames, durations = _apng_frames(out)
    assert len(frames) == 7 and durations == frame_durations(7, 30) and sum(durations) == round(7000 / 30)
    pngs = export_animation(_job(man, tmp_path / "pngs", format="png", frames=7))
    below = _below_labels(FrameRenderer(man.mesh.faces, bounds_of([man.mesh.vertices]), SIZE))
    for i, rgba in enumerate(frames):
        assert rgba.shape == (SIZE[1], SIZE[0], 4)
        assert rgba[0, 0, 3] == 0 and (rgba[..., 3] == 255).any()
        with Image.open(pngs / f"frame_{i:04d}.png") as png:  # the opaque frame, on white
            assert np.abs(_over_white(rgba) - np.asarray(png.convert("RGB")))[below:].max() <= 2


def test_webm_is_vp9_with_alpha(man, tmp_path):
    size = (161, 121)  # odd: padded with transparent pixels
    out = export_animation(_job(man, tmp_path / "a.webm", format="webm", frames=5, size=size, fps=10))
    assert out.read_bytes()[:4] == b"\x1a\x45\xdf\xa3"
    frames = _webm_frames(out, size)
    assert len(frames) == 5
    probe = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(out)], capture_output=True,
                           text=True, timeout=60).stderr
    assert "vp9" in probe and "alpha_mode" in probe
    for rgba in frames:
        alpha = rgba[..., 3]
        assert alpha[0, 0] <= 8 and alpha[-1, -1] <= 8  # the background (lossy: within a few levels of 0)
        assert (alpha >= 247).sum() > 200  # the mesh
        assert (alpha <= 8).mean() > 0.5


def test_check_webm_refuses_a_file_that_is_not_matroska(tmp_path):
    bad = tmp_path / "x.webm"
    bad.write_bytes(b"RIFF0000")
    with pytest.raises(WriteError, match="not a Matroska file"):
        check_webm(bad, bad)


def test_format_for_path_knows_apng_and_webm(tmp_path):
    assert format_for_path(tmp_path / "a.apng") == "apng"
    assert format_for_path(tmp_path / "a.WEBM") == "webm"



def test_failing_webm_encoder_is_named_and_leaves_nothing(man, tmp_path, monkeypatch):
    from shapeinterp.app.export import video

    monkeypatch.setitem(video.CODECS, "webm", ("rgba", ("-vcodec", "libvpx-vp9", "-crf", "999")))
    with pytest.raises(WriteError, match="a.webm: the WebM encoder \\(ffmpeg\\) failed"):
        export_animation(_job(man, tmp_path / "a.webm", format="webm"))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["a.apng", "a.webm"])
def test_cli_renders_transparent_animations(capsys, tmp_path, name):
    from shapeinterp.app.loading import default_files

    mesh, pose = (str(p) for p in default_files())
    code, out, err = run(capsys, "render", mesh, pose, "--frames", "4", "--size", "120x100", "--out",
                         str(tmp_path / name))
    assert code == 0 and err == [] and f"{name} (4 frames" in out
    assert (tmp_path / name).stat().st_size > 0


def test_cli_refuses_a_wrong_suffix_for_a_format(capsys, tmp_path):
    from shapeinterp.app.loading import default_files

    mesh, pose = (str(p) for p in default_files())
    code, _, err = run(capsys, "render", mesh, pose, "--out", str(tmp_path / "a.mkv"))
    assert code == 2
    one_error(err, "unsupported output type '.mkv'", ".apng or .webm")

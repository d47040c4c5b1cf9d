"""The glTF export read back in Python: its mesh, morph targets, weights, time axis, texture, colours, errors."""

from __future__ import annotations

import io
import json
import os
import signal
from pathlib import Path

import numpy as np
import pygltflib
import pytest
from PIL import Image

from shapeinterp.app.colors import PLAIN_RGB, color_table
from shapeinterp.app.export import ExportJob, ExportOptionError, export_animation, make_interpolator
from shapeinterp.app.export.sampling import bbox_diagonal
from shapeinterp.app.limits import GLTF_TOLERANCE
from shapeinterp.app.export.gltf_build import UNLIT, srgb_to_linear
from shapeinterp.app.loading import load_input
from shapeinterp.app.render import Texture
from tests.support.cli import one_error, run
from tests.support.paths import ASSETS
from tests.test_gltf_files import KINDS, away_from_jumps, between, extras, frames_of, make_export, read_gltf


@pytest.fixture(scope="module")
def exports(tmp_path_factory):
    folder = tmp_path_factory.mktemp("gltf")
    return {kind: make_export(kind, folder) for kind in KINDS}


def replay(document, arrays, times):
    """The vertices a player shows at ``times``: base + weights (LINEAR between samples) x targets."""
    primitive = document.meshes[0].primitives[0]
    base = arrays[primitive.attributes.POSITION]
    targets = np.stack([arrays[position(t)] for t in primitive.targets])
    sampler = document.animations[0].samplers[0]
    assert sampler.interpolation == "LINEAR"
    keys = arrays[sampler.input]
    weights = arrays[sampler.output].reshape(len(keys), len(targets))
    w = np.stack([np.interp(times, keys, weights[:, j]) for j in range(len(targets))], axis=1)
    return base[None] + np.einsum("kt,tnc->knc", w, targets)


def position(target):
    """The POSITION accessor of a morph target (pygltflib reads targets as dicts)."""
    return target["POSITION"] if isinstance(target, dict) else target.POSITION


def sample_times(document, arrays):
    return arrays[document.animations[0].samplers[0].input]


@pytest.mark.parametrize("kind", list(KINDS))
def test_each_export_replays_the_project_frames(exports, kind):
    export = exports[kind]
    document, arrays = read_gltf(export.path)
    times = sample_times(document, arrays)
    inside, interval = between(times)
    shown = replay(document, arrays, np.concatenate([times, inside]))
    assert np.all(shown[..., 2] == 0)  # z = 0
    project = frames_of(export, np.concatenate([times.astype(np.float32).astype(np.float64), inside]))
    gap = np.sqrt(((shown[..., :2] - project) ** 2).sum(axis=2)).max(axis=1) / export.scale
    assert gap[: len(times)].max() <= 1e-5, kind
    printed = float(export.printed.split("largest deviation ")[1].split()[0])
    gap_between = gap[len(times):][away_from_jumps(times, interval)]
    if kind == "uniform":  # no tolerance asked: the deviation printed, measured at other times between samples
        assert gap_between.max() <= 1.05 * printed
    else:
        assert gap_between.max() <= export.tolerance, kind
        assert gap[len(times):].max() <= 1.05 * printed + 1e-6, kind  # the deviation printed, within float32
    assert f"{len(times)} samples" in export.printed
    assert extras(document)["samples"] == len(times)


def test_the_mesh_is_indexed_and_the_targets_are_sample_frames(exports):
    document, arrays = read_gltf(exports["two_poses_glb"].path)
    man = load_input(ASSETS / "man.obj", ASSETS / "keyframe.txt")
    primitive = document.meshes[0].primitives[0]
    np.testing.assert_array_equal(arrays[primitive.indices].reshape(-1, 3), man.mesh.faces)
    np.testing.assert_allclose(arrays[primitive.attributes.POSITION][:, :2], man.mesh.vertices, atol=1e-7)
    times = sample_times(document, arrays)
    assert len(primitive.targets) == len(times) - 1 == len(document.meshes[0].weights)
    last = arrays[primitive.attributes.POSITION] + arrays[position(primitive.targets[-1])]
    np.testing.assert_allclose(last[:, :2], man.pose.positions, atol=1e-6)
    weights = arrays[document.animations[0].samplers[0].output].reshape(len(times), -1)
    np.testing.assert_array_equal(weights, np.vstack([np.zeros(len(times) - 1), np.eye(len(times) - 1)]))


def test_two_poses_run_from_t_0_to_1_and_a_scene_from_key_to_key_with_every_key_sampled(exports):
    document, arrays = read_gltf(exports["two_poses_glb"].path)
    times = sample_times(document, arrays)
    assert times[0] == 0 and times[-1] == 1 and np.all(np.diff(times) > 0)
    info = extras(document)
    assert info["key_times"] == [0.0, 1.0] and info["time_unit"] == "t" and info["method"] == "arap"
    assert info["anchor"] is not None and info["version"] and info["tolerance"] == 0.001
    document, arrays = read_gltf(exports["scene"].path)
    times = sample_times(document, arrays)
    keys = extras(document)["key_times"]
    assert keys == [0.0, 0.8, 1.3, 1.8, 2.8] and extras(document)["time_unit"] == "seconds"
    assert set(np.float32(keys).tolist()) <= set(times.tolist())


def test_a_first_key_before_0_is_shifted_to_0_and_the_offset_recorded(exports):
    export = exports["negative"]
    document, arrays = read_gltf(export.path)
    times = sample_times(document, arrays)
    info = extras(document)
    assert times[0] == 0 and info["time_offset"] == 0.5 and info["key_times"][0] == -0.5
    assert set(np.float32(np.array(info["key_times"]) + 0.5).tolist()) <= set(times.tolist())
    assert "times shifted by +0.5 s to start at 0" in export.printed
    assert extras(read_gltf(exports["scene"].path)[0])["time_offset"] == 0.0


def test_uniform_samples_are_the_json_export_frame_times(exports, tmp_path, capsys):
    document, arrays = read_gltf(exports["uniform"].path)
    times = sample_times(document, arrays)
    frames = round(2.8 * 10) + 1
    code, _, _ = run(capsys, "export", ASSETS / "wave.json", "--format", "json", "--frames", frames,
                     "--out", tmp_path / "f.json")
    assert code == 0
    json_times = [f["t"] for f in json.loads((tmp_path / "f.json").read_text())["frames"]]
    assert times.tolist() == np.float32(json_times).tolist()  # keys 0.8, 1.3, 1.8 lie on the 1/10 s grid
    code, _, _ = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf", "--fps", 4,
                     "--out", tmp_path / "u.glb")
    code2, _, _ = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "json",
                      "--frames", 5, "--out", tmp_path / "u.json")
    assert code == code2 == 0
    document, arrays = read_gltf(tmp_path / "u.glb")
    json_times = [f["t"] for f in json.loads((tmp_path / "u.json").read_text())["frames"]]
    assert sample_times(document, arrays).tolist() == np.float32(json_times).tolist() == [0, 0.25, 0.5, 0.75, 1]


def test_adaptive_samples_start_and_end_where_the_json_frames_do(exports, tmp_path, capsys):
    code, _, _ = run(capsys, "export", ASSETS / "wave.json", "--format", "json", "--out", tmp_path / "f.json")
    json_times = [f["t"] for f in json.loads((tmp_path / "f.json").read_text())["frames"]]
    document, arrays = read_gltf(exports["scene"].path)
    times = sample_times(document, arrays)
    assert (times[0], times[-1]) == (np.float32(json_times[0]), np.float32(json_times[-1]))


def test_a_jump_is_said_to_miss_the_tolerance(capsys, tmp_path):
    code, out, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", ASSETS / "keyframe.txt",
                         "--times", 0, 1, 2, "--easing", "hold", "--format", "gltf", "--out", tmp_path / "hold.glb")
    assert code == 0 and "hold.glb" in out
    assert len(err) == 1 and "warning" in err[0] and "more than --tolerance 0.001" in err[0]
    document, arrays = read_gltf(tmp_path / "hold.glb")
    times = sample_times(document, arrays)
    assert 0 < 1 - times[1] < 1e-5 and times[2] == 1  # the jump at key 1, closed in on from before


def test_a_spin_on_an_unchanged_pose_is_exported_within_the_tolerance(capsys, tmp_path):
    man = load_input(ASSETS / "man.obj", ASSETS / "keyframe.txt")
    same = tmp_path / "same.txt"
    np.savetxt(same, man.mesh.vertices, fmt="%.17g")  # the rest pose again: the motion is the two turns alone
    code, out, _ = run(capsys, "export", ASSETS / "man.obj", same, "--turns", 2, "--format", "gltf",
                       "--tolerance", "0.01", "--out", tmp_path / "spin.glb")
    assert code == 0
    document, arrays = read_gltf(tmp_path / "spin.glb")
    times = sample_times(document, arrays)
    assert len(times) > 20 and extras(document)["turns"] == 2
    between = np.concatenate([times[:-1] + f * np.diff(times) for f in np.linspace(0, 1, 12)[1:-1]])
    shown = replay(document, arrays, between)[..., :2]
    interp = make_interpolator(man.mesh, man.mesh.vertices, "arap", turns=2)
    project = np.stack([interp.at(float(t)) for t in between])
    gap = np.sqrt(((shown - project) ** 2).sum(axis=2)).max(axis=1) / bbox_diagonal(man.mesh.vertices)
    assert gap.max() <= 0.01
    assert float(out.split("largest deviation ")[1].split()[0]) >= 0.9 * gap.max()


def test_hold_keys_late_in_a_scene_are_exported_and_their_jumps_said(capsys, tmp_path):
    poses = [ASSETS / name for name in ("wave_up.txt", "wave_down.txt", "wave_up.txt", "wave_down.txt",
                                        "wave_up.txt")]
    code, out, err = run(capsys, "export", ASSETS / "man.obj", *poses, "--times", 0, 1, 2, 3, 4, 5,
                         "--easing", "hold", "--format", "gltf", "--out", tmp_path / "late.glb")
    assert code == 0 and "late.glb" in out
    assert len(err) == 1 and "jumps" in err[0]
    document, arrays = read_gltf(tmp_path / "late.glb")
    times = sample_times(document, arrays)
    assert np.all(np.diff(times) > 0) and set(range(6)) <= set(times.tolist())
    assert 0 < 5 - times[-2] <= 8 * np.spacing(np.float32(5))  # closed in on to float32's resolution at 5 s


def test_a_tolerance_below_the_limit_is_refused(capsys, tmp_path):
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       "--tolerance", "1e-9", "--out", tmp_path / "a.glb")
    assert code == 2
    one_error(err, "--tolerance", GLTF_TOLERANCE.describe())
    man = load_input(ASSETS / "man.obj", ASSETS / "keyframe.txt")
    with pytest.raises(ExportOptionError, match="tolerance"):
        export_animation(ExportJob(mesh=man.mesh, Q=man.pose.positions, out=tmp_path / "a.glb", format="gltf",
                                   tolerance=1e-9))
    assert not list(tmp_path.iterdir())


def test_a_plain_material_is_unlit_and_opaque_in_the_plain_colour(exports):
    document, _ = read_gltf(exports["two_poses_gltf"].path)
    material = document.materials[0]
    assert UNLIT in material.extensions and UNLIT in document.extensionsUsed
    assert material.alphaMode == "OPAQUE" and not document.textures
    np.testing.assert_allclose(material.pbrMetallicRoughness.baseColorFactor[:3],
                               srgb_to_linear(np.array(PLAIN_RGB) / 255))


def test_a_texture_is_embedded_with_its_picture_where_the_coordinates_say(exports):
    document, arrays = read_gltf(exports["textured_scene"].path)
    material = document.materials[0]
    assert material.alphaMode == "BLEND" and UNLIT in material.extensions
    assert material.pbrMetallicRoughness.baseColorTexture.index == 0
    image = document.images[0]
    view = document.bufferViews[image.bufferView]
    png = document.binary_blob()[view.byteOffset:view.byteOffset + view.byteLength]
    padded = np.asarray(Image.open(io.BytesIO(png)))
    man = load_input(ASSETS / "man_textured.obj", ASSETS / "man_textured_key1.txt")
    original = Texture.read(ASSETS / "man_textured.png", man.mesh.uv)
    H, W = padded.shape[:2]
    assert (W & (W - 1), H & (H - 1)) == (0, 0)  # powers of two
    h, w = original.image.shape[:2]
    uv = arrays[document.meshes[0].primitives[0].attributes.TEXCOORD_0]  # glTF: v down from the top
    inside = (man.mesh.uv > 0.01).all(axis=1) & (man.mesh.uv < 0.99).all(axis=1)
    def pixel(x):  # coordinates on pixel corners (a meshed drawing's) rounded alike
        return np.floor(x + 1e-6).astype(int)

    at_gltf = padded[pixel(uv[inside, 1] * H), pixel(uv[inside, 0] * W)]
    at_obj = original.image[pixel((1 - man.mesh.uv[inside, 1]) * h), pixel(man.mesh.uv[inside, 0] * w)]
    assert inside.sum() > 100
    np.testing.assert_array_equal(at_gltf, at_obj)
    np.testing.assert_array_equal(padded[:h, :w], original.image)  # the picture itself, not resampled
    # the padding repeats the edge texels: smaller mipmaps, averaging across the edge, see no transparency
    assert (W, H) != (w, h)
    np.testing.assert_array_equal(padded[:h, w:], np.repeat(original.image[:, -1:], W - w, axis=1))
    np.testing.assert_array_equal(padded[h:, :], np.repeat(padded[h - 1:h, :], H - h, axis=0))


def test_distortion_colours_come_from_the_colour_scale(exports):
    document, arrays = read_gltf(exports["distortion"].path)
    colors = arrays[document.meshes[0].primitives[0].attributes.COLOR_0]
    assert document.materials[0].pbrMetallicRoughness.baseColorFactor == [1.0, 1.0, 1.0, 1.0]
    table = srgb_to_linear(color_table("deviation")[:, :3] / 255)  # glTF's vertex colours are linear
    nearest = np.abs(colors[:, None, :] - table[None]).max(axis=2).min(axis=1)
    assert nearest.max() < 1e-6  # every colour is one of the scale's
    assert len(np.unique(colors.round(4), axis=0)) > 5
    # the triangle that strays most over the frames (the 100 of t = i / 99) shows the top of the scale
    interp = exports["distortion"].interpolator
    worst = np.max([interp.distortion(interp.at(t), t).deviation for t in np.arange(100) / 99], axis=0)
    faces = document.meshes[0].primitives[0].indices
    corners = arrays[faces].reshape(-1, 3).astype(int)[np.argmax(worst)]
    np.testing.assert_allclose(colors[corners], np.tile(table[255], (3, 1)), atol=1e-6)
    moved = arrays[faces].reshape(-1, 3).astype(int)[worst > 1e-3 * worst.max()]
    calm = np.setdiff1d(np.arange(len(colors)), moved.ravel())  # vertices whose triangles all stay undistorted
    assert len(calm) > 0
    np.testing.assert_allclose(colors[calm], np.tile(table[0], (len(calm), 1)), atol=1e-6)


def test_a_tolerance_that_is_not_a_positive_number_is_refused(capsys, tmp_path):
    for bad in ("0", "-1", "nan", "inf", "lots"):
        code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                           "--tolerance", bad, "--out", tmp_path / "a.glb")
        assert code == 2
        one_error(err, "--tolerance", "> 0")
    man = load_input(ASSETS / "man.obj", ASSETS / "keyframe.txt")
    with pytest.raises(ExportOptionError, match="tolerance must be a finite number > 0"):
        export_animation(ExportJob(mesh=man.mesh, Q=man.pose.positions, out=tmp_path / "a.glb", format="gltf",
                                   tolerance=0.0))
    assert not list(tmp_path.iterdir())


def test_a_gltf_needs_a_glb_or_gltf_name_and_its_options_need_gltf(capsys, tmp_path):
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       "--out", tmp_path / "a.obj")
    assert code == 2
    one_error(err, ".glb", ".gltf")
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "json",
                       "--tolerance", "0.01", "--out", tmp_path / "a.json")
    assert code == 2
    one_error(err, "--tolerance", "only for --format gltf")


@pytest.mark.parametrize("options", [("--fps", "10", "--tolerance", "0.01"), ("--frames", "5"),
                                     ("--frames", "5", "--fps", "4")])
def test_contradictory_sampling_options_are_refused(capsys, tmp_path, options):
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       *options, "--out", tmp_path / "a.glb")
    assert code == 2
    one_error(err, options[0], "give one of")
    assert not list(tmp_path.iterdir())


def test_a_texture_that_cannot_be_embedded_is_named(capsys, tmp_path):
    broken = tmp_path / "broken.png"
    broken.write_bytes(b"not a picture")
    code, _, err = run(capsys, "export", ASSETS / "man_textured.obj", ASSETS / "man_textured_key1.txt", "--format",
                       "gltf", "--texture", broken, "--out", tmp_path / "a.glb")
    assert code == 2
    one_error(err, "broken.png")
    man = load_input(ASSETS / "man_textured.obj", ASSETS / "man_textured_key1.txt")
    wrong = Texture(np.zeros((4, 4, 4), np.uint8), man.mesh.uv[:3])
    with pytest.raises(ExportOptionError, match="cannot be embedded"):
        export_animation(ExportJob(mesh=man.mesh, Q=man.pose.positions, out=tmp_path / "b.glb", format="gltf",
                                   texture=wrong))
    assert not (tmp_path / "a.glb").exists() and not (tmp_path / "b.glb").exists()


def test_an_unwritable_target_leaves_nothing_and_fails(capsys, tmp_path):
    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        if os.access(folder, os.W_OK):  # root writes anywhere: /proc takes no new files from anyone
            folder = Path("/proc")
            if not folder.is_dir():
                pytest.skip("no folder this user cannot write to (root, and no /proc)")
        before = set(os.listdir(folder))
        code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                           "--out", folder / "a.glb")
        assert code != 0 and len(err) == 1 and "a.glb" in err[0]
        assert not (folder / "a.glb").exists() and not [n for n in set(os.listdir(folder)) - before if "a.glb" in n]
    finally:
        (tmp_path / "locked").chmod(0o700)


class Failing(io.RawIOBase):
    """A file whose writes fail as ``failure()`` says (after its temporary has been created)."""

    def __init__(self, failure):
        self.failure = failure

    def writable(self):
        return True

    def write(self, data):
        self.failure()
        return len(data)


def failing_writes(monkeypatch, failure):
    """Make every write of a .glb file fail with ``failure()``."""
    real_open = open

    def failing_open(path, mode="r", *args, **kwargs):
        if "w" in mode and str(path).endswith(".glb"):
            real_open(path, mode).close()
            return Failing(failure)
        return real_open(path, mode, *args, **kwargs)

    monkeypatch.setattr("builtins.open", failing_open)


def test_a_full_disk_leaves_no_partial_file(capsys, tmp_path, monkeypatch):
    def full():
        raise OSError(28, "No space left on device")

    failing_writes(monkeypatch, full)
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       "--out", tmp_path / "a.glb")
    monkeypatch.undo()
    assert code == 1
    one_error(err, "No space left on device", "no output was written")
    assert list(tmp_path.iterdir()) == []


def test_sigterm_while_writing_leaves_no_partial_file_and_keeps_the_old_one(capsys, tmp_path, monkeypatch):
    out = tmp_path / "a.glb"
    out.write_bytes(b"old")
    failing_writes(monkeypatch, lambda: os.kill(os.getpid(), signal.SIGTERM))  # the real signal, mid-write
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       "--out", out)
    monkeypatch.undo()
    assert code == 128 + signal.SIGTERM
    one_error(err, "SIGTERM", "the old output is kept")
    assert [p.name for p in tmp_path.iterdir()] == ["a.glb"] and out.read_bytes() == b"old"


"""Textured pictures: app/render.py's texture option, the writers' transparency and ``render --texture``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from PIL import Image
from scipy.ndimage import binary_dilation, map_coordinates

from shapeinterp.app.cli import jobs
from shapeinterp.app.export import ExportJob, ExportOptionError, export_animation
from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.render import FrameRenderer, Panel, Texture
from tests.support.cli import one_error, run
from tests.test_raster import jittered_grid


def synthetic_texture(width, height):
    """A smooth RGBA test picture: waves of different directions and periods per channel."""
    x, y = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    rgb = np.stack([128 + 100 * np.sin(x / 9.0), 128 + 100 * np.cos(y / 7.0), 128 + 90 * np.sin((x + y) / 13.0)], -1)
    return np.dstack([rgb, np.full((height, width), 255)]).round().astype(np.uint8)


def psnr(a, b):
    mse = np.mean((a.astype(float) - b.astype(float)) ** 2)
    return float("inf") if mse == 0 else 10 * np.log10(255.0 ** 2 / mse)


@pytest.mark.parametrize("size", [(200, 180), (160, 120), (410, 300)])
def test_a_textured_frame_at_the_rest_pose_reproduces_the_image(size):
    W, H = 160, 120
    image = synthetic_texture(W, H)
    V, F = jittered_grid(13, 10, (0.0, 0.0, W, H), 0.3)  # world units = texels, y up
    uv = V / [W, H]  # the UVs are the normalised positions
    renderer = FrameRenderer(F, (0, 0, W, H), size, texture=Texture(image, uv), legend=False)
    out = np.asarray(renderer.render([Panel(V)]))
    assert out.shape == (size[1], size[0], 4)
    # where each pixel centre of the picture lies in the image, sampled bilinearly by scipy
    s, ox, oy = renderer._transform
    col, row = np.meshgrid(np.arange(size[0]) + 0.5, np.arange(size[1]) + 0.5)
    x, y = (col * renderer.ss - ox) / s, (oy - row * renderer.ss) / s
    where = [(1 - y / H) * H - 0.5, x - 0.5]  # texel rows and columns
    expected = np.stack([map_coordinates(image[..., c].astype(float), where, order=1, mode="nearest")
                         for c in range(3)], -1)
    covered = out[..., 3] == 255
    inside = (x > 1) & (x < W - 1) & (y > 1) & (y < H - 1)
    assert covered[inside].all() and covered.sum() > 0.3 * size[0] * size[1]
    assert psnr(out[covered][:, :3], expected[covered]) >= 35
    assert (out[~binary_dilation(covered, iterations=2), 3] == 0).all()  # transparent around


def test_a_textured_frame_follows_the_pose_and_draws_inverted_triangles():
    image = synthetic_texture(64, 64)
    V, F = jittered_grid(5, 5, (0.0, 0.0, 64.0, 64.0), 0.2)
    renderer = FrameRenderer(F, (-64, 0, 64, 64), (200, 100), texture=Texture(image, V / 64), legend=False)
    out = np.asarray(renderer.render([Panel(V * [-1, 1])]))  # mirrored: every triangle inverted
    covered = out[..., 3] == 255
    assert np.nonzero(covered.any(axis=0))[0].max() < 100 + 2  # in the left half, where x < 0
    assert covered.sum() > 0.3 * 100 * 100
    assert np.allclose(out[covered][:, :3].mean(axis=0), image[..., :3].reshape(-1, 3).mean(axis=0), atol=12)


def test_texture_read_names_a_bad_file(tmp_path):
    bad = tmp_path / "not-an-image.png"
    bad.write_text("hello")
    with pytest.raises(Exception, match="not-an-image.png: cannot read the texture image"):
        Texture.read(bad, np.zeros((3, 2)))


# ----------------------------------------------------------------------------- export and the command line


@pytest.fixture
def textured_man(man, tmp_path):
    """The gingerbread man with texture coordinates (its normalised positions) and a texture file."""
    V = man.mesh.vertices
    uv = (V - V.min(axis=0)) / np.ptp(V, axis=0)
    path = tmp_path / "texture.png"
    Image.fromarray(synthetic_texture(96, 128)).save(path)
    return man, uv, path


@pytest.mark.parametrize("fmt, name", [("png", "frames"), ("gif", "anim.gif"), ("mp4", "anim.mp4")])
def test_textured_exports_are_transparent_where_the_format_allows(textured_man, tmp_path, fmt, name):
    man, uv, path = textured_man
    texture = Texture.read(path, uv)
    job = ExportJob(mesh=man.mesh, Q=man.pose.positions, out=tmp_path / name, format=fmt, frames=3,
                    size=(120, 120), texture=texture)
    out = export_animation(job)
    if fmt == "png":
        with Image.open(sorted(out.iterdir())[1]) as frame:
            assert frame.mode == "RGBA"
            pixels = np.asarray(frame)
        assert pixels[0, 0, 3] == 0 and (pixels[..., 3] == 255).mean() > 0.1
    elif fmt == "gif":
        with Image.open(out) as gif:
            for k in range(3):
                gif.seek(k)
                pixels = np.asarray(gif.convert("RGBA"))
                assert pixels[0, 0, 3] == 0 and (pixels[..., 3] == 255).mean() > 0.1, k
    else:
        assert out.stat().st_size > 1000


def test_a_texture_is_refused_with_colors_or_mesh_formats(textured_man, tmp_path):
    man, uv, path = textured_man
    texture = Texture.read(path, uv)
    for fmt, color in (("gif", "deviation"), ("obj", "plain")):
        job = ExportJob(mesh=man.mesh, Q=man.pose.positions, out=tmp_path / f"x.{fmt}", format=fmt, color=color,
                        texture=texture)
        with pytest.raises(ExportOptionError, match="instead of colors"):
            export_animation(job)


def test_render_texture_needs_texture_coordinates(capsys, tmp_path):
    mesh, pose = default_files()
    image = tmp_path / "texture.png"
    Image.fromarray(synthetic_texture(8, 8)).save(image)
    code, _, err = run(capsys, "render", mesh, pose, "--texture", image, "--out", tmp_path / "a.png", "--t", "0")
    assert code == 2
    one_error(err, "--texture", "man.obj", "no texture coordinates")
    assert not (tmp_path / "a.png").exists()


def test_render_texture_writes_a_transparent_picture(capsys, tmp_path, monkeypatch, textured_man):
    man, uv, image = textured_man
    mesh = dataclasses.replace(man.mesh, uv=uv)  # the man with texture coordinates
    monkeypatch.setattr(jobs, "load_input", lambda *args: dataclasses.replace(load_input(*args), mesh=mesh))
    mesh_path, pose = default_files()
    code, out, err = run(capsys, "render", mesh_path, pose, "--texture", image, "--t", "0,1",
                         "--size", "100x100", "--out", tmp_path / "sheet.png")
    assert code == 0, err
    with Image.open(tmp_path / "sheet.png") as sheet:
        assert sheet.mode == "RGBA"
        pixels = np.asarray(sheet)
    assert pixels[..., 3].min() == 0 and (pixels[..., 3] == 255).mean() > 0.1
    code, _, err = run(capsys, "render", mesh_path, pose, "--texture", tmp_path / "missing.png", "--t", "0",
                       "--out", tmp_path / "b.png")
    assert code == 2
    one_error(err, "missing.png", "cannot read the texture image")


def test_texture_without_an_image_uses_the_meshs_own(capsys, tmp_path):
    from tests.support.paths import ASSETS
    out = tmp_path / "own.png"
    code, _, err = run(capsys, "render", ASSETS / "man_textured.obj", ASSETS / "man_textured_key1.txt",
                       "--texture", "--t", "0", "--size", "80x80", "--out", out)
    assert code == 0, err
    with Image.open(out) as sheet:
        pixels = np.asarray(sheet.convert("RGBA"))
    brown = (np.abs(pixels[..., :3].astype(int) - [190, 120, 60]).max(axis=2) < 60) & (pixels[..., 3] > 200)
    assert brown.sum() > 300, "the gingerbread texture is drawn"
    mesh, pose = default_files()
    code, _, err = run(capsys, "render", mesh, pose, "--texture", "--t", "0", "--out", tmp_path / "b.png")
    assert code == 2 and "no texture coordinates" in err[0]


def test_a_scene_names_the_image_and_render_texture_uses_it(capsys, tmp_path, assets_dir):
    """The scene's ``image`` replaces the one the mesh's .mtl names, through a round trip of the file."""
    from shapeinterp.core.scene import format_scene, load_scene, read_scene, write_scene

    bundled = read_scene(assets_dir / "man_textured.json")
    assert bundled.image == assets_dir / "man_textured.png"  # the bundled scene names its picture
    red = tmp_path / "pictures" / "red.png"
    red.parent.mkdir()
    with Image.open(assets_dir / "man_textured.png") as picture:
        alpha = np.asarray(picture.convert("RGBA"))[..., 3]
    Image.fromarray(np.dstack([np.full_like(alpha, 230), np.zeros_like(alpha), np.zeros_like(alpha), alpha]),
                    "RGBA").save(red)
    scene = dataclasses.replace(bundled, image=red)
    path = tmp_path / "scene.json"
    write_scene(path, scene)
    assert '"image": "pictures/red.png"' in path.read_text()  # relative to the scene file
    again = read_scene(path)
    assert again.image == red and again == scene
    assert format_scene(again, path) == path.read_text()
    assert load_scene(again).mesh.image == str(red)
    for image, name in ((None, "own"), (red, "red")):  # --texture without IMAGE: the scene's, else the .mtl's
        write_scene(path, dataclasses.replace(bundled, image=image))
        code, _, err = run(capsys, "render", path, "--texture", "--t", "0", "--size", "120x160",
                           "--out", tmp_path / f"{name}.png")
        assert code == 0, err
    with Image.open(tmp_path / "own.png") as own, Image.open(tmp_path / "red.png") as redone:
        own, redone = np.asarray(own.convert("RGBA")).astype(int), np.asarray(redone.convert("RGBA")).astype(int)
    covered = redone[..., 3] == 255
    assert covered.mean() > 0.1 and np.array_equal(covered, own[..., 3] == 255)  # the same mesh, the same pixels
    assert (redone[covered][:, :3] == [230, 0, 0]).all(axis=1).mean() > 0.95  # painted with the scene's image
    assert (np.abs(own[covered][:, :3] - [230, 0, 0]).sum(axis=1) > 60).mean() > 0.8  # not with the .mtl's

"""Sprite sheets: one PNG atlas of every frame and TexturePacker's "JSON hash" beside it."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from shapeinterp.app.atomic import WriteError
from shapeinterp.app.export import ExportCancelled, ExportJob, ExportOptionError, export_animation
from shapeinterp.app.export.frames_io import frame_durations
from shapeinterp.app.export.sprites import SPRITE_SHEET_SIDE, sprite_layout
from shapeinterp.app.loading import default_files
from tests.support.cli import one_error, run

SIZE = (90, 70)
FRAME_KEYS = {"frame", "rotated", "trimmed", "spriteSourceSize", "sourceSize", "duration"}
META_KEYS = {"app", "version", "image", "format", "size", "scale"}


def _job(man, out, **options):
    options.setdefault("frames", 7)
    options.setdefault("size", SIZE)
    options.setdefault("format", "sprites")
    return ExportJob(mesh=man.mesh, Q=man.pose.positions, out=out, **options)


def _apng(path):
    with Image.open(path) as image:
        frames = []
        for i in range(image.n_frames):
            image.seek(i)
            frames.append(np.asarray(image.convert("RGBA")))
    return frames


def test_layout_is_about_square():
    assert sprite_layout(1) == (1, 1)
    assert sprite_layout(7) == (3, 3)
    assert sprite_layout(9) == (3, 3)
    assert sprite_layout(10) == (4, 3)
    assert sprite_layout(240) == (16, 15)


def test_json_is_texturepackers_hash_and_each_rectangle_is_its_frame(man, tmp_path):
    out = export_animation(_job(man, tmp_path / "sheet.png", fps=24, color="deviation"))
    assert out == tmp_path / "sheet.png" and sorted(p.name for p in tmp_path.iterdir()) == ["sheet.json", "sheet.png"]
    data = json.loads((tmp_path / "sheet.json").read_text())
    assert set(data) == {"frames", "meta"}
    meta = data["meta"]
    assert set(meta) == META_KEYS
    assert meta["image"] == "sheet.png" and meta["format"] == "RGBA8888" and meta["scale"] == "1"
    assert isinstance(meta["app"], str) and isinstance(meta["version"], str)
    names = list(data["frames"])
    assert names == [f"frame_{i:04d}.png" for i in range(7)]  # in time order, as the PNG frames export names them
    with Image.open(out) as atlas:
        assert atlas.mode == "RGBA" and atlas.size == (meta["size"]["w"], meta["size"]["h"]) == (3 * 90, 3 * 70)
        pixels = np.asarray(atlas)
    # the same frames, one by one: an animated PNG of the same job
    frames = _apng(export_animation(_job(man, tmp_path / "a.apng", fps=24, color="deviation", format="apng")))
    rectangles = set()
    for name, frame, duration in zip(names, frames, frame_durations(7, 24)):
        entry = data["frames"][name]
        assert set(entry) == FRAME_KEYS
        r = entry["frame"]
        assert set(r) == {"x", "y", "w", "h"} and (r["w"], r["h"]) == SIZE
        assert entry["rotated"] is False and entry["trimmed"] is False
        assert entry["spriteSourceSize"] == {"x": 0, "y": 0, "w": 90, "h": 70}
        assert entry["sourceSize"] == {"w": 90, "h": 70}
        assert entry["duration"] == duration and isinstance(duration, int)
        assert np.array_equal(pixels[r["y"]:r["y"] + r["h"], r["x"]:r["x"] + r["w"]], frame), name
        rectangles.add((r["x"], r["y"]))
    assert len(rectangles) == 7
    assert sum(e["duration"] for e in data["frames"].values()) == round(7000 / 24)
    assert (pixels[2 * 70:, 90:, 3] == 0).all()  # the two cells after the last frame stay transparent
    assert pixels[0, 0, 3] == 0  # the background is transparent


def test_side_by_side_frames_are_twice_as_wide(man, tmp_path):
    export_animation(_job(man, tmp_path / "sheet.png", side_by_side=True, frames=4))
    data = json.loads((tmp_path / "sheet.json").read_text())
    assert {(e["frame"]["w"], e["frame"]["h"]) for e in data["frames"].values()} == {(180, 70)}
    assert data["meta"]["size"] == {"w": 360, "h": 140}


def test_too_large_an_atlas_is_refused_before_any_work(man, tmp_path):
    side = SPRITE_SHEET_SIDE // 4 + 1  # four columns of it are too wide
    with pytest.raises(ExportOptionError, match=f"more than {SPRITE_SHEET_SIDE} a side") as caught:
        export_animation(_job(man, tmp_path / "sheet.png", frames=16, size=(side, 64)),
                         progress=lambda done, total: pytest.fail("a frame was made"))
    assert caught.value.option == "frames" and "--size" in str(caught.value)
    assert list(tmp_path.iterdir()) == []


def test_sheet_and_json_are_written_together_or_not_at_all(man, tmp_path, monkeypatch):
    from shapeinterp.app.export import sprites

    (tmp_path / "sheet.png").write_bytes(b"old png")
    (tmp_path / "sheet.json").write_text("old json")

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(sprites.json, "dump", full)
    with pytest.raises(WriteError, match="No space left"):
        export_animation(_job(man, tmp_path / "sheet.png"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sheet.json", "sheet.png"]  # no temporaries
    assert (tmp_path / "sheet.png").read_bytes() == b"old png" and (tmp_path / "sheet.json").read_text() == "old json"


def test_cancelled_sheet_leaves_nothing(man, tmp_path):
    polls = []

    def cancelled():
        polls.append(1)
        return len(polls) > 3

    with pytest.raises(ExportCancelled):
        export_animation(_job(man, tmp_path / "sheet.png", frames=10), cancelled=cancelled)
    assert list(tmp_path.iterdir()) == []


def test_a_folder_in_the_way_of_the_json_is_refused(man, tmp_path):
    (tmp_path / "sheet.json").mkdir()
    with pytest.raises(Exception, match="sheet.json: is a directory"):
        export_animation(_job(man, tmp_path / "sheet.png"))
    assert [p.name for p in tmp_path.iterdir()] == ["sheet.json"]


def test_cli_writes_a_sprite_sheet(capsys, tmp_path):
    mesh, pose = (str(p) for p in default_files())
    code, out, err = run(capsys, "render", mesh, pose, "--sprite-sheet", "--frames", "5", "--size", "64x48",
                         "--out", str(tmp_path / "walk.png"))
    assert code == 0 and err == [] and "walk.png (5 frames" in out
    data = json.loads((tmp_path / "walk.json").read_text())
    assert data["meta"]["image"] == "walk.png" and len(data["frames"]) == 5


@pytest.mark.parametrize("extra,words", [
    (["--out", "walk.gif"], ("--out: with --sprite-sheet, give a .png file", "walk.gif")),
    (["--out", "walk.png", "--t", "0.5"], ("--sprite-sheet holds every frame", "--t")),
])
def test_cli_refuses_a_sprite_sheet_it_cannot_write(capsys, tmp_path, monkeypatch, extra, words):
    monkeypatch.chdir(tmp_path)
    mesh, pose = (str(p) for p in default_files())
    code, _, err = run(capsys, "render", mesh, pose, "--sprite-sheet", *extra)
    assert code == 2
    one_error(err, *words)
    assert list(tmp_path.iterdir()) == []

"""The app's glTF export: the state's job (texture or colours as shown) and the export dialog under Xvfb."""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np
import pytest

from shapeinterp.app.export import ExportOptionError, export_animation
from shapeinterp.app.limits import GLTF_TOLERANCE
from shapeinterp.app.loading import load_input
from shapeinterp.app.state import AppState
from tests.support.gui import RunningApp, type_into
from tests.support.paths import ASSETS
from tests.test_gltf_files import read_gltf


def test_the_app_exports_what_it_shows_with_the_dialog_tolerance(state, tmp_path):
    state.display.set_color("distortion")
    job = state.export_job(tmp_path / "shown.glb", "gltf", "arap", 30, (64, 64), False)
    job = dataclasses.replace(job, tolerance=0.01)  # as the dialog does with its field
    export_animation(job)
    document, arrays = read_gltf(tmp_path / "shown.glb")
    assert document.meshes[0].primitives[0].attributes.COLOR_0 is not None
    assert document.extras["shapeinterp"]["tolerance"] == 0.01
    coarse = len(arrays[document.animations[0].samplers[0].input])
    export_animation(dataclasses.replace(job, tolerance=0.0005, out=tmp_path / "fine.glb"))
    document, arrays = read_gltf(tmp_path / "fine.glb")
    assert len(arrays[document.animations[0].samplers[0].input]) > coarse


def test_the_app_refuses_a_tolerance_below_the_one_limit(state, tmp_path):
    job = state.export_job(tmp_path / "fine.glb", "gltf", "arap", 30, (64, 64), False)
    assert job.format == "gltf"
    with pytest.raises(ExportOptionError, match=f"tolerance must be in {GLTF_TOLERANCE.describe()}"):
        export_animation(dataclasses.replace(job, tolerance=GLTF_TOLERANCE.low / 2))
    assert not (tmp_path / "fine.glb").exists()
    export_animation(dataclasses.replace(job, tolerance=GLTF_TOLERANCE.low * 1000))  # the limit's side it allows
    assert read_gltf(tmp_path / "fine.glb")[0].extras["shapeinterp"]["tolerance"] == GLTF_TOLERANCE.low * 1000


def test_the_app_embeds_the_texture_it_shows(tmp_path):
    textured = load_input(ASSETS / "man_textured.obj", ASSETS / "man_textured_key1.txt")
    state = AppState(textured, str(ASSETS / "man_textured.obj"), str(ASSETS / "man_textured_key1.txt"))
    state.display.set_color("texture")
    export_animation(state.export_job(tmp_path / "t.gltf", "gltf", "arap", 30, (64, 64), False))
    document, arrays = read_gltf(tmp_path / "t.gltf")
    assert document.materials[0].alphaMode == "BLEND" and document.images
    uv = arrays[document.meshes[0].primitives[0].attributes.TEXCOORD_0]
    assert uv.shape == (textured.mesh.n_vertices, 2) and np.all((0 <= uv) & (uv <= 1))


@pytest.mark.gui
@pytest.mark.timeout(90)
def test_the_export_dialog_offers_gltf_with_its_tolerance(display, tmp_path):
    pytest.importorskip("dearpygui", reason="the app's window needs Dear PyGui")
    with RunningApp(display, workdir=tmp_path) as app:
        app.key("e")
        app.wait_state(lambda s: s["export_window"]["shown"], what="the export dialog")
        app.command("export_format gltf")
        w = app.wait_state(lambda s: s["export_window"]["gltf_options"], what="the glTF options")["export_window"]
        assert not w["image_options"] and w["out"].endswith(".glb") and w["methods"] == ["linear", "arap"], w
        with tempfile.TemporaryDirectory(prefix="si", dir="/tmp") as short:  # typed at 25 characters a second
            out = Path(short) / "a.glb"
            type_into(app, "export_out", str(out))
            app.click(*app.state()["widgets"]["export_start"])
            app.wait_log("exported", timeout=30)
            document, _ = read_gltf(out)
        assert document.extras["shapeinterp"]["tolerance"] == pytest.approx(0.001)
        app.command("export_format gif")
        app.wait_state(lambda s: not s["export_window"]["gltf_options"], what="the glTF options hidden for GIF")

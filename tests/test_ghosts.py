"""The onion skin's ghosts (app/ghosts.py): one rule for the canvas and the exports, which show what the app shows."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.app import render
from shapeinterp.app.colors import GHOST_RGB
from shapeinterp.app.export import ExportOptionError, export_animation, validate_job
from shapeinterp.app.ghosts import GHOST_ALPHA, ghost_fade, ghost_indices, ghost_reach
from shapeinterp.app.loading import loaded_from_arrays
from shapeinterp.app.render import FrameRenderer, Panel, bounds_of
from shapeinterp.app.state import AppState
from tests.support.paths import ASSETS
from tests.support.states import square


def test_ghost_indices_before_then_after_nearest_first_and_fading():
    assert ghost_indices(50, 100, 2, 5) == [(45, 1.0), (40, pytest.approx(0.7)), (55, 1.0), (60, pytest.approx(0.7))]
    assert ghost_indices(0, 100, 2, 5) == [(5, 1.0), (10, pytest.approx(0.7))]  # none before the first frame
    assert ghost_indices(99, 100, 3, 1) == [(98, 1.0), (97, pytest.approx(0.8)), (96, pytest.approx(0.6))]  # none after
    assert ghost_indices(4, 10, 1, 5) == [(9, 1.0)]  # -1 is outside, 9 the last frame
    assert ghost_indices(5, 10, 0, 5) == []
    assert ghost_fade(1, 3) == 1.0 and ghost_fade(3, 3) == pytest.approx(0.6)
    assert ghost_reach(2, 5) == 10


@pytest.fixture
def grid():
    mesh, Q = square(4)
    return AppState(loaded_from_arrays(mesh, Q), "grid.obj", "grid.txt", frames=21)


def _recorded_export(state, monkeypatch, tmp_path, onion=True, method="arap"):
    """Export a GIF of ``state`` as the app does and return what each frame drew: ``[(t, panels), ...]``."""
    drawn = []
    real = render.FrameRenderer.render

    def recording(self, panels, t=None):
        drawn.append((t, list(panels)))
        return real(self, panels, t)

    monkeypatch.setattr(render.FrameRenderer, "render", recording)
    export_animation(state.export_job(tmp_path / "out.gif", "gif", method, 30, (48, 48), onion))
    return drawn


def _canvas_view(state, index):
    """What the canvas shows at timeline frame ``index``: the time, the frame and its ghosts."""
    state.playback.set_frame(index)
    return state.time, state.frame().X, state.ghost_frames() if state.display.onion else []


@pytest.mark.parametrize("ghosts, spacing", [(2, 5), (3, 1), (1, 7)])
def test_export_frames_and_ghosts_are_the_canvas_s(grid, monkeypatch, tmp_path, ghosts, spacing):
    grid.display.set_onion(True)
    grid.display.set_ghosts(ghosts, spacing)
    drawn = _recorded_export(grid, monkeypatch, tmp_path)
    assert len(drawn) == grid.playback.frames  # the timeline's frames, in its order
    for index, (t, panels) in enumerate(drawn):
        time, X, canvas_ghosts = _canvas_view(grid, index)
        assert t == pytest.approx(time, abs=1e-12)
        np.testing.assert_allclose(panels[0].vertices, X, atol=1e-9)
        assert [fade for _, fade in panels[0].ghosts] == [fade for _, fade in canvas_ghosts]
        for (G, _), (C, _) in zip(panels[0].ghosts, canvas_ghosts):
            np.testing.assert_allclose(G, C, atol=1e-9)
    assert max(len(p[0].ghosts) for _, p in drawn) == 2 * ghosts  # frames far from both ends have every ghost


def test_a_scene_exports_the_timeline_s_frames_and_ghosts(monkeypatch, tmp_path, man):
    state = AppState(man, ASSETS / "man.obj", ASSETS / "keyframe.txt")
    assert state.open_scene(ASSETS / "wave.json")
    state.playback.set_frames(17)
    state.set_mode("linear")
    state.display.set_onion(True)
    drawn = _recorded_export(state, monkeypatch, tmp_path, method="linear")
    assert len(drawn) == 17
    times = [t for t, _ in drawn]
    assert times == sorted(times) and times[0] == state.seq.start and times[-1] == pytest.approx(state.seq.end)
    for index in (0, 3, 8, 16):
        time, X, canvas_ghosts = _canvas_view(state, index)
        t, panels = drawn[index]
        assert t == pytest.approx(time, abs=1e-12)
        np.testing.assert_allclose(panels[0].vertices, X, atol=1e-9)
        assert len(panels[0].ghosts) == len(canvas_ghosts)
        for (G, g), (C, c) in zip(panels[0].ghosts, canvas_ghosts):
            assert g == c
            np.testing.assert_allclose(G, C, atol=1e-9)


def test_without_the_onion_skin_no_ghosts_and_the_command_line_s_jobs_have_none(grid, monkeypatch, tmp_path):
    drawn = _recorded_export(grid, monkeypatch, tmp_path, onion=False)
    assert len(drawn) == grid.playback.frames and all(not p.ghosts for _, panels in drawn for p in panels)
    job = grid.export_job(tmp_path / "a.gif", "gif", "arap", 30, (48, 48), True)
    assert (job.ghosts, job.ghost_spacing) == (grid.display.ghosts, grid.display.ghost_spacing)
    from dataclasses import replace
    from shapeinterp.app.export import ExportJob
    assert ExportJob(mesh=grid.mesh, Q=grid.Q, out=tmp_path / "b.gif").ghosts == 0
    for field, value in (("ghosts", 4), ("ghosts", -1), ("ghost_spacing", 0), ("ghosts", 1.5)):
        with pytest.raises(ExportOptionError) as info:
            validate_job(replace(job, **{field: value}))
        assert info.value.option == field


def test_side_by_side_panels_each_carry_their_method_s_ghosts(grid, monkeypatch, tmp_path):
    grid.display.set_onion(True)
    drawn = _recorded_export(grid, monkeypatch, tmp_path, method="both")
    t, panels = drawn[10]
    assert [p.label for p in panels] == ["linear", "ARAP"]
    grid.playback.set_frame(10)
    for panel, mode in zip(panels, ("linear", "arap")):
        grid.set_mode(mode, reset=False)
        expected = grid.ghost_frames()
        assert len(panel.ghosts) == len(expected) == 4
        for (G, g), (C, c) in zip(panel.ghosts, expected):
            assert g == c
            np.testing.assert_allclose(G, C, atol=1e-9)


def _ghost_pixels(image, fade):
    """Pixels of ``image`` in a ghost's colour at opacity ``fade``, blended over the white background."""
    alpha = GHOST_ALPHA * fade / 255
    want = np.array(GHOST_RGB) * alpha + np.array(render.BACKGROUND) * (1 - alpha)
    return (np.abs(np.asarray(image, dtype=float)[..., :3] - want).max(axis=2) < 6).sum()


def test_ghost_outlines_are_drawn_fading_under_the_frame():
    mesh, Q = square(3)
    X = mesh.vertices
    near, far = X + [6.0, 0.0], X + [12.0, 0.0]  # two ghosts beside the frame, apart from it
    box = bounds_of([X, far])
    renderer = FrameRenderer(mesh.faces, box, (300, 120), supersample=1, legend=False)
    plain = renderer.render([Panel(X)])
    ghosted = renderer.render([Panel(X, ghosts=((near, 1.0), (far, 0.6)))])
    assert _ghost_pixels(plain, 1.0) == 0 and _ghost_pixels(plain, 0.6) == 0
    assert _ghost_pixels(ghosted, 1.0) > 50, "the nearest ghost's outline, at the canvas's opacity"
    assert _ghost_pixels(ghosted, 0.6) > 50, "the farther ghost, fainter"


def test_ghosts_over_a_transparent_background_keep_their_colour_and_opacity():
    mesh, _ = square(3)
    X = mesh.vertices
    ghost = X + [6.0, 0.0]
    image = np.zeros((4, 4, 4), np.uint8)
    image[..., 1:] = 255
    texture = render.Texture(image, X / 2.0)
    renderer = FrameRenderer(mesh.faces, bounds_of([X, ghost]), (300, 120), supersample=1, legend=False,
                             texture=texture, engine="numpy")
    picture = np.asarray(renderer.render([Panel(X, ghosts=((ghost, 0.5),))]))
    alpha = round(GHOST_ALPHA * 0.5)
    lines = np.abs(picture[..., 3].astype(int) - alpha) <= 2  # the ghost's outline, over nothing
    assert lines.sum() > 50
    np.testing.assert_allclose(picture[lines][:, :3].mean(axis=0), GHOST_RGB, atol=4)


def test_the_export_draws_the_wireframe_only_where_the_canvas_does(grid, tmp_path):
    assert grid.export_job(tmp_path / "a.gif", "gif", "arap", 30, (48, 48), False).wireframe is None  # the default
    grid.display.set_wireframe(False)
    assert grid.export_job(tmp_path / "a.gif", "gif", "arap", 30, (48, 48), False).wireframe is False

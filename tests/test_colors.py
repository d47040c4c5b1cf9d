"""The one colour scale of the app and the exports, and the progressive summaries it is fitted to."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from shapeinterp.app import render
from shapeinterp.app.colors import INVERTED_RGB, ColorScale, color_table
from shapeinterp.app.export import export_animation
from shapeinterp.app.gui.canvas_math import LEVELS, denoised
from shapeinterp.app.loading import default_files
from shapeinterp.app.state import AppState
from shapeinterp.app.tasks import SummaryTask, coarse_to_fine, summary_samples
from shapeinterp.core import MEASURES, Distortion


def _distortion(det):
    det = np.asarray(det, dtype=np.float64)
    ones = np.ones_like(det)
    return Distortion(0 * ones, ones, det, det <= 0)


def test_area_ratio_is_centred_on_one():
    scale = ColorScale("area_ratio", extent=1.0)  # 0.5x .. 2x
    u = scale.normalize(_distortion([0.5, 1 / 1.4, 1.0, 1.4, 2.0, 4.0]))
    np.testing.assert_allclose(u[[0, 2, 4, 5]], [0.0, 0.5, 1.0, 1.0])
    assert u[1] < 0.5 < u[3]
    assert u[1] == pytest.approx(1 - u[3], abs=1e-12)  # shrinking by 1.4 is as far from 1 as growing by 1.4
    assert scale.value_range() == (0.5, 2.0)
    colors = scale.colors(_distortion([0.5, 1.0, 2.0, -0.35]), 4)
    assert tuple(colors[3]) == INVERTED_RGB
    assert colors[1].min() > 230, "area ratio 1 is the neutral middle of the diverging scale"
    assert colors[0][0] > colors[0][2] and colors[2][2] > colors[2][0], "shrink and grow get opposite hues"


def test_one_table_for_the_canvas_and_the_exports():
    for color in MEASURES:
        fine, coarse = color_table(color, 256), color_table(color, LEVELS)
        assert tuple(fine[-1, :3]) == tuple(coarse[-1, :3]) == INVERTED_RGB
        np.testing.assert_array_equal(fine[0], coarse[0])
        np.testing.assert_array_equal(fine[-2], coarse[-2])
    assert render.ColorScale is ColorScale and render.INVERTED_COLOR == INVERTED_RGB


def test_the_apps_scale_is_the_exports_scale(man, tmp_path, monkeypatch):
    """The app's colour bar and an export of the same frames have one range (was 0-0.52 against 0-0.407)."""
    from shapeinterp.app.export import run as export_run
    used = []
    real = export_run.FrameRenderer

    def spy(*args, **kwargs):
        used.append(kwargs["scale"])
        return real(*args, **kwargs)

    monkeypatch.setattr(export_run, "FrameRenderer", spy)
    samples = summary_samples(man.mesh.n_faces)
    state = AppState(man, *default_files(), frames=samples)  # the export's frames are the summary's times
    app_scale = state.color_scale()
    job = state.export_job(tmp_path / "a.gif", "gif", "both", 10, (48, 48), False)
    assert job.scale == app_scale
    export_animation(job)
    export_animation(dataclasses.replace(job, scale=None, out=tmp_path / "b.gif"))  # the CLI's way: fitted to its frames
    assert used[0] == app_scale
    # the CLI's frames come from the two-pose interpolators, the app's from its two-key sequence (equal to 1e-12)
    assert used[1].color == app_scale.color and used[1].clipped == app_scale.clipped
    assert used[1].extent == pytest.approx(app_scale.extent, rel=1e-12)
    assert app_scale.extent > 0.3 and app_scale.clipped  # the 99th percentile, the outliers above it


def test_canvas_levels_match_export_colors(man):
    state = AppState(man, *default_files())
    state.playback.set_t(0.6)
    scale = state.color_scale()
    d = state.frame().distortion
    canvas = color_table(scale.color, LEVELS)[scale.levels(d, LEVELS), :3].astype(int)
    export = scale.colors(d, state.n_faces).astype(int)
    step = np.abs(np.diff(color_table(scale.color, LEVELS)[:-1, :3].astype(int), axis=0)).max()
    assert np.abs(canvas - export).max() <= step


def test_coarse_to_fine_covers_every_index_once():
    for n in (2, 3, 11, 12, 101):
        rounds = coarse_to_fine(n)
        flat = [i for r in rounds for i in r]
        assert sorted(flat) == list(range(n))
        assert set(rounds[0]) >= {0, n - 1}


def test_summary_fills_in_round_by_round(man):
    state = AppState(man, *default_files())
    seen = []
    task = SummaryTask(background=False, on_done=lambda: seen.append(task.progress()))
    task.start({"linear": state.linear, "arap": state.arap}, 21)
    assert not seen, "not in the background: computed when first asked for"
    assert task.result() is not None
    done = [p.done for p in seen]
    assert done == sorted(done) and done[0] < 21 and done[-1] == 21 and len(done) == len(coarse_to_fine(21))
    first = seen[0].summaries["arap"]
    assert first.t[0] == 0.0 and first.t[-1] == 1.0, "the first round spans all of t"
    assert not seen[0].complete and seen[-1].complete
    full = state.arap.distortion_summary(21)
    np.testing.assert_allclose(task.result()["arap"].max["deviation"], full.max["deviation"], rtol=1e-12, atol=1e-15)


def test_noise_is_drawn_as_the_ideal():
    np.testing.assert_array_equal(denoised([8e-11, -3e-10, 1e-3], 0.0, 1e-9), [0.0, 0.0, 1e-3])
    np.testing.assert_array_equal(denoised([1 + 1e-12, 1.5, np.inf], 1.0, 1e-9), [1.0, 1.5, np.inf])

"""Exports compute their frames in blocks ahead of the writer (app/export/blocks.py)."""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest

from shapeinterp.app.export import ExportCancelled, ExportJob, export_animation
from shapeinterp.app.export.blocks import AHEAD, frame_stream
from shapeinterp.core import ArrayError, ARAPInterpolator, LinearInterpolator
from shapeinterp.core.arap_system import FRAME_BLOCK


def _job(man, out, **options):
    options.setdefault("frames", 2 * FRAME_BLOCK + 3)
    options.setdefault("size", (120, 90))
    return ExportJob(mesh=man.mesh, Q=man.pose.positions, out=out, **options)


def _producers():
    return [t for t in threading.enumerate() if t.name == "export-frames"]


@pytest.mark.parametrize("method", ["arap", "linear"])
def test_blocked_export_writes_the_frames_of_one_at_a_time(man, tmp_path, method):
    blocked = json.loads(export_animation(_job(man, tmp_path / "a.json", format="json", method=method,
                                               anchor="centroid")).read_text())
    alone = json.loads(export_animation(_job(man, tmp_path / "b.json", format="json", method=method,
                                             anchor="centroid"), blocked=False).read_text())
    assert [f["t"] for f in blocked["frames"]] == [f["t"] for f in alone["frames"]]
    for a, b in zip(blocked["frames"], alone["frames"]):
        assert a["vertices"] == b["vertices"]  # SuperLU (a small mesh) solves many columns as it solves one
    assert _producers() == []


def test_stream_keeps_order_and_pairs_each_method(man):
    P, Q, F = man.mesh.vertices, man.pose.positions, man.mesh.faces
    interps = [LinearInterpolator(P, Q, F), ARAPInterpolator(P, Q, F, solver="cholespy")]
    times = list(np.linspace(0.0, 1.0, 3 * FRAME_BLOCK + 1))
    seen = list(frame_stream(interps, times, panels=True))
    assert [t for t, _ in seen] == times
    for t, (lin, arap) in seen:
        assert (lin.label, arap.label) == ("linear", "ARAP")
        assert np.array_equal(lin.vertices, interps[0].at(t))
        assert np.abs(arap.vertices - interps[1].at(t)).max() <= 1e-12
        assert np.array_equal(arap.distortion.inverted, interps[1].distortion(interps[1].at(t), t).inverted)
    assert _producers() == []


def test_producer_stays_a_few_blocks_ahead_and_stops_with_the_reader(man):
    P, Q, F = man.mesh.vertices, man.pose.positions, man.mesh.faces
    calls = []

    class Counting(LinearInterpolator):
        def frames(self, times):
            calls.append(len(times))
            return super().frames(times)

    stream = frame_stream([Counting(P, Q, F)], np.linspace(0, 1, 20 * FRAME_BLOCK))
    next(stream)
    # the reader holds one block, AHEAD wait in the queue, the producer may hold one more
    pause = threading.Event()
    for _ in range(3000):  # at most 30 s, for the producer to fill the queue
        if len(calls) >= AHEAD + 1:
            break
        pause.wait(0.01)
    assert AHEAD + 1 <= len(calls) <= AHEAD + 2
    stream.close()
    assert _producers() == []
    assert len(calls) <= AHEAD + 2


def test_an_error_of_the_producer_is_raised_at_its_block(man):
    P, Q, F = man.mesh.vertices, man.pose.positions, man.mesh.faces
    lin = LinearInterpolator(P, Q, F)
    times = [0.1] * FRAME_BLOCK + [float("nan")]
    stream = frame_stream([lin], times)
    assert len([next(stream) for _ in range(FRAME_BLOCK)]) == FRAME_BLOCK
    with pytest.raises(ArrayError, match="finite"):
        next(stream)
    assert _producers() == []


@pytest.mark.parametrize("fmt,name", [("png", "pngs"), ("mp4", "a.mp4"), ("json", "a.json")])
def test_cancelled_blocked_export_leaves_no_producer(man, tmp_path, fmt, name):
    polls = []

    def cancelled():
        polls.append(1)
        return len(polls) > 6

    with pytest.raises(ExportCancelled):
        export_animation(_job(man, tmp_path / name, format=fmt, frames=8 * FRAME_BLOCK), cancelled=cancelled)
    assert list(tmp_path.iterdir()) == []
    assert _producers() == []

"""One interpolator shared by several threads, as the app shares one between its
GUI thread and its background summary thread.

The threads run for real; the interpreter's switch interval is made tiny so
that they interleave at almost every bytecode, and the tests wait on joins,
barriers and events, never on sleeps (so a loaded machine only slows them).
"""

from __future__ import annotations

import sys
import threading

import numpy as np
import pytest

import shapeinterp.core.arap_system as arap_system
import shapeinterp.core.interpolate as ci
from shapeinterp.core import ARAPInterpolator, LinearInterpolator
from shapeinterp.core.geometry import rotation_matrices

pytestmark = pytest.mark.timeout(240)

TIMES = (0.2, 0.55, 0.9, 1.3)


def bent_grid(k=10):
    xs, ys = np.meshgrid(np.arange(k + 1.0), np.arange(3.0 * k + 1))
    V = np.stack([xs.ravel(), ys.ravel()], 1)
    idx = np.arange(V.shape[0]).reshape(3 * k + 1, k + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    angle = np.radians(150.0) * V[:, 1] / V[:, 1].max()  # bend along the strip
    R = rotation_matrices(angle)
    Q = np.einsum("nij,nj->ni", R, V - [0.0, 0.0]) * [1.2, 0.9] + [3.0, 1.0]
    return V, Q, F


@pytest.fixture(autouse=True)
def tiny_switch_interval():
    before = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    yield
    sys.setswitchinterval(before)


def run_together(*targets):
    """Start one thread per target at once (a barrier), join them, re-raise their errors."""
    barrier = threading.Barrier(len(targets))
    errors = []

    def wrap(target):
        def run():
            try:
                barrier.wait()
                target()
            except BaseException as exc:  # noqa: BLE001  (handed to the test thread)
                errors.append(exc)
                barrier.abort()
        return run

    threads = [threading.Thread(target=wrap(t), daemon=True) for t in targets]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(200)
        assert not thread.is_alive(), "a thread did not finish"
    if errors:
        raise errors[0]


def same(X, Y):
    return X.shape == Y.shape and np.allclose(X, Y, rtol=0, atol=1e-12 * max(1.0, np.abs(Y).max()))


# --- (a) frames while another thread flips the anchor ---------------------------------------

@pytest.mark.parametrize("anchors", [(0, "centroid"), (5, 300)])
@pytest.mark.parametrize("threads", [1, 2])
def test_every_frame_uses_wholly_one_anchor_while_another_thread_flips_it(anchors, threads):
    V, Q, F = bent_grid()
    arap = ARAPInterpolator(V, Q, F, anchor=anchors[0], threads=threads)
    refs = {a: {t: ARAPInterpolator(V, Q, F, anchor=a, threads=1).at(t) for t in TIMES} for a in anchors}
    assert not same(refs[anchors[0]][TIMES[0]], refs[anchors[1]][TIMES[0]])  # the two really differ
    frames, flips = [], [0]
    done = threading.Event()

    def draw():
        # 400 frames, and on until both anchors have shown (waits on state, not on how a busy machine
        # happens to schedule the two threads: with the flipper starved, 400 frames could all use one)
        try:
            seen, i = set(), 0
            while i < 400 or (len(seen) < 2 and i < 40_000):
                t = TIMES[i % len(TIMES)]
                X = arap.at(t)
                frames.append((t, X))
                seen.update(a for a in anchors if same(X, refs[a][t]))
                i += 1
        finally:
            done.set()

    def flip():
        while not done.is_set() or flips[0] < 50:
            arap.set_anchor(anchors[(flips[0] + 1) % 2])
            flips[0] += 1

    run_together(draw, flip)
    torn = [t for t, X in frames if not any(same(X, refs[a][t]) for a in anchors)]
    assert not torn, f"{len(torn)} of {len(frames)} frames mixed the two anchors ({flips[0]} flips)"
    used = {a for t, X in frames for a in anchors if same(X, refs[a][t])}
    assert used == set(anchors), "the flips never showed in the frames"


# --- (b), (c) summaries while another thread draws frames --------------------------------------

@pytest.mark.parametrize("make", [
    lambda V, Q, F: LinearInterpolator(V, Q, F),
    lambda V, Q, F: ARAPInterpolator(V, Q, F, anchor="centroid", threads=1),
    lambda V, Q, F: ARAPInterpolator(V, Q, F, anchor="centroid", threads=2),
    lambda V, Q, F: ARAPInterpolator(V, Q, F, anchor=7, solver="cholespy", threads=2),
], ids=["linear", "arap", "arap-threads2", "arap-cholespy-threads2"])
def test_summary_in_one_thread_and_frames_in_another_give_the_single_threaded_results(make):
    V, Q, F = bent_grid()
    alone = make(V, Q, F)
    summary_alone = alone.distortion_summary(21)
    frames_alone = {t: alone.at(t) for t in TIMES}
    dist_alone = {t: alone.distortion(frames_alone[t], t).deviation for t in TIMES}

    shared = make(V, Q, F)  # fresh: its lazily built parts are built while both threads run
    summaries, frames = [], []

    def summarize():
        for _ in range(3):
            summaries.append(shared.distortion_summary(21))

    def draw():
        for i in range(60):
            t = TIMES[i % len(TIMES)]
            X = shared.at(t)
            frames.append((t, X, shared.distortion(X, t).deviation))

    run_together(summarize, draw)
    for summary in summaries:
        np.testing.assert_array_equal(summary.t, summary_alone.t)
        for name in summary_alone.max:
            np.testing.assert_allclose(summary.max[name], summary_alone.max[name], rtol=1e-12, atol=1e-15)
            np.testing.assert_allclose(summary.mean[name], summary_alone.mean[name], rtol=1e-12, atol=1e-15)
    for t, X, deviation in frames:
        assert same(X, frames_alone[t])
        np.testing.assert_allclose(deviation, dist_alone[t], rtol=1e-12, atol=1e-15)


# --- lazily built parts are built once ---------------------------------------------------------

def count_calls(monkeypatch, name, module=ci):
    """Replace ``<module>.<name>`` (``core.interpolate`` by default) by a wrapper; returns the list it appends a call to."""
    calls, real = [], getattr(module, name)

    def counting(*args, **kwargs):
        calls.append(threading.get_ident())
        return real(*args, **kwargs)

    monkeypatch.setattr(module, name, counting)
    return calls


def test_the_ideal_maps_of_a_shared_linear_interpolator_are_built_once(monkeypatch):
    V, Q, F = bent_grid(12)
    built = count_calls(monkeypatch, "IdealMaps")
    lin = LinearInterpolator(V, Q, F)
    seen = []
    run_together(*[lambda: seen.append(lin.ideal) for _ in range(4)])
    assert len(built) == 1 and len(seen) == 4 and all(ideal is seen[0] for ideal in seen)


def test_the_helper_thread_of_a_shared_interpolator_is_made_once(monkeypatch):
    V, Q, F = bent_grid()
    made = count_calls(monkeypatch, "ThreadPoolExecutor", arap_system)
    expected = ARAPInterpolator(V, Q, F, threads=1).at(0.5)
    for _ in range(10):  # each a fresh interpolator, whose first frames are drawn by six threads at once
        made.clear()
        arap = ARAPInterpolator(V, Q, F, threads=2)
        frames = []
        run_together(*[lambda: frames.append(arap.at(0.5)) for _ in range(6)])
        assert len(made) == 1
        assert len(frames) == 6 and all(same(X, expected) for X in frames)

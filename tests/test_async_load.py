"""Opening files in the background (``AppState(background=True)``, as the window does).

The reading and building happen off the calling thread while the document
shown stays current and usable; :meth:`AppState.poll_load` shows the new
one; errors keep the old; a second open replaces the pending one; Esc
forgets it; changes made meanwhile are asked about before they go.
"""

from __future__ import annotations

import threading
from types import SimpleNamespace

import numpy as np
import pytest

from shapeinterp.app import state_files
from shapeinterp.app.autosave import Autosaver, find_recoverable
from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.loading_task import WORKER_SOLVER
from shapeinterp.app.state import AppState
from tests.support.states import as_if_killed

WAIT_S = 30.0


@pytest.fixture
def app_state(man):
    mesh_path, pose_path = default_files()
    return AppState(man, mesh_path, pose_path, background=True)


class Gate:
    """Wraps a reading function so it waits for :meth:`release`, recording the threads it ran in."""

    def __init__(self, monkeypatch, name):
        self.real = getattr(state_files, name)
        self.open = threading.Event()
        self.entered = threading.Event()
        self.threads = []
        monkeypatch.setattr(state_files, name, self)

    def __call__(self, *args, **kwargs):
        self.threads.append(threading.get_ident())
        self.entered.set()
        assert self.open.wait(WAIT_S), "the test never released the loader"
        return self.real(*args, **kwargs)

    def release(self):
        self.open.set()


def _finish(state):
    """Wait for the background load, then show it as the view's loop would; returns poll_load's answer."""
    assert state.load_task is not None
    assert state.load_task.wait(WAIT_S)
    return state.poll_load()


def test_a_mesh_loads_off_the_calling_thread_while_the_old_document_stays_usable(app_state, assets_dir,
                                                                                  monkeypatch):
    gate = Gate(monkeypatch, "load_mesh")
    old = app_state.document
    assert app_state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert gate.entered.wait(WAIT_S)
    assert gate.threads and gate.threads[0] != threading.get_ident()
    assert app_state.loading == "bar.obj" and app_state.status_message == "loading bar.obj..."
    assert app_state.document is old and not app_state.poll_load()  # not built yet: nothing changes
    app_state.set_linear()  # the old document is fully usable meanwhile
    app_state.playback.set_t(0.5)
    assert app_state.frame().X.shape == old.mesh.vertices.shape
    gate.release()
    assert _finish(app_state)
    assert app_state.document is not old and app_state.mesh_path.endswith("bar.obj")
    assert app_state.loading is None and app_state.status_message == "" and app_state.error is None
    assert app_state.frame().X.shape == app_state.mesh.vertices.shape
    assert not app_state.poll_load()  # shown once


def test_a_scene_loads_in_the_background_and_opens_at_its_start(app_state, assets_dir, monkeypatch):
    gate = Gate(monkeypatch, "read_scene")
    app_state.playback.set_t(0.7)
    assert app_state.open_scene(assets_dir / "wave.json")
    assert gate.entered.wait(WAIT_S) and app_state.loading == "wave.json"
    assert app_state.document.path is None and app_state.playback.t == 0.7
    gate.release()
    assert _finish(app_state)
    assert app_state.document.path.endswith("wave.json") and app_state.playback.t == 0.0
    assert len(app_state.seq.keys) > 2


def test_an_error_keeps_the_old_document_and_says_the_readers_message(app_state, tmp_path):
    app_state.set_anchor(9)
    app_state._notice_text("a notice from before")
    old, Q = app_state.document, app_state.Q.copy()
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
    assert app_state.load_files(bad, default_files()[1])  # started: the error comes when it is read
    assert not _finish(app_state)
    assert str(bad) in app_state.error and ":4:" in app_state.error
    assert app_state.document is old and app_state.anchor == 9
    np.testing.assert_array_equal(app_state.Q, Q)
    assert app_state.loading is None and app_state.status_message == "a notice from before"


def test_the_readers_message_is_the_same_as_when_loading_at_once(man, tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    at_once = AppState(man, *default_files())
    assert not at_once.load_files(bad, default_files()[1])
    beside = AppState(man, *default_files(), background=True)
    beside.load_files(bad, default_files()[1])
    _finish(beside)
    assert beside.error == at_once.error


def test_a_second_open_replaces_the_pending_one(app_state, assets_dir, monkeypatch):
    gate = Gate(monkeypatch, "load_mesh")
    assert app_state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert gate.entered.wait(WAIT_S)
    first = app_state.load_task
    assert app_state.open_scene(assets_dir / "wave.json")  # not gated: builds while the first waits
    assert app_state.loading == "wave.json"
    assert _finish(app_state)
    assert app_state.document.path.endswith("wave.json")
    gate.release()
    assert first.wait(WAIT_S)
    assert not app_state.poll_load()  # the first one's document is dropped
    assert app_state.document.path.endswith("wave.json") and app_state.loading is None


def test_esc_forgets_a_pending_load(app_state, assets_dir, monkeypatch):
    gate = Gate(monkeypatch, "load_mesh")
    old = app_state.document
    app_state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    task = app_state.load_task
    app_state.key_down("escape")
    app_state.key_up("escape")
    assert app_state.loading is None and app_state.status_message == ""
    gate.release()
    assert task.wait(WAIT_S)
    assert not app_state.poll_load() and app_state.document is old


def test_changes_made_while_it_loads_are_asked_about_before_they_go(app_state, assets_dir, monkeypatch):
    gate = Gate(monkeypatch, "load_mesh")
    old = app_state.document
    app_state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    app_state.set_anchor(9)  # an edit of the document shown, made while the next one loads
    assert app_state.modified
    gate.release()
    assert not _finish(app_state)
    assert app_state.prompt is not None and app_state.document is old
    assert app_state.answer_prompt("discard")
    assert app_state.mesh_path.endswith("bar.obj")


def test_the_question_before_unsaved_work_goes_comes_before_the_load(app_state, assets_dir, monkeypatch):
    gate = Gate(monkeypatch, "read_scene")
    gate.release()
    app_state.set_anchor(9)
    app_state.recent = None
    assert not app_state.request_open("scene")  # asks first, nothing loads
    assert app_state.prompt is not None and app_state.load_task is None
    app_state.answer_prompt("discard")  # the dialog is asked for; the file chosen in it loads
    assert app_state.open_requested == "scene" and not gate.threads


def test_an_autosave_recovered_in_the_background_is_unsaved_work(tmp_path, man):
    root = tmp_path / "autosave"
    first = AppState(man, *default_files(), autosaver=Autosaver(root))
    first.set_anchor(9)
    first.poll_autosave()
    dead = as_if_killed(first)
    second = AppState(man, *default_files(), background=True, autosaver=Autosaver(root))
    second.offer_recovery(find_recoverable(root)[0])
    assert second.recover() and second.loading is not None
    assert not second.modified and dead.exists()  # nothing recovered yet, nothing deleted
    assert _finish(second)
    assert second.modified and second.anchor == 9 and second.status_message.startswith("recovered")
    assert not dead.exists() and "*" in second.title()


def test_headless_loads_stay_at_once(state, assets_dir):
    assert state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert state.loading is None and state.mesh_path.endswith("bar.obj")


def test_what_the_first_frame_needs_is_computed_in_the_worker(app_state, assets_dir):
    app_state.set_linear()
    app_state.playback.set_t(0.25)
    app_state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert _finish(app_state)
    warmed = app_state.derived.solves
    assert warmed == 1  # the frame shown, solved beside the window with its distortion
    X = app_state.frame().X
    app_state.bounds(), app_state.end_inverted(), app_state.inverted_faces()
    assert app_state.derived.solves == warmed  # nothing solved again in the loop's thread
    at_once = AppState(load_input(assets_dir / "bar.obj", assets_dir / "bar_bent.txt", interface="app"),
                       assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    at_once.set_linear()
    at_once.playback.set_t(0.25)
    np.testing.assert_array_equal(X, at_once.frame().X)
    for mine, theirs in zip(app_state.bounds(), at_once.bounds()):
        np.testing.assert_array_equal(mine, theirs)
    assert app_state.end_inverted() == at_once.end_inverted()


def test_a_document_built_beside_the_window_factors_without_holding_the_lock(app_state, state, assets_dir):
    """cholespy holds the GIL while it factors (a stall of the window); SuperLU lets the loop run."""
    app_state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert _finish(app_state)
    assert app_state.document.seq.arap.solver == WORKER_SOLVER == "splu-symmetric"
    app_state.open_scene(assets_dir / "wave.json")
    assert _finish(app_state)
    assert app_state.document.seq.arap.solver == WORKER_SOLVER
    assert state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert state.document.seq.arap.solver == "auto"  # headless: at once, the fastest solves


def test_the_views_prepare_the_new_mesh_in_the_worker(app_state, assets_dir):
    from shapeinterp.app.gui.canvas import MeshCanvas
    from shapeinterp.app.gui.canvas_math import wire_trails

    seen = []
    canvas = SimpleNamespace(wire_budget=10**6, _trails_of=MeshCanvas._trails_of)
    app_state.prepare.append(lambda document, derived: seen.append((threading.get_ident(), document, derived)))
    app_state.prepare.append(lambda document, derived: MeshCanvas.prepare(canvas, document, derived))
    app_state.load_files(assets_dir / "bar.obj", assets_dir / "bar_bent.txt")
    assert _finish(app_state)
    [(thread, document, derived)] = seen
    assert thread != threading.get_ident()
    assert document is app_state.document and derived is app_state.derived
    mesh = document.mesh
    assert "edge_table" in vars(mesh)  # the outline's and wireframe's edges, computed there too
    kept = derived.value("wire_trails", mesh, lambda: pytest.fail("the wireframe was not prepared"))
    for mine, theirs in zip(kept, wire_trails(mesh)):
        np.testing.assert_array_equal(mine, theirs)

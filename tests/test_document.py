"""The document and its commands: every edit undoable, "modified" from one place, one derived cache."""

from __future__ import annotations

import numpy as np
import pytest

from shapeinterp.app.commands import EditSequence, SetAnchor, edit_sequence, set_anchor
from shapeinterp.app.document import Document
from shapeinterp.app.frames import DerivedCache, Frame
from shapeinterp.app.history import History
from shapeinterp.app.sequence import Sequence
from shapeinterp.core import AnchorError
from tests.support.states import square


class Counter:
    """A command on a list: appends on do, pops on undo."""

    def __init__(self, log, value):
        self.log, self.value, self.label = log, value, f"add {value}"

    def do(self):
        self.log.append(self.value)

    def undo(self):
        assert self.log.pop() == self.value


# ---------------------------------------------------------------------- history


def test_push_does_undo_takes_back_redo_does_again():
    log, history = [], History()
    history.push(Counter(log, 1))
    history.push(Counter(log, 2))
    assert log == [1, 2] and history.can_undo and not history.can_redo
    assert history.undo().value == 2 and log == [1]
    assert history.redo().value == 2 and log == [1, 2]
    assert history.undo() and history.undo() and history.undo() is None and log == []
    assert history.redo() and log == [1]


def test_a_new_edit_after_an_undo_clears_the_redo_stack():
    log, history = [], History()
    history.push(Counter(log, 1))
    history.undo()
    history.push(Counter(log, 2))
    assert not history.can_redo and history.redo() is None and log == [2]


def test_done_commands_are_recorded_without_being_done_again():
    log, history = [5], History()
    history.push(Counter(log, 5), done=True)
    assert log == [5]
    history.undo()
    assert log == []


def test_the_limit_forgets_the_oldest_steps():
    log, history = [], History(limit=2)
    for v in (1, 2, 3):
        history.push(Counter(log, v))
    assert history.undo() and history.undo() and history.undo() is None
    assert log == [1]


def test_modified_follows_the_state_whatever_the_path_back():
    log, history = [], History()
    assert not history.modified
    history.push(Counter(log, 1))
    assert history.modified
    history.undo()
    assert not history.modified  # back where it was saved
    history.push(Counter(log, 2))
    history.mark_saved()
    assert not history.modified
    history.undo()
    assert history.modified
    history.redo()
    assert not history.modified
    history.push(Counter(log, 3))
    history.undo()
    history.push(Counter(log, 4))  # another branch: not the saved state even at the same depth
    assert history.modified
    history.mark_unsaved()
    history.undo()
    assert history.modified


def test_states_are_new_for_new_edits_and_old_for_undo():
    log, history = [], History()
    s0 = history.state
    history.push(Counter(log, 1))
    s1 = history.state
    history.undo()
    assert history.state == s0
    history.push(Counter(log, 2))
    assert history.state not in (s0, s1)
    history.clear()
    assert not history.can_undo and not history.modified


# ---------------------------------------------------------------------- document and commands


@pytest.fixture
def doc():
    mesh, Q = square(3)
    return Document(Sequence.two_pose(mesh, Q, "grid.txt"), "grid.obj", "grid.txt")


def test_an_edit_of_the_keys_is_one_undoable_command(doc):
    before = doc.seq
    doc.apply(edit_sequence(doc, "move key 2", lambda seq: seq.with_key_time(1, 2.0)))
    assert doc.seq.times == (0.0, 2.0) and doc.modified
    assert doc.undo().label == "move key 2"
    assert doc.seq is before and not doc.modified
    doc.redo()
    assert doc.seq.times == (0.0, 2.0)


def test_a_refused_edit_changes_nothing(doc):
    before, state = doc.seq, doc.revision
    with pytest.raises(Exception, match="at least two keys"):
        doc.apply(edit_sequence(doc, "delete key 1", lambda seq: seq.without_key(0)))
    assert doc.seq is before and doc.revision == state and not doc.history.can_undo


def test_an_anchor_change_is_undoable_and_canonical(doc):
    command = set_anchor(doc, np.int64(4), "anchor 4")
    assert isinstance(command, SetAnchor) and command.after == 4 and type(command.after) is int
    doc.apply(command)
    assert doc.anchor == 4
    assert set_anchor(doc, 4, "again") is None  # no step for the anchor it is
    doc.undo()
    assert doc.anchor == 0
    with pytest.raises(AnchorError):
        set_anchor(doc, 10_000, "outside")
    assert doc.anchor == 0


def test_anchor_and_key_edits_undo_in_order(doc):
    doc.apply(set_anchor(doc, 4, "anchor"))
    doc.apply(edit_sequence(doc, "easing", lambda seq: seq.with_easing(0, "ease-in")))
    assert doc.anchor == 4 and doc.seq.keys[0].easing.spec == [0.42, 0.0, 1.0, 1.0]
    assert isinstance(doc.undo(), EditSequence) and doc.anchor == 4
    assert isinstance(doc.undo(), SetAnchor) and doc.anchor == 0
    doc.redo()
    doc.redo()
    assert doc.anchor == 4 and doc.seq.keys[0].easing.spec == [0.42, 0.0, 1.0, 1.0]


def test_saving_marks_the_document_unmodified(doc, tmp_path):
    doc.apply(edit_sequence(doc, "move", lambda seq: seq.with_key_time(1, 3.0)))
    doc.saved_as(tmp_path / "a.json", {})
    assert not doc.modified and doc.path == str(tmp_path / "a.json")
    doc.undo()
    assert doc.modified


# ---------------------------------------------------------------------- the derived cache


def frame(t):
    return Frame(t, "arap", np.zeros((1, 2)), lambda X: ("measured", t))


def test_frames_are_computed_once_per_key_and_the_oldest_go_first():
    cache = DerivedCache(capacity=2)
    a = cache.frame((0, "arap", 0.0, 0), lambda: frame(0.0))
    assert cache.frame((0, "arap", 0.0, 0), lambda: frame(9.0)) is a and cache.solves == 1
    cache.frame((0, "arap", 0.5, 0), lambda: frame(0.5))
    cache.frame((0, "arap", 0.0, 0), lambda: frame(9.0))  # used: now the newest
    cache.frame((0, "arap", 1.0, 0), lambda: frame(1.0))  # evicts t = 0.5
    assert cache.frame((0, "arap", 0.0, 0), lambda: frame(9.0)) is a
    assert cache.frame((0, "arap", 0.5, 0), lambda: frame(0.5)) is not None and cache.solves == 4


def test_a_new_revision_misses_and_values_keep_one_per_name():
    cache = DerivedCache()
    assert cache.value("box", (1, 0), lambda: "one") == "one"
    assert cache.value("box", (1, 0), lambda: "other") == "one"
    assert cache.value("box", (2, 0), lambda: "two") == "two"
    assert cache.value("path", (2, 0), lambda: "p") == "p" and cache.value("box", (2, 0), lambda: "x") == "two"


def test_distortion_is_measured_on_first_use_only():
    calls = []
    f = Frame(0.0, "arap", np.zeros((1, 2)), lambda X: calls.append(1) or "d")
    assert not calls
    assert f.distortion == "d" and f.distortion == "d" and calls == [1]


# ---------------------------------------------------------------------- through the app session


def test_every_key_edit_in_the_app_is_undoable_and_marks_the_title(small):
    state = small
    assert "*" not in state.title()
    assert state.set_key_easing("ease-in-out", 0)
    assert state.modified and " *" in state.title()
    assert state.undo_hint() == "undo: easing of key 1"
    state.playback.set_t(0.5)
    assert state.add_key_from_frame() and len(state.seq.keys) == 3
    assert state.undo() and len(state.seq.keys) == 2 and state.playback.t == 0.5
    assert state.redo_hint().startswith("redo: add key at 0.500 s")
    assert state.undo() and state.seq.keys[0].easing.name == "linear" and not state.modified


def test_the_frame_follows_undo_and_redo_and_reuses_old_frames(small):
    state = small
    state.playback.set_t(0.5)
    old = state.frame()
    assert state.set_key_time(2.0, 1)
    state.playback.set_t(0.5)
    moved = state.frame()
    assert moved is not old
    state.undo()
    state.playback.set_t(0.5)
    assert state.frame() is old  # the revision before the edit, found again
    np.testing.assert_array_equal(state.frame().X, state.arap.at(0.5))


def test_saving_in_the_app_clears_the_mark_and_undo_sets_it_again(small, tmp_path):
    state = small
    state.set_anchor(4)
    assert state.modified
    assert state.save_scene(tmp_path / "grid.json")
    assert not state.modified and "*" not in state.title()
    state.undo()
    assert state.modified and state.anchor == 0

"""Nothing is lost: the question before unsaved changes go, autosave within its interval, recovery."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shapeinterp.app.autosave import INFO, SCENE, Autosaver, find_recoverable
from shapeinterp.app.loading import default_files, loaded_from_arrays
from shapeinterp.app.state import AppState
from shapeinterp.core import load_pose, read_scene
from tests.support.states import as_if_killed, dead_folder, square


class Clock:
    """A monotonic clock the test moves by hand."""

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


@pytest.fixture
def clock():
    return Clock()


@pytest.fixture
def saving(tmp_path, clock):
    """A grid state whose autosaver writes into tmp_path/autosave, with a fake clock."""
    mesh, Q = square()
    saver = Autosaver(tmp_path / "autosave", interval=10.0, clock=clock)
    return AppState(loaded_from_arrays(mesh, Q), "grid.obj", "grid.txt", autosaver=saver)


# ---------------------------------------------------------------------- questions


def test_quit_without_changes_quits_at_once(state):
    assert state.quit() and state.quit_requested and state.prompt is None


def test_quit_with_changes_asks_and_cancel_keeps_everything(state):
    state.set_anchor(7)
    assert not state.quit() and not state.quit_requested
    assert state.prompt.action == "quit"
    assert state.prompt.text(state.document_name()) == "Save the changes to the animation before you quit?"
    assert not state.answer_prompt("cancel")
    assert state.prompt is None and not state.quit_requested and state.anchor == 7 and state.modified


def test_discard_goes_ahead_and_keys_answer_the_question(state):
    state.set_anchor(7)
    state.key_down("q")
    assert state.prompt is not None
    state.key_down("z")  # no other key acts while asking
    assert state.mode == "arap" and state.prompt is not None
    state.key_down("d")
    assert state.quit_requested and state.prompt is None


def test_escape_cancels_and_a_bad_answer_is_refused(state):
    state.set_anchor(7)
    state.quit()
    with pytest.raises(ValueError, match="answer must be one of save, discard, cancel; got 'maybe'"):
        state.answer_prompt("maybe")
    state.key_down("escape")
    assert state.prompt is None and not state.quit_requested


def test_save_answer_asks_for_a_name_then_goes_on_once_saved(small, tmp_path):
    small.set_anchor(4)
    small.request_open("scene")
    assert small.prompt.action == "open a scene" and small.open_requested is None
    assert not small.answer_prompt("save")
    assert small.open_requested == "save_scene"  # no scene file yet: Save as
    assert small.save_scene(tmp_path / "grid.json")
    assert small.open_requested == "scene" and not small.modified  # saved, then the dialog asked for


def test_a_cancelled_save_dialog_cancels_the_action(small, tmp_path):
    small.set_anchor(4)
    small.quit()
    small.answer_prompt("save")
    small.save_dialog_cancelled()
    assert small.save_scene(tmp_path / "later.json")  # a later save does not quit
    assert not small.quit_requested


def test_save_answer_with_a_scene_file_saves_and_quits(small, tmp_path):
    small.set_anchor(4)
    assert small.save_scene(tmp_path / "grid.json")
    small.set_anchor(5)
    small.key_down("q")
    small.key_down("return")
    assert small.quit_requested and not small.modified
    assert read_scene(tmp_path / "grid.json").anchor == 5


def test_files_that_replace_the_document_ask_and_others_do_not(small):
    small.set_anchor(4)
    for kind in ("mesh", "scene", "image", "pose"):  # "pose" replaces a two-pose document
        small.request_open(kind)
        assert small.prompt is not None, kind
        small.answer_prompt("cancel")
    small.request_open("key_pose")  # adds a key: an edit, no question
    assert small.prompt is None and small.open_requested == "key_pose"


# ---------------------------------------------------------------------- autosave


def test_autosave_writes_a_scene_within_its_interval_and_not_more_often(saving, clock, tmp_path):
    folder = saving.autosaver.folder
    assert not saving.poll_autosave() and not folder.exists()  # nothing unsaved
    saving.set_anchor(4)
    assert saving.poll_autosave() and read_scene(folder / SCENE).anchor == 4
    saving.set_anchor(5)
    clock.now += 9.9
    assert not saving.poll_autosave() and read_scene(folder / SCENE).anchor == 4  # at most every 10 s
    clock.now += 0.1
    assert saving.poll_autosave() and read_scene(folder / SCENE).anchor == 5  # and within 10 s of a change
    clock.now += 60
    assert not saving.poll_autosave()  # nothing new


def test_autosave_keeps_the_poses_made_in_the_app(saving):
    saving.playback.set_t(0.5)
    assert saving.add_key_from_frame()
    saving.poll_autosave()
    folder = saving.autosaver.folder
    info = json.loads((folder / INFO).read_text())
    assert info["keys"] == 3 and info["mesh_path"] == "grid.obj" and info["saved_path"] is None
    key = read_scene(folder / SCENE).keys[1]
    assert key.pose.parent == folder  # written beside the scene: the key has no file of its own
    np.testing.assert_array_equal(load_pose(key.pose, saving.mesh, "never").positions, saving.seq.keys[1].pose)


def test_a_save_or_undoing_every_change_removes_the_autosave(saving, clock, tmp_path):
    folder = saving.autosaver.folder
    saving.set_anchor(4)
    saving.poll_autosave()
    assert folder.exists()
    saving.undo()
    saving.poll_autosave()
    assert not folder.exists()
    saving.set_anchor(6)
    clock.now += 20
    saving.poll_autosave()
    assert saving.save_scene(tmp_path / "grid.json")
    saving.poll_autosave()
    assert not folder.exists()


def test_a_clean_close_removes_the_autosave(saving):
    saving.set_anchor(4)
    saving.poll_autosave()
    saving.close()
    assert not saving.autosaver.folder.exists()


def test_a_failing_autosave_says_so_once_and_keeps_working(saving, clock, tmp_path):
    root = saving.autosaver.folder.parent
    root.parent.mkdir(parents=True, exist_ok=True)
    root.write_text("a file where the folder should be")
    saving.set_anchor(4)
    assert not saving.poll_autosave()
    assert "autosave failed" in saving.status_message and saving.anchor == 4


def test_only_autosaves_of_apps_that_are_gone_are_recoverable(tmp_path, man):
    root = tmp_path / "autosave"
    live = Autosaver(root)  # this process: alive
    state = AppState(man, *default_files(), autosaver=live)
    state.set_anchor(9)
    state.poll_autosave()
    assert find_recoverable(root) == []
    dead = dead_folder(root)  # the folder of a process that is gone (no such PID runs)
    live.folder.rename(dead)
    found = find_recoverable(root)
    assert [r.folder for r in found] == [dead]
    assert found[0].keys == 2 and "man.obj + keyframe.txt, 2 keys" in found[0].describe()


def test_recovery_opens_the_autosave_as_unsaved_work_and_deletes_it(tmp_path, man):
    root = tmp_path / "autosave"
    first = AppState(man, *default_files(), autosaver=Autosaver(root))
    first.set_anchor(9)
    first.set_key_easing("ease-in-out", 0)
    first.poll_autosave()
    dead = as_if_killed(first)
    second = AppState(man, *default_files(), autosaver=Autosaver(root))
    second.offer_recovery(find_recoverable(root)[0])
    second.key_down("z")  # keys answer the offer only
    assert second.mode == "arap"
    second.key_down("r")
    assert second.recovery is None and second.anchor == 9 and second.modified
    assert second.seq.keys[0].easing.spec == first.seq.keys[0].easing.spec
    assert second.mesh_path == first.mesh_path and second.pose_path == first.pose_path
    assert not dead.exists()
    assert "*" in second.title()


def test_a_discarded_recovery_is_deleted(tmp_path, man):
    root = tmp_path / "autosave"
    first = AppState(man, *default_files(), autosaver=Autosaver(root))
    first.set_anchor(9)
    first.poll_autosave()
    dead = as_if_killed(first)
    second = AppState(man, *default_files())
    second.offer_recovery(find_recoverable(root)[0])
    second.key_down("d")
    assert second.recovery is None and not dead.exists() and second.anchor == 0


def test_a_modifier_still_held_from_the_chord_does_not_lose_the_answer(state):
    state.set_anchor(7)
    state.key_down("ctrl+o")
    assert state.prompt is not None
    state.key_down("ctrl+d")  # Ctrl released a moment after d was pressed
    assert state.prompt is None and state.open_requested == "mesh"

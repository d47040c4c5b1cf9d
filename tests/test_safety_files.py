"""Saving and recovering keep every file a scene names: undo never moves the save target, keys keep their
pose files, a recovered autosave names no file of its folder, a missing picture does not stop autosave."""
import shutil
from pathlib import Path

import numpy as np

from shapeinterp.app.autosave import Autosaver, find_recoverable
from shapeinterp.app.loading import loaded_from_arrays
from shapeinterp.app.state import AppState
from shapeinterp.core import read_scene, write_mesh, write_pose
from tests.support.paths import ASSETS
from tests.support.states import as_if_killed, square


def make_state(tmp_path, autosaver=None):
    mesh, Q = square()
    if not (tmp_path / "grid.obj").exists():
        write_mesh(tmp_path / "grid.obj", mesh)
        write_pose(tmp_path / "grid.txt", Q)
    return AppState(loaded_from_arrays(mesh, Q), str(tmp_path / "grid.obj"), str(tmp_path / "grid.txt"),
                    autosaver=autosaver)


def test_save_target_survives_undo_redo(tmp_path):
    s = make_state(tmp_path)
    s.set_key_easing("ease-in-out", 0)            # edit 1
    assert s.save_scene(tmp_path / "a.json")
    assert s.document.path == str(tmp_path / "a.json") and not s.modified
    s.undo()
    s.redo()
    assert not s.modified                         # back at the saved state
    # expected: still saved to a.json, a Ctrl+S writes there
    assert s.document.path == str(tmp_path / "a.json"), s.document.path


def test_save_as_then_undo_saves_to_new_file(tmp_path):
    s = make_state(tmp_path)
    s.set_key_easing("ease-in-out", 0)
    assert s.save_scene(tmp_path / "a.json")
    s.set_key_easing("ease-in", 0)
    assert s.save_scene(tmp_path / "b.json")      # Save as b.json
    s.undo()                                      # back to what a.json... and b.json's previous state
    assert s.document.path == str(tmp_path / "b.json"), s.document.path


def test_recovered_key_made_in_app_is_saved_with_its_pose(tmp_path):
    root = tmp_path / "autosave"
    first = make_state(tmp_path, Autosaver(root))
    first.playback.set_t(0.5)
    assert first.add_key_from_frame()                 # a key made in the app: no pose file
    assert first.poll_autosave()
    as_if_killed(first)
    second = make_state(tmp_path, Autosaver(root))
    second.offer_recovery(find_recoverable(root)[0])
    assert second.recover()
    assert second.save_scene(tmp_path / "mine.json")
    scene = read_scene(tmp_path / "mine.json")
    for key in scene.keys:
        if key.pose is not None:
            assert Path(key.pose).is_file(), f"saved scene names a pose file that does not exist: {key.pose}"
    # and it opens again
    third = make_state(tmp_path)
    assert third.open_scene(tmp_path / "mine.json"), third.error


def test_recovery_does_not_put_the_autosave_into_recent_files(tmp_path):
    from shapeinterp.app.recent import RecentFiles
    root = tmp_path / "autosave"
    first = make_state(tmp_path, Autosaver(root))
    first.set_anchor(4)
    assert first.poll_autosave()
    as_if_killed(first)
    second = make_state(tmp_path, Autosaver(root))
    second.recent = RecentFiles(tmp_path / "recent.json")
    second.offer_recovery(find_recoverable(root)[0])
    assert second.recover()
    entries = second.recent.entries
    assert not any(str(root) in e[0] for e in entries), entries


def test_recovered_textured_scene_saves_a_texture_that_exists(tmp_path):
    root = tmp_path / "autosave"
    first = make_state(tmp_path, Autosaver(root))
    assert first.open_scene(_textured(tmp_path)), first.error
    first.set_anchor(5)
    assert first.poll_autosave()
    as_if_killed(first)
    second = make_state(tmp_path, Autosaver(root))
    second.offer_recovery(find_recoverable(root)[0])
    assert second.recover()
    assert second.save_scene()
    scene = read_scene(tmp_path / "man_textured.json")
    assert scene.image is None or Path(scene.image).is_file(), scene.image
    third = make_state(tmp_path)
    assert third.open_scene(tmp_path / "man_textured.json"), third.error
    assert third.texture() is not None, third.status_message


def test_a_failed_save_as_from_the_question_does_not_quit_on_a_later_save(tmp_path):
    s = make_state(tmp_path)
    s.set_anchor(4)
    s.quit()
    assert s.prompt is not None
    s.answer_prompt("save")                        # no scene file: the Save as dialog opens
    assert s.open_requested == "save_scene"
    s.open_requested = None
    assert not s.save_scene(tmp_path / "no" / "such" / "dir" / "x.json")   # the chosen place fails
    assert not s.quit_requested
    # the user gives up on quitting, keeps working, later saves with Ctrl+S / Save as
    s.set_anchor(5)
    assert s.save_scene(tmp_path / "later.json")
    assert not s.quit_requested, "a save long after the failed one quit the app"


def _textured(tmp_path):
    """The bundled textured man's scene, mesh, picture and poses copied into ``tmp_path``; its scene file."""
    for name in ("man_textured.json", "man_textured.obj", "man_textured.mtl", "man_textured.png",
                 "man_textured_key1.txt", "man_textured_key2.txt", "man_textured_key3.txt"):
        shutil.copy(ASSETS / name, tmp_path / name)
    return tmp_path / "man_textured.json"


def test_a_recovered_textured_scene_is_autosaved_again(tmp_path):
    root = tmp_path / "autosave"
    first = make_state(tmp_path, Autosaver(root))
    assert first.open_scene(_textured(tmp_path)), first.error
    first.set_anchor(5)
    assert first.poll_autosave()
    as_if_killed(first)
    second = make_state(tmp_path, Autosaver(root))
    second.offer_recovery(find_recoverable(root)[0])
    assert second.recover()
    second.set_anchor(6)
    assert second.poll_autosave(), f"autosave of the recovered work failed: {second.autosaver.error}"


def test_a_missing_picture_does_not_stop_autosave(tmp_path):
    root = tmp_path / "autosave"
    s = make_state(tmp_path, Autosaver(root))
    assert s.open_scene(_textured(tmp_path)), s.error
    (tmp_path / "man_textured.png").unlink()       # the picture moved away (it is shown already)
    s.set_anchor(5)
    assert s.poll_autosave(), f"nothing autosaved: {s.autosaver.error}"


def test_set_mirror_does_not_silently_drop_unsaved_changes(tmp_path):
    s = make_state(tmp_path)
    s.set_anchor(4)
    assert s.modified and s.history.can_undo
    s.set_mirror("never")                          # reloads the end pose: a new document
    # expected: asked first (as Ctrl+P does), or the anchor change stays an unsaved, undoable change
    assert s.prompt is not None or (s.modified and s.history.can_undo), \
        f"anchor={s.anchor} modified={s.modified} can_undo={s.history.can_undo} prompt={s.prompt}"


def test_saving_a_new_key_does_not_overwrite_another_keys_pose_file(tmp_path):
    s = make_state(tmp_path)
    s.playback.set_t(0.5)
    assert s.add_key_from_frame()                  # key 1 at 0.5 s, made in the app
    s.mode = "linear"
    assert s.save_scene(tmp_path / "a.json")      # writes a.key1.txt for it
    pose_half = s.seq.keys[1].pose.copy()
    s.playback.set_t(0.25)
    assert s.add_key_from_frame()                  # a new key 1 at 0.25 s; the old one is key 2 now
    pose_quarter = s.seq.keys[1].pose.copy()
    assert not np.allclose(pose_half, pose_quarter)
    assert s.save_scene()                          # writes a.key1.txt again: key 2's file
    t = make_state(tmp_path)
    assert t.open_scene(tmp_path / "a.json"), t.error
    assert np.allclose(t.seq.keys[1].pose, pose_quarter)
    assert np.allclose(t.seq.keys[2].pose, pose_half), "key 2's pose was overwritten by key 1's"


def test_a_picture_gone_before_recovery_is_put_back_from_the_autosave(tmp_path):
    root = tmp_path / "autosave"
    first = make_state(tmp_path, Autosaver(root))
    assert first.open_scene(_textured(tmp_path)), first.error
    picture = (tmp_path / "man_textured.png").read_bytes()
    first.set_anchor(5)
    assert first.poll_autosave()
    as_if_killed(first)
    (tmp_path / "man_textured.png").unlink()  # gone with the crash
    second = make_state(tmp_path, Autosaver(root))
    second.offer_recovery(find_recoverable(root)[0])
    assert second.recover()
    assert (tmp_path / "man_textured.png").read_bytes() == picture and "put back" in second.status_message
    assert second.texture() is not None and second.anchor == 5

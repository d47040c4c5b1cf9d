"""The skinned glTF export (``--bones N``): the fit on a tiny analytic case, the file read back, its size, bad input.

The skin is fitted by Dem Bones (py-dem-bones, in the test extra). The node checks (the Khronos validator,
three.js skinning the file) are in :mod:`tests.test_gltf_skin_node`.
"""

from __future__ import annotations


import numpy as np
import pytest

from shapeinterp.app.export import ExportJob, ExportOptionError, export_animation, gltf_skin
from shapeinterp.app.export.gltf_skin import fit_skin, measure_skin, probe_times, skin_positions
from shapeinterp.app.export.sampling import bbox_diagonal
from shapeinterp.app.loading import load_input
from tests.support.cli import one_error, run
from tests.support.paths import ASSETS
from tests.test_gltf_files import extras, read_gltf as read_files_gltf



def two_squares():
    """Two 4x4-vertex grids side by side, apart: (32, 2) vertices, (36, 3) faces, and which part each vertex is."""
    xs, ys = np.meshgrid(np.linspace(0.0, 1.0, 4), np.linspace(0.0, 1.0, 4))
    square = np.column_stack([xs.ravel(), ys.ravel()])
    V = np.vstack([square, square + [1.5, 0.0]])
    faces = []
    for part in (0, 16):
        for i in range(3):
            for j in range(3):
                a = part + 4 * i + j
                faces += [[a, a + 1, a + 5], [a, a + 5, a + 4]]
    return V, np.array(faces, dtype=np.int64), np.repeat([0, 1], 16)


def rigid_frames(V, part, times):
    """Each part turns about its centre (by t and by -2t radians) while the centre moves on a line."""
    frames = []
    for t in times:
        X = np.empty_like(V)
        for p, (turn, move) in enumerate(((1.0, (0.0, 1.0)), (-2.0, (1.0, 0.0)))):
            P = V[part == p]
            c = P.mean(axis=0)
            a = turn * t
            R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
            X[part == p] = (P - c) @ R.T + c + t * np.array(move)
        frames.append(X)
    return np.stack(frames)


def test_two_rigid_parts_are_fitted_by_two_bones_within_float32():
    V, F, part = two_squares()
    times = np.linspace(0.0, 1.0, 11)
    frames = rigid_frames(V, part, times)
    skin = fit_skin(times, frames, F, 2)
    assert skin.bones == 2
    # every vertex follows one bone, its part's, with weight 1
    assert np.all(skin.weights[:, 0] == 1) and np.all(skin.weights[:, 1:] == 0)
    assert len(set(skin.joints[part == 0, 0])) == 1 and len(set(skin.joints[part == 1, 0])) == 1
    assert skin.joints[0, 0] != skin.joints[-1, 0]
    between = rigid_frames(V, part, probe_times(times))
    largest, rms = measure_skin(skin, frames, between, bbox_diagonal(V))
    assert largest < 1e-6 and rms <= largest
    # the pivots are the parts' centres at rest, so a linear move of the joints is the parts' own motion
    centres = {tuple(np.round(V[part == p].mean(axis=0), 9)) for p in (0, 1)}
    assert {tuple(np.round(c, 9)) for c in skin.pivots} == centres


def test_one_bone_cannot_follow_two_parts_and_the_error_says_so():
    V, F, part = two_squares()
    times = np.linspace(0.0, 1.0, 11)
    frames = rigid_frames(V, part, times)
    skin = fit_skin(times, frames, F, 1)
    largest, rms = measure_skin(skin, frames, rigid_frames(V, part, probe_times(times)), bbox_diagonal(V))
    assert largest > 0.05 and 0 < rms < largest


def test_between_samples_a_bone_turns_the_shortest_way_and_its_pivot_moves_on_a_line():
    V, F, part = two_squares()
    times = np.array([0.0, 1.0])
    frames = rigid_frames(V, part, times)
    skin = fit_skin(times, frames, F, 2)
    halfway = skin_positions(skin, [0.5])[0]
    np.testing.assert_allclose(halfway, rigid_frames(V, part, [0.5])[0], atol=1e-6)  # angles t and -2t: linear


@pytest.fixture(scope="module")
def two_parts(tmp_path_factory):
    """The two-part asset (an L and a bean, each moving rigidly) exported with 2 bones by the command line."""
    import contextlib
    import io

    from shapeinterp.app import cli

    out = tmp_path_factory.mktemp("skin") / "two_parts.glb"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        code = cli.main(["export", str(ASSETS / "two_parts.obj"), str(ASSETS / "two_parts_pose.txt"), "--format",
                         "gltf", "--bones", "2", "--frames", "21", "--quiet", "--out", str(out)])
    assert code == 0
    return out, printed.getvalue()


def read_gltf(path):
    """A skinned file read back with pygltflib: ``(document, {accessor index: float64 (count, width) array})``;
    a skin's accessors are all dense."""
    document, arrays = read_files_gltf(path)
    assert all(a.sparse is None for a in document.accessors)
    return document, arrays


def skinned_at_samples(path):
    """The skinned vertices at each sample time, from the file alone, by glTF's rule: per joint T(t) R(q) times
    its inverse bind matrix, weighted by WEIGHTS_0 over JOINTS_0. ``(times, (k, n, 3) positions, document)``."""
    document, arrays = read_gltf(path)
    primitive = document.meshes[0].primitives[0]
    rest = arrays[primitive.attributes.POSITION]
    joints = arrays[primitive.attributes.JOINTS_0].astype(np.int64)
    weights = arrays[primitive.attributes.WEIGHTS_0]
    skin = document.skins[0]
    inverse = arrays[skin.inverseBindMatrices].reshape(-1, 4, 4).transpose(0, 2, 1)
    animation = document.animations[0]
    times = arrays[animation.samplers[0].input]
    k, b = len(times), len(skin.joints)
    translation, rotation = np.zeros((k, b, 3)), np.zeros((k, b, 4))
    for channel in animation.channels:
        j = skin.joints.index(channel.target.node)
        values = arrays[animation.samplers[channel.sampler].output]
        (translation if channel.target.path == "translation" else rotation)[:, j] = values
    x, y, z, w = np.moveaxis(rotation, -1, 0)
    R = np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
                  np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
                  np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], -2)
    G = np.tile(np.eye(4), (k, b, 1, 1))
    G[..., :3, :3], G[..., :3, 3] = R, translation
    S = G @ inverse[None]  # (k, b, 4, 4)
    homogeneous = np.column_stack([rest, np.ones(len(rest))])
    moved = np.einsum("kvsij,vj->kvsi", S[:, joints], homogeneous)[..., :3]  # (k, n, 4, 3)
    return times, (weights[None, :, :, None] * moved).sum(axis=2), document


def test_the_file_skins_the_two_parts_onto_the_project_frames(two_parts):
    path, printed = two_parts
    assert "21 samples, 2 bones, largest deviation" in printed and "RMS" in printed
    times, shown, document = skinned_at_samples(path)
    assert len(times) == 21 and times[0] == 0 and times[-1] == 1
    found = extras(document)
    assert (found["bones"], found["sampling"], found.get("tolerance")) == (2, "uniform", None)
    # the L turns about vertex 0 (the anchor), so its centre moves on an arc, which the joint follows on chords
    assert found["deviation"] < 5e-4 and 0 < found["rms"] <= found["deviation"]
    assert f"largest deviation {found['deviation']:.3g} and RMS {found['rms']:.3g}" in printed
    loaded = load_input(ASSETS / "two_parts.obj", ASSETS / "two_parts_pose.txt")
    from shapeinterp.app.export import make_interpolator

    interp = make_interpolator(loaded.mesh, loaded.pose.positions, "arap")
    project = np.stack([interp.at(float(t)) for t in times])
    gap = np.sqrt(((shown[..., :2] - project) ** 2).sum(axis=2)).max() / bbox_diagonal(loaded.mesh.vertices)
    assert np.all(np.abs(shown[..., 2]) < 1e-6)
    assert gap <= found["deviation"] + 1e-6


@pytest.fixture(scope="module")
def blended(tmp_path_factory):
    """man.obj with 6 bones: vertices between bones blend two or more of them."""
    from shapeinterp.app import cli

    out = tmp_path_factory.mktemp("skin") / "man.glb"
    assert cli.main(["export", str(ASSETS / "man.obj"), str(ASSETS / "keyframe.txt"), "--format", "gltf",
                     "--bones", "6", "--frames", "11", "--quiet", "--out", str(out)]) == 0
    return out


def test_weights_sum_to_one_in_float32_and_name_real_joints(two_parts, blended):
    document, arrays = read_gltf(blended)
    primitive = document.meshes[0].primitives[0]
    weights = arrays[primitive.attributes.WEIGHTS_0].astype(np.float32)
    assert ((weights > 0).sum(axis=1) > 1).sum() > 10  # blended vertices
    # the exact sum of the stored float32 values: 1 within half a unit in the last place of the heaviest
    assert np.all(weights >= 0) and np.abs(weights.astype(np.float64).sum(axis=1) - 1).max() <= 2.0 ** -25
    assert arrays[primitive.attributes.JOINTS_0].max() < len(document.skins[0].joints)
    document, arrays = read_gltf(two_parts[0])
    primitive = document.meshes[0].primitives[0]
    assert not primitive.targets and document.nodes[0].skin == 0
    assert {document.animations[0].samplers[c.sampler].interpolation for c in document.animations[0].channels} \
        == {"LINEAR"}


def test_a_skin_is_many_times_smaller_than_morph_targets_for_a_long_animation(tmp_path, capsys):
    frames = 240  # 8 seconds at 30 frames a second
    morph, skinned = tmp_path / "morph.glb", tmp_path / "bones.glb"
    mesh, pose = ASSETS / "man.obj", ASSETS / "keyframe.txt"
    code, _, _ = run(capsys, "export", mesh, pose, "--format", "gltf", "--fps", frames - 1, "--quiet",
                     "--out", morph)
    assert code == 0
    code, out, _ = run(capsys, "export", mesh, pose, "--format", "gltf", "--bones", "8", "--frames", frames,
                       "--quiet", "--out", skinned)
    assert code == 0 and f"{frames} samples" in out
    ratio = morph.stat().st_size / skinned.stat().st_size
    print(f"{frames} samples of man.obj: morph targets {morph.stat().st_size:,} bytes, 8 bones "
          f"{skinned.stat().st_size:,} bytes ({ratio:.1f}x smaller)")
    assert ratio > 10


@pytest.mark.parametrize("bad", ["0", "-2", "1.5", "many"])
def test_bones_that_are_not_a_positive_whole_number_are_refused(capsys, tmp_path, bad):
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       "--bones", bad, "--out", tmp_path / "a.glb")
    assert code == 2
    one_error(err, "--bones", "positive whole number of bones")
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("options, fragments", [
    (("--bones", "100000"), ("100000 bones", "vertices")),
    (("--bones", "2", "--color", "distortion"), ("--bones", "--color")),
    (("--bones", "2", "--tolerance", "0.01"), ("--bones", "--tolerance")),
])
def test_bones_that_make_no_sense_with_the_mesh_or_the_options_are_refused(capsys, tmp_path, options, fragments):
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       *options, "--out", tmp_path / "a.glb")
    assert code == 2
    one_error(err, *fragments)
    assert not list(tmp_path.iterdir())


def test_bones_need_a_gltf_export(capsys, tmp_path):
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--bones", "2",
                       "--out", tmp_path)
    assert code == 2
    one_error(err, "--bones", "only for --format gltf")
    man = load_input(ASSETS / "man.obj", ASSETS / "keyframe.txt")
    with pytest.raises(ExportOptionError, match="bones are fitted for a gltf export"):
        export_animation(ExportJob(mesh=man.mesh, Q=man.pose.positions, out=tmp_path / "a.gif", bones=2))
    with pytest.raises(ExportOptionError, match="positive whole number of bones"):
        export_animation(ExportJob(mesh=man.mesh, Q=man.pose.positions, out=tmp_path / "a.glb", format="gltf",
                                   bones=True))


def test_without_dem_bones_the_error_says_what_to_install(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr(gltf_skin, "bones_available", lambda: False)
    code, _, err = run(capsys, "export", ASSETS / "man.obj", ASSETS / "keyframe.txt", "--format", "gltf",
                       "--bones", "2", "--out", tmp_path / "a.glb")
    assert code != 0
    one_error(err, "Dem Bones", "pip install py-dem-bones")
    assert not list(tmp_path.iterdir())

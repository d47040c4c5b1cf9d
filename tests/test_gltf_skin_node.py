"""The skinned glTF exports (``--bones N``) checked outside Python: the Khronos validator, and three.js skinning them.

Both run with node from ``tools/gltf`` as :mod:`tests.test_gltf_node` does (they skip without node or its
packages, and fail instead in CI). three.js's GLTFLoader reads each file, its AnimationMixer poses the
joints, and its own skinning (``SkinnedMesh.applyBoneTransform``) places the vertices; at the sample
times and at the times between them that the export measured, the largest and the RMS distance from
the project's frames must be the ones the export reported, within float32.
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from shapeinterp.app import cli
from shapeinterp.app.export.gltf_skin import PROBES
from shapeinterp.app.export.sampling import bbox_diagonal
from tests.support.paths import ASSETS
from tests.test_gltf_files import Kind, project_frames
from tests.test_gltf_node import node, node_json, validate  # noqa: F401  (node: the fixture)
from tests.test_gltf_skin import read_gltf, skinned_at_samples

#: Skinned exports: two poses (binary), a scene (binary), a textured scene (JSON with its buffer embedded).
SKINNED = {
    "two_parts": Kind(("two_parts.obj", "two_parts_pose.txt"), ("--bones", "2", "--frames", "21"), "parts.glb"),
    "scene": Kind(("wave.json",), ("--bones", "4", "--fps", "10"), "wave.glb"),
    "textured": Kind(("man_textured.json",), ("--bones", "6", "--fps", "10"), "textured.gltf"),
}
#: float32 positions and times: how far the replay's error statistics may be from the reported ones.
FLOAT32 = 2e-6


@pytest.fixture(scope="module")
def exports(tmp_path_factory):
    folder = tmp_path_factory.mktemp("gltf_skin_node")
    made = {}
    for kind, spec in SKINNED.items():
        path = folder / spec.name
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            code = cli.main(["export", *[str(ASSETS / name) for name in spec.inputs], "--format", "gltf",
                             "--out", str(path), "--quiet", *spec.options])
        assert code == 0, printed.getvalue()
        made[kind] = path
    return made


@pytest.mark.parametrize("kind", list(SKINNED))
def test_the_khronos_validator_finds_nothing_in_a_skin(node, exports, kind):  # noqa: F811
    (report,) = validate(node, exports[kind])
    assert (report["errors"], report["warnings"], report["infos"], report["hints"]) == (0, 0, 0, 0), \
        report["messages"]


def test_the_validator_does_find_weights_that_do_not_sum_to_one(node, exports, tmp_path):  # noqa: F811
    path = exports["two_parts"]
    document, _ = read_gltf(path)
    accessor = document.accessors[document.meshes[0].primitives[0].attributes.WEIGHTS_0]
    view = document.bufferViews[accessor.bufferView]
    data = bytearray(path.read_bytes())
    start = len(data) - len(document.binary_blob()) + view.byteOffset + (accessor.byteOffset or 0)
    data[start:start + 4] = np.float32(0.5).tobytes()  # the first vertex's heaviest weight: 1 becomes 0.5
    broken = tmp_path / "broken.glb"
    broken.write_bytes(bytes(data))
    (report,) = validate(node, broken)
    assert report["errors"] + report["warnings"] > 0, report


@pytest.mark.parametrize("kind", list(SKINNED))
def test_three_js_skinning_shows_the_reported_error(node, exports, kind, tmp_path):  # noqa: F811
    path = exports[kind]
    probe = tmp_path / "times.json"
    probe.write_text("[]")
    (first,) = node_json(node, "replay_three.mjs", path, probe)
    times = np.array(first["times"], dtype=np.float64)  # float32 values, as the file holds them
    u = np.arange(1, PROBES + 1) / (PROBES + 1)
    between = (times[:-1, None] + u[None, :] * np.diff(times)[:, None]).reshape(-1)
    probe.write_text(json.dumps([*times.tolist(), *between.tolist()]))
    (replayed,) = node_json(node, "replay_three.mjs", path, probe)
    shown = np.array(replayed["positions"])
    assert np.all(np.abs(shown[..., 2]) < 1e-6)
    # at the samples, three.js and glTF's rule applied to the accessors in Python agree
    _, by_rule, document = skinned_at_samples(path)
    interpolator, start = project_frames(SKINNED[kind], [str(ASSETS / name) for name in SKINNED[kind].inputs])
    scale = bbox_diagonal(start)
    assert np.abs(shown[: len(times)] - by_rule).max() / scale <= FLOAT32
    project = np.stack([interpolator.at(float(t)) for t in np.concatenate([times, between])])
    d = np.sqrt(((shown[..., :2] - project) ** 2).sum(axis=2)) / scale
    reported = document.extras["shapeinterp"]
    assert abs(d.max() - reported["deviation"]) <= FLOAT32, (d.max(), reported)
    assert abs(np.sqrt((d ** 2).mean()) - reported["rms"]) <= FLOAT32, (np.sqrt((d ** 2).mean()), reported)

"""Every kind of glTF export checked outside Python: the Khronos glTF validator, and an independent replay.

Both run with node from ``tools/gltf`` (its packages installed by ``npm ci --prefix tools/gltf``, a step of
.ci/run). Without node or those packages the tests skip, saying why; in CI they fail instead.

The validator must report 0 errors, 0 warnings, and no infos or hints either (the texture is padded to
powers of two, which would otherwise be an IMAGE_NPOT_DIMENSIONS info). Two replays read each file without
the exporter's code: glTF Transform's reader with the weights blended as the specification says, and
three.js's GLTFLoader with its AnimationMixer playing the clip (a real player); the vertices of each must
match the project's frames within 1e-5 of the start pose's bounding-box diagonal at the sample times, and
within the tolerance between them.
"""

from __future__ import annotations

import json
import shutil
import subprocess

import numpy as np
import pytest

from tests.conftest import skip_or_fail
from tests.support.paths import ROOT
from tests.test_gltf_files import KINDS, away_from_jumps, between, frames_of, make_export

TOOLS = ROOT / "tools" / "gltf"
PACKAGES = ("gltf-validator", "@gltf-transform/core", "three")
#: The two independent replays: glTF Transform with the specification's blend, and three.js's AnimationMixer.
REPLAYS = ("replay.mjs", "replay_three.mjs")
NODE_TIMEOUT_S = 120


@pytest.fixture(scope="module")
def node():
    """The node executable, with tools/gltf's packages installed; skips (fails in CI) without them."""
    found = shutil.which("node")
    if found is None:
        skip_or_fail("the glTF checks need node (Node.js 18 or later) on the PATH")
    missing = [p for p in PACKAGES if not (TOOLS / "node_modules" / p / "package.json").is_file()]
    if missing:
        skip_or_fail(f"the glTF checks need {', '.join(missing)}: run npm ci --prefix tools/gltf")
    return found


@pytest.fixture(scope="module")
def exports(tmp_path_factory):
    folder = tmp_path_factory.mktemp("gltf_node")
    return {kind: make_export(kind, folder) for kind in KINDS}


def node_json(node, script, *args):
    """Run ``node tools/gltf/SCRIPT args``; its stdout's JSON lines."""
    done = subprocess.run([node, str(TOOLS / script), *map(str, args)], capture_output=True, text=True,
                          timeout=NODE_TIMEOUT_S, cwd=TOOLS)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines() if line.strip()]


def validate(node, *paths):
    return node_json(node, "validate.mjs", *paths)


@pytest.mark.parametrize("kind", list(KINDS))
def test_the_khronos_validator_finds_nothing(node, exports, kind):
    (report,) = validate(node, exports[kind].path)
    assert (report["errors"], report["warnings"], report["infos"], report["hints"]) == (0, 0, 0, 0), \
        report["messages"]


def test_the_validator_does_find_a_broken_file(node, exports, tmp_path):
    data = bytearray(exports["two_poses_glb"].path.read_bytes())
    data[-8:] = b"\xff" * 8  # the last weights' sparse values (1.0 each) become NaN
    broken = tmp_path / "broken.glb"
    broken.write_bytes(bytes(data))
    (report,) = validate(node, broken)
    assert report["errors"] > 0


@pytest.mark.parametrize("replay", REPLAYS)
@pytest.mark.parametrize("kind", list(KINDS))
def test_an_independent_replay_shows_the_project_frames(node, exports, kind, replay, tmp_path):
    export = exports[kind]
    probe = tmp_path / "times.json"
    probe.write_text("[]")
    (first,) = node_json(node, replay, export.path, probe)
    times = np.array(first["times"], dtype=np.float64)  # float32 values, as the file holds them
    inside, interval = between(times, 5)
    probe.write_text(json.dumps([*times.tolist(), *inside.tolist()]))
    (replayed,) = node_json(node, replay, export.path, probe)
    shown = np.array(replayed["positions"])
    assert np.all(shown[..., 2] == 0)
    project = frames_of(export, np.concatenate([times, inside]))
    gap = np.sqrt(((shown[..., :2] - project) ** 2).sum(axis=2)).max(axis=1) / export.scale
    assert gap[: len(times)].max() <= 1e-5
    gap_between = gap[len(times):][away_from_jumps(times, interval)]
    if kind == "uniform":  # no tolerance asked: the deviation the export printed, measured between samples
        assert gap_between.max() <= 1.05 * float(export.printed.split("largest deviation ")[1].split()[0])
    else:
        assert gap_between.max() <= export.tolerance

"""The asset files as text: the meshes and poses of :mod:`.shapes` and the waving scene."""

from __future__ import annotations

from pathlib import Path

from shapeinterp.core import Scene, SceneKey, format_obj, format_pose, format_scene, parse_easing

from .curves import man_boundary
from .params import MAN_EDGE, PRECISION
from .posing import pose_limbs
from .shapes import mesh_assets

#: The waving scene: (time in seconds, pose file or None for the rest pose, raised-arm angle in
#: degrees, easing of the segment that starts there).
WAVE_KEYS = (
    (0.0, None, 0.0, "easeInOutSine"),
    (0.8, "wave_up.txt", 110.0, "easeInOutSine"),
    (1.3, "wave_down.txt", 65.0, "easeInOutSine"),
    (1.8, "wave_up.txt", 110.0, "easeInOutSine"),
    (2.8, None, 0.0, "linear"),
)
#: The mesh the waving scene's poses are poses of.
WAVE_MESH = "man.obj"


def obj_text(vertices, faces, comments):
    """Return the OBJ text of a 2D mesh (:func:`shapeinterp.core.format_obj`).

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Vertex positions (written as ``v x y 0`` with ``PRECISION`` decimals).
    faces : numpy.ndarray, shape (k, 3)
        0-based triangles (written 1-based as ``f a b c``).
    comments : sequence of str
        Header lines, written after ``# ``, followed by the counts line.

    Returns
    -------
    str
        File text ending with a newline.
    """
    counts = "vertices: %d faces: %d" % (len(vertices), len(faces))
    return format_obj(vertices, faces, [*comments, counts], precision=PRECISION)


def pose_text(positions):
    """The text of a pose file: an ``x y`` line per vertex, ``PRECISION`` decimals."""
    return format_pose(positions, precision=PRECISION)


def wave_poses():
    """The waving scene's pose files as functions of ``man.obj``'s rest vertices.

    Returns
    -------
    dict of str to callable
        File name to ``pose(vertices) -> (n, 2) array``.
    """
    _, limbs = man_boundary(MAN_EDGE)
    arm = next(limb for limb in limbs if limb.snap)
    poses = {}
    for _, name, angle, _ in WAVE_KEYS:
        if name is not None:
            poses[name] = lambda vertices, angle=angle: pose_limbs(vertices, [arm._replace(rotation_deg=angle)])
    return poses


def wave_scene_text():
    """The text of ``wave.json``, the scene of ``WAVE_KEYS``."""
    keys = tuple(SceneKey(time, None if name is None else Path(name), parse_easing(easing))
                 for time, name, _, easing in WAVE_KEYS)
    scene = Scene(mesh=Path(WAVE_MESH), keys=keys, fps=30.0, interpolation="smooth", anchor=0)
    return format_scene(scene, "wave.json")


def wave_files(vertices):
    """The waving scene and its pose files (``WAVE_KEYS``) for the man's rest vertices.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        ``man.obj``'s vertices.

    Returns
    -------
    dict of str to str
        ``wave.json`` and each pose file, as text.
    """
    files = {name: pose_text(pose(vertices)) for name, pose in wave_poses().items()}
    files["wave.json"] = wave_scene_text()
    return files


def asset_files(assets):
    """The text of each mesh asset's OBJ and pose file, and of the waving scene.

    Parameters
    ----------
    assets : sequence of MeshAsset

    Returns
    -------
    dict of str to str
    """
    files = {}
    for asset in assets:
        files[asset.obj] = obj_text(asset.vertices, asset.faces, asset.comments(asset.vertices))
        files[asset.pose_file] = pose_text(asset.pose)
        if asset.obj == WAVE_MESH:
            files.update(wave_files(asset.vertices))
    return files


def generate_all():
    """Build every asset in memory.

    Returns
    -------
    dict of str to str
        File name (relative to the assets directory) to file text.
    """
    return asset_files(mesh_assets())


def write_all(out_dir):
    """Write every asset into a directory.

    Parameters
    ----------
    out_dir : pathlib.Path
        Target directory (created if missing).

    Returns
    -------
    list of pathlib.Path
        Written files.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in generate_all().items():
        path = out_dir / name
        path.write_bytes(text.encode("ascii"))
        written.append(path)
    return written

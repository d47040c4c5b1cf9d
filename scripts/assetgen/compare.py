"""Whether committed asset files are what the generator makes, up to the mesher's own choices.

Triangle places the interior (Steiner) points of a quality mesh, and the
points it adds on the boundary, differently from one version of it (or of
numpy and scipy) to the next, so that a committed mesh is not compared with
a fresh one byte for byte. It must instead keep everything the generator
decides, which changes when the generator or the file really changes:

- the file is what the generator's writer makes of its own vertices and
  faces (the format, ``PRECISION``, the header lines, the counts line);
- as many components as boundary loops, each component's first vertices
  being its loop's points, within ``TOLERANCE``, every boundary vertex on
  its loop, and the triangles' areas adding up to the loop's area;
- counter-clockwise triangles no larger than the asked ``max_area`` and no
  angle under ``MIN_ANGLE_DEG`` (up to the rounding of the coordinates);
- about as many vertices and triangles as a fresh mesh (``COUNT_SLACK``);
- the end pose (and the waving scene's poses) being the generator's pose
  of the committed rest vertices, within ``POSE_TOLERANCE``.

Files no mesher makes (``wave.json``) are compared byte for byte. The
textured man (:func:`textured_problems`) is meshed by ``shapeinterp mesh``:
its PNG keeps its pixels, its OBJ the header, the texture coordinates of
its vertices, the area and the boundary of a fresh mesh and about its
counts, its key poses the generator's poses of the committed vertices.
"""

from __future__ import annotations

import io
import re
import warnings

import numpy as np

from .files import WAVE_MESH, asset_files, obj_text, pose_text, wave_poses
from .meshing import components, triangle_areas
from .params import MIN_ANGLE_DEG, PRECISION
from .shapes import mesh_assets

#: How far a committed coordinate may be from the generator's (it is rounded to PRECISION decimals).
TOLERANCE = 10.0 ** -PRECISION
#: How far a committed pose may be from the generator's pose of the committed (rounded) rest vertices.
POSE_TOLERANCE = 20 * TOLERANCE
#: The relative difference allowed between a committed mesh's vertex and triangle counts and a fresh one's.
COUNT_SLACK = 0.02
#: How far (degrees) the smallest angle may fall below MIN_ANGLE_DEG through rounding.
ANGLE_SLACK = 0.05


def read_obj(text):
    """The vertices (n, 2), 0-based faces and comment lines of an asset OBJ's text (None: not one)."""
    vertices, faces, comments = [], [], []
    try:
        for line in text.splitlines():
            if line.startswith("# "):
                comments.append(line[2:])
            elif line.startswith("v "):
                vertices.append([float(value) for value in line.split()[1:]])
            elif line.startswith("f "):
                faces.append([int(value) - 1 for value in line.split()[1:]])
            else:
                return None
        vertices, faces = np.array(vertices, dtype=float), np.array(faces, dtype=np.int64)
    except ValueError:
        return None
    if vertices.ndim != 2 or vertices.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3 \
            or faces.min() < 0 or faces.max() >= len(vertices):
        return None
    return vertices[:, :2], faces, comments


def read_pose(text):
    """The (n, 2) positions of a pose file's text (None: not one)."""
    try:
        rows = [[float(value) for value in line.split()] for line in text.splitlines()]
        pose = np.array(rows, dtype=float)
    except ValueError:
        return None
    return pose if pose.ndim == 2 and pose.shape[1] == 2 else None


def min_angles(vertices, faces):
    """The smallest interior angle (degrees) of each triangle."""
    corners = [vertices[faces[:, i]] for i in range(3)]
    angles = []
    for i in range(3):
        u, w = corners[(i + 1) % 3] - corners[i], corners[(i + 2) % 3] - corners[i]
        cos = np.sum(u * w, axis=1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        angles.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return np.min(angles, axis=0)


def boundary_vertices(faces):
    """The vertices on edges of one triangle only."""
    edges = np.sort(np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    return np.unique(unique[counts == 1])


def boundary_edges(faces):
    """The edges (k, 2) of one triangle only."""
    edges = np.sort(np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    return unique[counts == 1]


def distance_to_loop(points, loop):
    """The distance of each point to a closed polyline."""
    return distance_to_segments(points, loop, np.roll(loop, -1, axis=0))


def distance_to_segments(points, a, b):
    """The distance of each point to the nearest of the segments ``a[k]``-``b[k]``."""
    d = b - a
    t = np.clip(np.einsum("pki,ki->pk", points[:, None] - a[None], d) / np.sum(d * d, axis=1), 0.0, 1.0)
    nearest = a[None] + t[..., None] * d[None]
    return np.min(np.linalg.norm(points[:, None] - nearest, axis=2), axis=1)


def loop_area(loop):
    """The shoelace area of a closed polygon (positive if counter-clockwise)."""
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def mesh_problems(asset, vertices, faces):
    """What a committed mesh does not keep of the generator's :class:`~.shapes.MeshAsset` (empty: nothing)."""
    problems = []
    count = ("vertices", len(vertices), len(asset.vertices)), ("triangles", len(faces), len(asset.faces))
    for what, committed, fresh in count:
        if abs(committed - fresh) > COUNT_SLACK * fresh:
            problems.append(f"{committed} {what}, a fresh mesh has {fresh} (more than {COUNT_SLACK:.0%} apart)")
    parts = components(len(vertices), faces)
    if len(parts) != len(asset.boundaries):
        return problems + [f"{len(parts)} components, the generator makes {len(asset.boundaries)}"]
    areas = triangle_areas(vertices, faces)
    if areas.min() <= 0:
        problems.append(f"triangle {int(np.argmin(areas))} is not counter-clockwise")
    if areas.max() > asset.max_area * (1 + 1e-3):
        problems.append(f"triangle {int(np.argmax(areas))} has area {areas.max():.3g}, more than {asset.max_area:g}")
    if min_angles(vertices, faces).min() < MIN_ANGLE_DEG - ANGLE_SLACK:
        problems.append(f"an angle of {min_angles(vertices, faces).min():.2f} deg, under {MIN_ANGLE_DEG:g}")
    on_edge = set(boundary_vertices(faces).tolist())
    labels = np.empty(len(vertices), dtype=np.int64)
    for k, part in enumerate(parts):
        labels[part] = k
    face_part = labels[faces[:, 0]]
    for k, (part, loop) in enumerate(zip(parts, asset.boundaries)):
        first = vertices[part[0]:part[0] + len(loop)]
        if len(first) != len(loop) or np.abs(first - loop).max() > TOLERANCE:
            problems.append(f"component {k}'s first {len(loop)} vertices are not its boundary points")
            continue
        rim = np.array(sorted(on_edge.intersection(part.tolist())))
        if len(rim) == 0 or distance_to_loop(vertices[rim], loop).max() > TOLERANCE:
            problems.append(f"component {k} has a boundary vertex off its boundary")
        area = areas[face_part == k].sum()
        if abs(area - loop_area(loop)) > 1e-5 * abs(loop_area(loop)):
            problems.append(f"component {k}'s triangles cover {area:.6f}, its boundary {loop_area(loop):.6f}")
    return problems


def pose_problems(expected, text):
    """Whether a committed pose file is the generator's pose ``expected`` (its problems; empty: it is)."""
    pose = read_pose(text)
    if pose is None:
        return ["not a pose file of 'x y' lines"]
    if pose_text(pose) != text:
        return ["not written as the generator writes poses"]
    if pose.shape != expected.shape:
        return [f"{len(pose)} positions, the mesh has {len(expected)} vertices"]
    error = np.abs(pose - expected).max()
    return [] if error <= POSE_TOLERANCE else [f"a position {error:.2g} from the generator's pose"]


def committed_problems(read, assets):
    """What is wrong with each committed asset file.

    Parameters
    ----------
    read : callable
        ``read(name) -> str or None``: a committed file's text (None: missing).
    assets : sequence of MeshAsset
        The generator's meshes (:func:`.shapes.mesh_assets`).

    Returns
    -------
    dict of str to list of str
        Every file the generator makes, to its problems (empty: it is as generated).
    """
    expected = asset_files(assets)
    problems = {name: [] for name in expected}
    rest = {}
    for asset in assets:
        text = read(asset.obj)
        mesh = None if text is None else read_obj(text)
        if mesh is None:
            problems[asset.obj].append("missing" if text is None else "not an asset OBJ")
            problems[asset.pose_file].append(f"no mesh {asset.obj} to pose")
            continue
        vertices, faces, _ = mesh
        rest[asset.obj] = vertices
        if obj_text(vertices, faces, asset.comments(vertices)) != text:
            problems[asset.obj].append("not written as the generator writes this mesh (header, counts or format)")
        problems[asset.obj] += mesh_problems(asset, vertices, faces)
        text = read(asset.pose_file)
        problems[asset.pose_file] += ["missing"] if text is None else \
            pose_problems(asset.pose_of(vertices, faces), text)
    for name, pose in wave_poses().items():
        text = read(name)
        if text is None:
            problems[name].append("missing")
        elif WAVE_MESH in rest:
            problems[name] += pose_problems(pose(rest[WAVE_MESH]), text)
    for name, text in expected.items():
        if name.endswith(".json") and read(name) != text:
            problems[name].append("differs from the generator's")
    return problems


def stale_files(out_dir, assets=None):
    """List the assets in a directory that are missing or not what the generator makes.

    Parameters
    ----------
    out_dir : pathlib.Path
        Directory holding the committed assets.
    assets : sequence of MeshAsset, optional
        The generator's meshes (default: made now).

    Returns
    -------
    list of str
        Names of missing or differing files.
    """
    def read(name):
        path = out_dir / name
        return path.read_bytes().decode("ascii", "replace") if path.is_file() else None

    problems = committed_problems(read, mesh_assets() if assets is None else assets)
    return [name for name, found in problems.items() if found]


#: The header of an OBJ of ``shapeinterp mesh``: its counts and smallest angle.
MESHED_HEADER = re.compile(r"# shapeinterp mesh of (\S+): (\d+) vertices, (\d+) triangles, min angle (\d+) deg")


def textured_obj_problems(text, mesh, fresh_text, fresh):
    """What a committed ``man_textured.obj`` does not keep of a fresh one (empty: nothing).

    Parameters
    ----------
    text : str
        The committed OBJ.
    mesh : shapeinterp.core.Mesh
        The committed OBJ, read.
    fresh_text : str
    fresh : shapeinterp.core.Mesh
        A fresh OBJ of ``shapeinterp mesh`` on the drawing, and it read.
    """
    problems = []
    lines, fresh_lines = text.splitlines(), fresh_text.splitlines()
    header, fresh_header = MESHED_HEADER.fullmatch(lines[0]), MESHED_HEADER.fullmatch(fresh_lines[0])
    if header is None or header.group(1) != fresh_header.group(1) \
            or (int(header.group(2)), int(header.group(3))) != (mesh.n_vertices, mesh.n_faces):
        problems.append("its first line is not the header of its own counts")
    if lines[1:3] != fresh_lines[1:3]:
        problems.append("its picture's size or material differ from the generator's")
    for what, committed, made in (("vertices", mesh.n_vertices, fresh.n_vertices),
                                  ("triangles", mesh.n_faces, fresh.n_faces)):
        if abs(committed - made) > COUNT_SLACK * made:
            problems.append(f"{committed} {what}, a fresh mesh has {made} (more than {COUNT_SLACK:.0%} apart)")
    picture = re.search(r"(\d+) x (\d+) picture", fresh_lines[1])
    size = np.array([int(picture.group(1)), int(picture.group(2))], dtype=float)
    if mesh.uv is None or mesh.uv.shape != mesh.vertices.shape \
            or np.abs(mesh.uv * size - mesh.vertices).max() > 1e-6 * size.max():
        problems.append("its texture coordinates are not its vertices over the picture's size")
    areas = triangle_areas(mesh.vertices, mesh.faces)
    total = triangle_areas(fresh.vertices, fresh.faces).sum()
    if areas.min() <= 0 or abs(areas.sum() - total) > 1e-6 * total:
        problems.append(f"its triangles cover {areas.sum():.6g} pixels, a fresh mesh's {total:.6g}")
    for name, (points, edges_of, other) in {"its": (mesh.vertices[boundary_vertices(mesh.faces)], fresh, fresh),
                                            "a fresh mesh's": (fresh.vertices[boundary_vertices(fresh.faces)],
                                                               mesh, mesh)}.items():
        edges = boundary_edges(edges_of.faces)
        far = distance_to_segments(points, other.vertices[edges[:, 0]], other.vertices[edges[:, 1]]).max()
        if far > 1e-6 * size.max():
            problems.append(f"{name} boundary is {far:.2g} pixels off the other's")
    return problems


def textured_problems(read, built):
    """What is wrong with each committed file of the textured man.

    Parameters
    ----------
    read : callable
        ``read(name) -> bytes or None``: a committed file (None: missing).
    built : tuple
        :func:`.textured.build_textured`'s ``(files, mesh, key_poses)``.

    Returns
    -------
    dict of str to list of str
    """
    from PIL import Image

    from shapeinterp.core import InputError, parse_obj

    files, fresh, key_poses = built
    problems = {name: [] for name in files}
    mesh = None
    data = read("man_textured.obj")
    if data is not None:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                mesh = parse_obj(data, "man_textured.obj")
        except InputError as exc:
            problems["man_textured.obj"].append(f"not a mesh: {exc}")
    for name, made in files.items():
        data = read(name)
        if data is None:
            problems[name].append("missing")
        elif name.endswith(".png"):
            with Image.open(io.BytesIO(data)) as a, Image.open(io.BytesIO(made)) as b:
                if not (a.mode == b.mode and a.size == b.size and np.array_equal(np.asarray(a), np.asarray(b))):
                    problems[name].append("not the generator's pixels")
        elif name == "man_textured.obj":
            if mesh is not None:
                problems[name] += textured_obj_problems(data.decode("utf-8", "replace"), mesh,
                                                        made.decode("utf-8"), fresh)
        elif name in key_poses(fresh.vertices):
            if mesh is None:
                problems[name].append("no mesh man_textured.obj to pose")
            else:
                problems[name] += pose_problems(key_poses(mesh.vertices)[name], data.decode("ascii", "replace"))
        elif data != made:
            problems[name].append("differs from the generator's")
    return problems


def stale_textured(out_dir, built=None):
    """Names of the textured man's files that are missing or not what the generator makes.

    Parameters
    ----------
    out_dir : pathlib.Path
    built : tuple, optional
        :func:`.textured.build_textured`'s output (default: made now).

    Returns
    -------
    list of str
    """
    from .textured import build_textured

    def read(name):
        path = out_dir / name
        return path.read_bytes() if path.is_file() else None

    problems = textured_problems(read, build_textured() if built is None else built)
    return [name for name, found in problems.items() if found]

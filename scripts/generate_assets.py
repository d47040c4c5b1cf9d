"""Generate the example meshes and end poses shipped in ``assets/``.

Every asset is built from the parameter constants at the top of this file:
outline control points, limb pivots and rotation angles, and target edge
lengths / triangle areas for Shewchuk's Triangle (``triangle`` package).
The output is deterministic: no randomness is used and all coordinates are
written with fixed ``%.6f`` formatting (the core's writers with
``precision=6``), so running the script twice writes the same bytes.

Files written (all y up, 1-based OBJ indices, counter-clockwise faces):

``man.obj`` / ``keyframe.txt``
    Gingerbread man and its end pose: the arm on the +x side (the figure's
    left arm when it faces the viewer) raised by ``RAISED_ARM_DEG`` about its
    shoulder, the -x arm lowered, both legs swung toward the lowered arm.
    Vertex 0 is the raised arm's shoulder pivot.
``bar.obj`` / ``bar_bent.txt``
    A 4 x 0.25 bar and the same bar wrapped onto a circular arc turning
    through ``BAR_TURN_DEG`` degrees.
``two_parts.obj`` / ``two_parts_pose.txt``
    Two separate components (a letter L and a bean) moved independently.
``large.obj`` / ``large_pose.txt``
    The gingerbread man meshed finely (about 50,000 triangles), same pose.
``wave.json`` / ``wave_up.txt`` / ``wave_down.txt``
    A scene of five keys on ``man.obj``: the man waves with his +x arm (rest,
    arm up, arm down, arm up again, rest), its poses the arm turned by the
    angles of ``WAVE_KEYS`` about its shoulder.
``man_textured.png`` / ``.obj`` / ``.mtl`` / ``_key1.txt`` ...
    The gingerbread man drawn in colour (icing, eyes, smile, buttons) as a
    PNG with alpha, meshed by ``shapeinterp mesh`` (texture coordinates,
    the image named in the ``.mtl``; pixels, y up), and key poses of its
    limbs with ``man_textured.json``, their scene (:func:`generate_textured`).
    Needs the ``mesh`` extra.

Usage::

    .venv/bin/python scripts/generate_assets.py            # write into assets/
    .venv/bin/python scripts/generate_assets.py --out DIR  # write somewhere else
    .venv/bin/python scripts/generate_assets.py --check    # exit 1 if committed files differ

Needs the ``triangle`` package (a test dependency: ``pip install -e '.[test]'``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np
import triangle

from shapeinterp.core import Scene, SceneKey, format_obj, format_pose, format_scene, parse_easing

#: The repository's assets folder, which this script writes by default.
ASSETS_DIR = Path(__file__).resolve().parents[1] / "assets"

# ---------------------------------------------------------------------------
# Parameters
# ---------------------------------------------------------------------------

#: Control points of the right (+x) half of the gingerbread man outline, from
#: the top of the head clockwise down to the crotch.  The left half is the
#: mirror image.  A closed centripetal Catmull-Rom spline passes through them.
MAN_HALF_OUTLINE = (
    (0.000, 1.500),  # top of head
    (0.175, 1.455),
    (0.300, 1.335),
    (0.345, 1.165),
    (0.300, 0.995),
    (0.200, 0.880),
    (0.160, 0.815),  # neck
    (0.260, 0.745),
    (0.420, 0.712),  # top of shoulder (raised arm pivot)
    (0.640, 0.690),
    (0.840, 0.665),  # arm top near the hand
    (0.935, 0.600),
    (0.950, 0.500),  # hand tip
    (0.900, 0.420),
    (0.820, 0.400),  # arm bottom near the hand
    (0.620, 0.425),
    (0.440, 0.435),
    (0.360, 0.380),  # armpit
    (0.345, 0.150),
    (0.355, -0.150),
    (0.380, -0.420),  # hip
    (0.430, -0.800),
    (0.480, -1.150),
    (0.540, -1.360),  # outer foot
    (0.500, -1.480),
    (0.380, -1.520),  # sole
    (0.250, -1.460),  # inner foot
    (0.205, -1.100),
    (0.150, -0.750),
    (0.090, -0.610),
    (0.000, -0.560),  # crotch
)

#: Spline samples per control-point interval before arc-length resampling.
SPLINE_SAMPLES = 64

#: Boundary spacing and maximum triangle area of ``man.obj``.
MAN_EDGE = 0.100
MAN_MAX_AREA = 0.0052

#: Boundary spacing and maximum triangle area of ``large.obj``.
LARGE_EDGE = 0.0135
LARGE_MAX_AREA = 0.0000700

#: Minimum angle (degrees) requested from Triangle's quality refinement.
MIN_ANGLE_DEG = 30.0


class Limb(NamedTuple):
    """Rigid rotation of one limb blended into the body near its joint.

    Attributes
    ----------
    name : str
        Human-readable name.
    pivot : tuple of float
        Joint position (x, y) about which the limb rotates.
    axis_deg : float
        Direction of the limb from the pivot towards its tip, in degrees.
    rotation_deg : float
        Rotation of the limb, counter-clockwise positive, in degrees.
    ramp : float
        Distance along the axis over which the weight rises from 0 to 1.
    band : tuple of float
        Allowed range of the signed offset from the axis (positive to the left
        of the axis direction); vertices outside it do not move.
    side : int
        +1 or -1: only vertices with ``side * x > 0`` belong to the limb.
    snap : bool
        If true, the pivot is snapped onto the outline and becomes vertex 0.
    """

    name: str
    pivot: tuple[float, float]
    axis_deg: float
    rotation_deg: float
    ramp: float
    band: tuple[float, float]
    side: int
    snap: bool


#: Rotation of the raised (+x) arm in degrees.
RAISED_ARM_DEG = 95.0

#: Limbs of the gingerbread man and their end-pose rotations.  The raised arm
#: pivots on its upper edge so the joint only stretches; the lowered arm and
#: the legs rotate about points on their centre lines.
MAN_LIMBS = (
    Limb("raised arm (+x)", (0.42, 0.712), -3.0, RAISED_ARM_DEG, 0.32,
         (-0.50, 0.10), +1, True),
    Limb("lowered arm (-x)", (-0.42, 0.570), 180.0, 40.0, 0.30,
         (-0.30, 0.30), -1, False),
    Limb("right leg (+x)", (0.210, -0.560), -82.0, -20.0, 0.30,
         (-0.40, 0.40), +1, False),
    Limb("left leg (-x)", (-0.210, -0.560), -98.0, -20.0, 0.30,
         (-0.40, 0.40), -1, False),
)

#: Bar length, width, boundary spacing, maximum triangle area, bend angle.
BAR_LENGTH = 4.0
BAR_WIDTH = 0.25
BAR_EDGE = 0.05
BAR_MAX_AREA = 0.0011
BAR_TURN_DEG = 270.0

#: Letter L (polygon corners, counter-clockwise) of ``two_parts.obj``.
L_CORNERS = (
    (-1.50, -0.60), (-0.50, -0.60), (-0.50, -0.30),
    (-1.20, -0.30), (-1.20, 0.60), (-1.50, 0.60),
)

#: Control points of the bean (closed spline) of ``two_parts.obj``.
BEAN_OUTLINE = (
    (0.45, 0.20), (0.80, 0.55), (1.25, 0.50), (1.48, 0.10),
    (1.30, -0.40), (0.90, -0.55), (0.50, -0.38), (0.72, -0.05),
)

#: Rigid motions (pivot, rotation in degrees, translation) of the L and the
#: bean in ``two_parts_pose.txt``.
TWO_PARTS_MOTIONS = (
    ((-1.10, -0.20), 120.0, (0.00, 0.00)),
    ((0.95, 0.00), -60.0, (0.40, -0.50)),
)

#: Boundary spacing and maximum triangle area of ``two_parts.obj``.
TWO_PARTS_EDGE = 0.075
TWO_PARTS_MAX_AREA = 0.0028

# ---------------------------------------------------------------------------
# Curves
# ---------------------------------------------------------------------------


def catmull_rom_closed(points, samples):
    """Sample a closed centripetal Catmull-Rom spline.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Control points; the spline passes through each of them.
    samples : int
        Number of samples per control-point interval.

    Returns
    -------
    numpy.ndarray, shape (n * samples, 2)
        Samples along the closed curve, starting at ``points[0]``; the start
        point is not repeated at the end.
    """
    pts = np.asarray(points, dtype=float)
    n = len(pts)
    out = []
    for i in range(n):
        p0, p1, p2, p3 = (pts[(i + k) % n] for k in (-1, 0, 1, 2))
        t0 = 0.0
        t1 = t0 + np.linalg.norm(p1 - p0) ** 0.5
        t2 = t1 + np.linalg.norm(p2 - p1) ** 0.5
        t3 = t2 + np.linalg.norm(p3 - p2) ** 0.5
        t = (t1 + (t2 - t1) * np.arange(samples) / samples)[:, None]
        a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0)
        a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1)
        a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2)
        b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0)
        b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1)
        out.append(((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1))
    return np.concatenate(out)


def resample_closed(curve, spacing):
    """Resample a closed polyline at equal arc-length steps.

    Parameters
    ----------
    curve : numpy.ndarray, shape (n, 2)
        Closed polyline (last point connects back to the first).
    spacing : float
        Target distance between samples.

    Returns
    -------
    numpy.ndarray, shape (m, 2)
        ``m = round(perimeter / spacing)`` samples, the first one being
        ``curve[0]``.
    """
    loop = np.vstack([curve, curve[:1]])
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(loop, axis=0), axis=1))])
    m = max(3, int(round(cum[-1] / spacing)))
    s = cum[-1] * np.arange(m) / m
    return np.column_stack([np.interp(s, cum, loop[:, 0]), np.interp(s, cum, loop[:, 1])])


def subdivide_polygon(corners, spacing):
    """Split every edge of a polygon into pieces no longer than ``spacing``.

    Parameters
    ----------
    corners : array_like, shape (n, 2)
        Polygon corners in order.
    spacing : float
        Maximum piece length.

    Returns
    -------
    numpy.ndarray, shape (m, 2)
        Boundary points; all corners are kept.
    """
    pts = np.asarray(corners, dtype=float)
    out = []
    for a, b in zip(pts, np.roll(pts, -1, axis=0)):
        k = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing - 1e-9)))
        out.append(a + (b - a) * (np.arange(k) / k)[:, None])
    return np.concatenate(out)


def signed_area(loop):
    """Return the signed area of a closed polygon (positive if CCW).

    Parameters
    ----------
    loop : numpy.ndarray, shape (n, 2)
        Polygon vertices.

    Returns
    -------
    float
        Shoelace area.
    """
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def man_outline_dense():
    """Return the densely sampled, counter-clockwise gingerbread man outline.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        Spline samples of the mirrored control outline.
    """
    half = np.asarray(MAN_HALF_OUTLINE, dtype=float)
    left = half[-2:0:-1] * [-1.0, 1.0]
    ctrl = np.vstack([half, left])
    if signed_area(ctrl) < 0:
        ctrl = ctrl[::-1]
    return catmull_rom_closed(ctrl, SPLINE_SAMPLES)


def snapped_limbs(dense):
    """Snap the pivots of limbs marked ``snap`` onto the outline.

    Parameters
    ----------
    dense : numpy.ndarray, shape (n, 2)
        Dense outline samples.

    Returns
    -------
    tuple of Limb
        ``MAN_LIMBS`` with snapped pivots.
    """
    limbs = []
    for limb in MAN_LIMBS:
        if limb.snap:
            k = int(np.argmin(np.linalg.norm(dense - limb.pivot, axis=1)))
            limb = limb._replace(pivot=(float(dense[k, 0]), float(dense[k, 1])))
        limbs.append(limb)
    return tuple(limbs)


def man_boundary(spacing):
    """Resample the man outline so that its first point is the snapped pivot.

    Parameters
    ----------
    spacing : float
        Target boundary edge length.

    Returns
    -------
    boundary : numpy.ndarray, shape (m, 2)
        Counter-clockwise boundary points, ``boundary[0]`` is the pivot.
    limbs : tuple of Limb
        Limbs with snapped pivots.
    """
    dense = man_outline_dense()
    limbs = snapped_limbs(dense)
    start = next(limb.pivot for limb in limbs if limb.snap)
    k = int(np.argmin(np.linalg.norm(dense - start, axis=1)))
    return resample_closed(np.roll(dense, -k, axis=0), spacing), limbs


# ---------------------------------------------------------------------------
# Meshing
# ---------------------------------------------------------------------------


def quality_mesh(boundary, max_area):
    """Quality-triangulate the interior of one closed boundary.

    Parameters
    ----------
    boundary : numpy.ndarray, shape (n, 2)
        Counter-clockwise boundary points (simple polygon).
    max_area : float
        Maximum triangle area.

    Returns
    -------
    vertices : numpy.ndarray, shape (m, 2)
        Mesh vertices; the first ``n`` are the boundary points in order.
    faces : numpy.ndarray, shape (k, 3)
        Counter-clockwise triangles (0-based).
    """
    n = len(boundary)
    segments = np.column_stack([np.arange(n), (np.arange(n) + 1) % n])
    opts = "pq%.1fa%.8fQ" % (MIN_ANGLE_DEG, max_area)
    mesh = triangle.triangulate({"vertices": boundary, "segments": segments}, opts)
    vertices = np.asarray(mesh["vertices"], dtype=float)
    faces = np.asarray(mesh["triangles"], dtype=np.int64)
    return vertices, orient_ccw(vertices, faces)


def triangle_areas(vertices, faces):
    """Return the signed area of every triangle.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Vertex positions.
    faces : numpy.ndarray, shape (k, 3)
        Triangles (0-based).

    Returns
    -------
    numpy.ndarray, shape (k,)
        Signed areas, positive for counter-clockwise triangles.
    """
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    e1, e2 = b - a, c - a
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def orient_ccw(vertices, faces):
    """Flip clockwise triangles so that every face is counter-clockwise.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Vertex positions.
    faces : numpy.ndarray, shape (k, 3)
        Triangles (0-based).

    Returns
    -------
    numpy.ndarray, shape (k, 3)
        Counter-clockwise triangles.
    """
    faces = faces.copy()
    flip = triangle_areas(vertices, faces) < 0
    faces[flip] = faces[flip][:, ::-1]
    return faces


def merge_meshes(parts):
    """Concatenate several meshes into one with shifted face indices.

    Parameters
    ----------
    parts : sequence of (vertices, faces)
        Meshes to merge.

    Returns
    -------
    vertices : numpy.ndarray
        Stacked vertices.
    faces : numpy.ndarray
        Stacked faces, indices offset per part.
    """
    offsets = np.cumsum([0] + [len(v) for v, _ in parts])
    vertices = np.vstack([v for v, _ in parts])
    faces = np.vstack([f + off for (_, f), off in zip(parts, offsets)])
    return vertices, faces


# ---------------------------------------------------------------------------
# Posing
# ---------------------------------------------------------------------------


def rotation(angle):
    """Return the 2 x 2 counter-clockwise rotation matrix.

    Parameters
    ----------
    angle : float
        Angle in radians.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        Rotation matrix.
    """
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def smoothstep(x):
    """Evaluate the cubic smoothstep ``3x^2 - 2x^3`` clamped to [0, 1].

    Parameters
    ----------
    x : numpy.ndarray
        Arguments.

    Returns
    -------
    numpy.ndarray
        Values in [0, 1] with zero slope at both ends.
    """
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def limb_weights(vertices, limb):
    """Blend weight of a limb for every vertex.

    The weight is 0 at and behind the pivot, rises smoothly to 1 over
    ``limb.ramp`` along the limb axis, and is 0 outside the limb's band and
    side.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Start-pose positions.
    limb : Limb
        Limb description.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Weights in [0, 1].
    """
    a = np.radians(limb.axis_deg)
    axis = np.array([np.cos(a), np.sin(a)])
    normal = np.array([-axis[1], axis[0]])
    rel = vertices - np.asarray(limb.pivot)
    along, offset = rel @ axis, rel @ normal
    inside = (limb.side * vertices[:, 0] > 0) & (offset >= limb.band[0]) & (offset <= limb.band[1])
    return np.where(inside, smoothstep(along / limb.ramp), 0.0)


def pose_limbs(vertices, limbs):
    """Rotate every limb about its pivot by its blended angle.

    Each vertex moves to ``pivot + R(w * angle) (v - pivot)``, so the limb is
    rotated rigidly where ``w = 1`` and the joint bends smoothly.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Start-pose positions.
    limbs : sequence of Limb
        Limbs to rotate; their supports must not overlap.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        End-pose positions.
    """
    out = vertices.copy()
    moved = np.zeros(len(vertices), dtype=bool)
    for limb in limbs:
        w = limb_weights(vertices, limb)
        active = w > 0
        if np.any(moved & active):
            raise ValueError("limb %r overlaps another limb" % limb.name)
        moved |= active
        pivot = np.asarray(limb.pivot)
        ang = np.radians(limb.rotation_deg) * w[active]
        rel = vertices[active] - pivot
        c, s = np.cos(ang), np.sin(ang)
        out[active, 0] = pivot[0] + c * rel[:, 0] - s * rel[:, 1]
        out[active, 1] = pivot[1] + s * rel[:, 0] + c * rel[:, 1]
    return out


def rigid_motion(vertices, pivot, angle_deg, translation):
    """Rotate points about a pivot and translate them.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Points.
    pivot : tuple of float
        Centre of rotation.
    angle_deg : float
        Counter-clockwise rotation in degrees.
    translation : tuple of float
        Translation applied after the rotation.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        Moved points.
    """
    p = np.asarray(pivot, dtype=float)
    return (vertices - p) @ rotation(np.radians(angle_deg)).T + p + np.asarray(translation)


def bend_bar(vertices, length, turn_deg):
    """Wrap a straight bar onto a circular arc.

    The bar lies along x in ``[-length/2, length/2]``.  Its centre line is
    mapped onto an arc of the same length that turns counter-clockwise by
    ``turn_deg``; the offset y is mapped along the arc's left normal.  The
    left end stays in place.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)
        Start-pose positions.
    length : float
        Bar length.
    turn_deg : float
        Total turning angle of the bar direction in degrees.

    Returns
    -------
    numpy.ndarray, shape (n, 2)
        Bent positions.
    """
    turn = np.radians(turn_deg)
    radius = length / turn
    phi = (vertices[:, 0] + 0.5 * length) / radius
    r = radius - vertices[:, 1]
    centre = np.array([-0.5 * length, radius])
    return np.column_stack([centre[0] + r * np.sin(phi), centre[1] - r * np.cos(phi)])


# ---------------------------------------------------------------------------
# Assets
# ---------------------------------------------------------------------------


def build_man(spacing, max_area):
    """Mesh and pose the gingerbread man.

    Parameters
    ----------
    spacing : float
        Boundary edge length.
    max_area : float
        Maximum triangle area.

    Returns
    -------
    vertices, faces, pose : numpy.ndarray
        Start mesh and end-pose positions.
    landmarks : dict
        0-based indices ``shoulder`` (raised-arm pivot, on the outline) and
        ``tip`` (outermost +x vertex, the raised arm's hand).
    """
    boundary, limbs = man_boundary(spacing)
    vertices, faces = quality_mesh(boundary, max_area)
    pose = pose_limbs(vertices, limbs)
    tip = int(np.argmax(vertices[:, 0]))
    raised = next(limb for limb in limbs if limb.snap)
    if limb_weights(vertices[tip:tip + 1], raised)[0] < 1.0:
        raise ValueError("the raised arm's tip must move rigidly")
    return vertices, faces, pose, {"shoulder": 0, "tip": tip}


def build_bar():
    """Mesh the straight bar and bend it.

    Returns
    -------
    vertices, faces, pose : numpy.ndarray
        Start mesh and bent positions.
    """
    h, w = 0.5 * BAR_LENGTH, 0.5 * BAR_WIDTH
    corners = ((-h, -w), (h, -w), (h, w), (-h, w))
    vertices, faces = quality_mesh(subdivide_polygon(corners, BAR_EDGE), BAR_MAX_AREA)
    return vertices, faces, bend_bar(vertices, BAR_LENGTH, BAR_TURN_DEG)


def build_two_parts():
    """Mesh the letter L and the bean and move them independently.

    Returns
    -------
    vertices, faces, pose : numpy.ndarray
        Start mesh (two components) and end-pose positions.
    """
    bean = resample_closed(catmull_rom_closed(BEAN_OUTLINE, SPLINE_SAMPLES), TWO_PARTS_EDGE)
    if signed_area(bean) < 0:
        bean = bean[::-1]
    meshes = [quality_mesh(subdivide_polygon(L_CORNERS, TWO_PARTS_EDGE), TWO_PARTS_MAX_AREA),
              quality_mesh(bean, TWO_PARTS_MAX_AREA)]
    poses = [rigid_motion(v, *motion) for (v, _), motion in zip(meshes, TWO_PARTS_MOTIONS)]
    vertices, faces = merge_meshes(meshes)
    return vertices, faces, np.vstack(poses)


#: Decimals of every written coordinate (``%.6f``).
PRECISION = 6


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


def man_comments(name, landmarks):
    """Header comment lines of a gingerbread man OBJ.

    Parameters
    ----------
    name : str
        Asset description.
    landmarks : dict
        Output of :func:`build_man`.

    Returns
    -------
    list of str
        Comment lines.
    """
    return [
        "shapeinterp asset: %s, generated by assets/generate.py (y up)" % name,
        "raised arm: +x side, rotated %g deg; shoulder pivot vertex %d, arm tip vertex %d (0-based)"
        % (RAISED_ARM_DEG, landmarks["shoulder"], landmarks["tip"]),
    ]


#: The waving scene: (time in seconds, pose file or None for the rest pose, raised-arm angle in
#: degrees, easing of the segment that starts there).
WAVE_KEYS = (
    (0.0, None, 0.0, "easeInOutSine"),
    (0.8, "wave_up.txt", 110.0, "easeInOutSine"),
    (1.3, "wave_down.txt", 65.0, "easeInOutSine"),
    (1.8, "wave_up.txt", 110.0, "easeInOutSine"),
    (2.8, None, 0.0, "linear"),
)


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
    _, limbs = man_boundary(MAN_EDGE)
    arm = next(limb for limb in limbs if limb.snap)
    files, keys = {}, []
    for time, name, angle, easing in WAVE_KEYS:
        if name is not None:
            files[name] = format_pose(pose_limbs(vertices, [arm._replace(rotation_deg=angle)]), precision=PRECISION)
        keys.append(SceneKey(time, None if name is None else Path(name), parse_easing(easing)))
    scene = Scene(mesh=Path("man.obj"), keys=tuple(keys), fps=30.0, interpolation="smooth", anchor=0)
    files["wave.json"] = format_scene(scene, "wave.json")
    return files


def generate_all():
    """Build every asset in memory.

    Returns
    -------
    dict of str to str
        File name (relative to the assets directory) to file text.
    """
    files = {}
    v, f, p, marks = build_man(MAN_EDGE, MAN_MAX_AREA)
    files["man.obj"] = obj_text(v, f, man_comments("gingerbread man", marks))
    files["keyframe.txt"] = format_pose(p, precision=PRECISION)
    files.update(wave_files(v))
    v, f, p = build_bar()
    files["bar.obj"] = obj_text(v, f, [
        "shapeinterp asset: bar %g x %g, generated by assets/generate.py" % (BAR_LENGTH, BAR_WIDTH),
        "end pose bar_bent.txt: wrapped on an arc turning %g deg" % BAR_TURN_DEG])
    files["bar_bent.txt"] = format_pose(p, precision=PRECISION)
    v, f, p = build_two_parts()
    files["two_parts.obj"] = obj_text(v, f, [
        "shapeinterp asset: two components (letter L, bean), generated by assets/generate.py",
        "end pose two_parts_pose.txt: L rotated %g deg, bean rotated %g deg and translated"
        % (TWO_PARTS_MOTIONS[0][1], TWO_PARTS_MOTIONS[1][1])])
    files["two_parts_pose.txt"] = format_pose(p, precision=PRECISION)
    v, f, p, marks = build_man(LARGE_EDGE, LARGE_MAX_AREA)
    files["large.obj"] = obj_text(v, f, man_comments("finely meshed gingerbread man", marks))
    files["large_pose.txt"] = format_pose(p, precision=PRECISION)
    return files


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


def stale_files(out_dir):
    """List the assets whose file content differs from the generator output.

    Parameters
    ----------
    out_dir : pathlib.Path
        Directory holding the committed assets.

    Returns
    -------
    list of str
        Names of missing or differing files.
    """
    stale = []
    for name, text in generate_all().items():
        path = out_dir / name
        if not path.is_file() or path.read_bytes() != text.encode("ascii"):
            stale.append(name)
    return stale


# ---------------------------------------------------------------------------
# The textured gingerbread man (issue 14): a drawing, meshed by `shapeinterp mesh`
# ---------------------------------------------------------------------------

#: Pixels per outline unit, margin in pixels, and the supersampling of the drawing (edges are anti-aliased).
DRAWING_SCALE = 200.0
DRAWING_MARGIN = 16
DRAWING_SUPERSAMPLE = 4
#: Colours (RGBA) of the drawing.
DOUGH = (196, 124, 62, 255)
DOUGH_EDGE = (150, 86, 38, 255)
ICING = (255, 250, 240, 255)
PUPIL = (40, 22, 12, 255)
BUTTONS = ((214, 40, 52, 255), (46, 160, 74, 255), (40, 96, 200, 255))
#: Features in outline units (y up): eye centres, button centres, smile centre and radius.
EYES = ((-0.115, 1.235), (0.115, 1.235))
BUTTON_CENTRES = ((0.0, 0.56), (0.0, 0.30), (0.0, 0.04))
SMILE = ((0.0, 1.17), 0.13)
#: Zigzag icing across the wrists (x of the line) and above the feet (y of the line), and its zigzag count.
WRISTS = (-0.74, 0.74)
ANKLES = -1.22
ZIGZAGS = 3
#: ``shapeinterp mesh`` options of the bundled textured mesh.
TEXTURED_TRIANGLES = 1500
#: Key poses of the textured man: rotation (degrees, counter-clockwise) of each limb of ``MAN_LIMBS``, in order.
TEXTURED_KEYS = (
    (45.0, 15.0, -8.0, -8.0),  # a wave begins
    (95.0, 40.0, -20.0, -20.0),  # the keyframe.txt pose: one arm up, the other down, legs swung
    (-30.0, -45.0, 15.0, 15.0),  # the other way round
)
#: Times (seconds) of the textured scene's keys: the rest pose, each key pose in turn, the rest pose again.
TEXTURED_TIMES = (0.0, 0.8, 1.6, 2.6, 3.4)
TEXTURED_FILES = ("man_textured.png", "man_textured.obj", "man_textured.mtl",
                  *("man_textured_key%d.txt" % (i + 1) for i in range(len(TEXTURED_KEYS))), "man_textured.json")


def drawing_frame():
    """The map from outline units to the drawing's pixels.

    Returns
    -------
    to_pixels : callable
        ``(n, 2)`` outline points (y up) to ``(n, 2)`` image pixels (y down).
    size : tuple of int
        Width and height of the image.
    """
    dense = man_outline_dense()
    lo, hi = dense.min(axis=0), dense.max(axis=0)
    size = tuple(int(np.ceil(v)) for v in (hi - lo) * DRAWING_SCALE + 2 * DRAWING_MARGIN)

    def to_pixels(points):
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.column_stack([(points[:, 0] - lo[0]) * DRAWING_SCALE + DRAWING_MARGIN,
                                (hi[1] - points[:, 1]) * DRAWING_SCALE + DRAWING_MARGIN])

    return to_pixels, size


def draw_man():
    """The gingerbread man in colour, with icing, eyes, a smile and buttons, on a transparent background.

    Drawn with Pillow at ``DRAWING_SUPERSAMPLE`` times the size and
    reduced, so the edges are anti-aliased (partial alpha).

    Returns
    -------
    PIL.Image.Image
        RGBA.
    """
    from PIL import Image, ImageDraw

    to_pixels, size = drawing_frame()
    k = DRAWING_SUPERSAMPLE
    big = Image.new("RGBA", (size[0] * k, size[1] * k), (0, 0, 0, 0))
    draw = ImageDraw.Draw(big)

    def px(points):
        return [tuple(p) for p in (to_pixels(points) * k).tolist()]

    def disc(centre, radius, fill):
        (cx, cy), = px([centre])
        r = radius * DRAWING_SCALE * k
        draw.ellipse((cx - r, cy - r, cx + r, cy + r), fill=fill)

    outline = man_outline_dense()
    draw.polygon(px(outline), fill=DOUGH_EDGE)
    inset = outline - 0.035 * _outward_normals(outline)
    draw.polygon(px(inset), fill=DOUGH)
    width = max(1, int(0.024 * DRAWING_SCALE * k))
    for a, b in _icing_bands(inset):
        t = np.linspace(0.0, 1.0, 2 * ZIGZAGS + 1)[:, None]
        across = np.array([b[1] - a[1], a[0] - b[0]]) / np.hypot(*(b - a))
        zigzag = a + t * (b - a) + 0.05 * np.where(np.arange(len(t)) % 2, 1, -1)[:, None] * across
        draw.line(px(zigzag), fill=ICING, width=width, joint="curve")
    for centre in EYES:
        disc(centre, 0.055, ICING)
        disc((centre[0], centre[1] - 0.01), 0.032, PUPIL)
    (cx, cy), radius = SMILE
    box = px([(cx - radius, cy + radius), (cx + radius, cy - radius)])
    draw.arc((*box[0], *box[1]), 25, 155, fill=ICING, width=width)
    for centre, colour in zip(BUTTON_CENTRES, BUTTONS):
        disc(centre, 0.07, ICING)
        disc(centre, 0.052, colour)
    return big.resize(size, Image.LANCZOS)


def _outward_normals(loop):
    """Unit outward normals of a counter-clockwise closed polyline."""
    tangent = np.roll(loop, -1, axis=0) - np.roll(loop, 1, axis=0)
    normal = np.column_stack([tangent[:, 1], -tangent[:, 0]])
    return normal / np.linalg.norm(normal, axis=1, keepdims=True)


def _crossings(loop, axis, value):
    """Sorted coordinates (along the other axis) where a closed polyline crosses ``axis = value``."""
    a, b = loop, np.roll(loop, -1, axis=0)
    hit = (a[:, axis] - value) * (b[:, axis] - value) < 0
    t = (value - a[hit, axis]) / (b[hit, axis] - a[hit, axis])
    return np.sort(a[hit, 1 - axis] + t * (b[hit, 1 - axis] - a[hit, 1 - axis]))


def _icing_bands(loop, inset=0.05):
    """End points of the icing lines across each wrist and above each foot, ``inset`` inside the edge."""
    bands = []
    for x in WRISTS:
        lo, hi = _crossings(loop, 0, x)[[0, -1]]
        bands.append((np.array([x, lo + inset]), np.array([x, hi - inset])))
    xs = _crossings(loop, 1, ANKLES)  # outer and inner edge of each leg, left to right
    for lo, hi in zip(xs[0::2], xs[1::2]):
        bands.append((np.array([lo + inset, ANKLES]), np.array([hi - inset, ANKLES])))
    return bands


def generate_textured():
    """Draw the textured man, mesh it with ``shapeinterp mesh``, pose it into key poses and a scene.

    The key poses rotate the limbs of ``MAN_LIMBS`` (about the same pivots
    as ``keyframe.txt``) by the angles of ``TEXTURED_KEYS``, in the mesh's
    pixels (y up).

    Returns
    -------
    dict of str to bytes
        File name to content: the PNG, the OBJ (with vt), its MTL, one
        pose file per key, and ``man_textured.json``, the scene of the
        rest pose, the keys in turn and the rest pose again.
    """
    import tempfile

    from shapeinterp.app.cli import main as shapeinterp_main
    from shapeinterp.core import read_mesh

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        draw_man().save(tmp / "man_textured.png", optimize=False, compress_level=9)
        code = shapeinterp_main(["mesh", str(tmp / "man_textured.png"), "--out", str(tmp / "man_textured.obj"),
                                 "--triangles", str(TEXTURED_TRIANGLES)])
        if code != 0:
            raise RuntimeError("shapeinterp mesh failed on the drawing")
        files = {name: (tmp / name).read_bytes() for name in TEXTURED_FILES[:3]}
        mesh = read_mesh(tmp / "man_textured.obj")
    to_pixels, size = drawing_frame()
    origin = to_pixels([(0.0, 0.0)])[0] * [1, -1] + [0, size[1]]  # outline (0, 0) in mesh pixels, y up
    model = (mesh.vertices - origin) / DRAWING_SCALE
    limbs = snapped_limbs(man_outline_dense())
    for i, angles in enumerate(TEXTURED_KEYS):
        posed = [limb._replace(rotation_deg=a) for limb, a in zip(limbs, angles)]
        pose = pose_limbs(model, posed) * DRAWING_SCALE + origin
        files["man_textured_key%d.txt" % (i + 1)] = format_pose(pose, precision=PRECISION).encode("ascii")
    poses = (None, *("man_textured_key%d.txt" % (i + 1) for i in range(len(TEXTURED_KEYS))), None)
    keys = tuple(SceneKey(t, None if name is None else Path(name), parse_easing("easeInOutSine"))
                 for t, name in zip(TEXTURED_TIMES, poses))
    scene = Scene(mesh=Path("man_textured.obj"), keys=keys, fps=30.0, interpolation="smooth",
                  image=Path("man_textured.png"))
    files["man_textured.json"] = format_scene(scene, "man_textured.json").encode("ascii")
    return files


def _same_file(path, data):
    """True if ``path`` holds ``data`` (a PNG: the same pixels, however it was compressed)."""
    if not path.is_file():
        return False
    if path.suffix != ".png":
        return path.read_bytes() == data
    import io

    from PIL import Image

    with Image.open(path) as a, Image.open(io.BytesIO(data)) as b:
        return a.mode == b.mode and a.size == b.size and np.array_equal(np.asarray(a), np.asarray(b))


def write_textured(out_dir):
    """Write the textured man's files (see :func:`generate_textured`); returns their paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, data in generate_textured().items():
        (out_dir / name).write_bytes(data)
        written.append(out_dir / name)
    return written


def stale_textured(out_dir):
    """Names of the textured man's files that are missing or differ from the generator's."""
    return [name for name, data in generate_textured().items() if not _same_file(out_dir / name, data)]


def main(argv=None):
    """Command-line entry point.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 1 if ``--check`` found differences.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ASSETS_DIR,
                        help="output directory (default: the repository's assets/)")
    parser.add_argument("--check", action="store_true",
                        help="do not write; exit 1 if any file differs")
    args = parser.parse_args(argv)
    if args.check:
        stale = stale_files(args.out) + stale_textured(args.out)
        for name in stale:
            print("out of date: %s" % (args.out / name), file=sys.stderr)
        return 1 if stale else 0
    for path in write_all(args.out) + write_textured(args.out):
        print("wrote %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())

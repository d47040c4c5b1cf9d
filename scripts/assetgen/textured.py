"""The textured gingerbread man (issue 14): a drawing in colour, meshed by ``shapeinterp mesh``, and its keys."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from shapeinterp.core import Scene, SceneKey, format_pose, format_scene, parse_easing

from .curves import man_outline_dense, snapped_limbs
from .params import PRECISION
from .posing import pose_limbs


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


def build_textured():
    """Draw the textured man, mesh it with ``shapeinterp mesh``, pose it into key poses and a scene.

    The key poses rotate the limbs of ``MAN_LIMBS`` (about the same pivots
    as ``keyframe.txt``) by the angles of ``TEXTURED_KEYS``, in the mesh's
    pixels (y up).

    Returns
    -------
    files : dict of str to bytes
        File name to content: the PNG, the OBJ (with vt), its MTL, one
        pose file per key, and ``man_textured.json``, the scene of the
        rest pose, the keys in turn and the rest pose again.
    mesh : shapeinterp.core.Mesh
        The OBJ, read.
    key_poses : callable
        ``key_poses(vertices) -> dict`` of each key pose file's name to its
        (n, 2) positions, for a mesh of these rest vertices (pixels, y up).
    """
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
    for name, pose in key_poses(mesh.vertices).items():
        files[name] = format_pose(pose, precision=PRECISION).encode("ascii")
    poses = (None, *("man_textured_key%d.txt" % (i + 1) for i in range(len(TEXTURED_KEYS))), None)
    keys = tuple(SceneKey(t, None if name is None else Path(name), parse_easing("easeInOutSine"))
                 for t, name in zip(TEXTURED_TIMES, poses))
    scene = Scene(mesh=Path("man_textured.obj"), keys=keys, fps=30.0, interpolation="smooth",
                  image=Path("man_textured.png"))
    files["man_textured.json"] = format_scene(scene, "man_textured.json").encode("ascii")
    return files, mesh, key_poses


def key_poses(vertices):
    """The key poses of the textured man for its mesh's rest vertices (pixels, y up).

    Parameters
    ----------
    vertices : numpy.ndarray, shape (n, 2)

    Returns
    -------
    dict of str to numpy.ndarray, shape (n, 2)
        ``man_textured_key1.txt`` ... to its positions: the limbs of
        ``MAN_LIMBS`` rotated by the angles of ``TEXTURED_KEYS``.
    """
    to_pixels, size = drawing_frame()
    origin = to_pixels([(0.0, 0.0)])[0] * [1, -1] + [0, size[1]]  # outline (0, 0) in mesh pixels, y up
    model = (np.asarray(vertices, dtype=float) - origin) / DRAWING_SCALE
    limbs = snapped_limbs(man_outline_dense())
    poses = {}
    for i, angles in enumerate(TEXTURED_KEYS):
        posed = [limb._replace(rotation_deg=a) for limb, a in zip(limbs, angles)]
        poses["man_textured_key%d.txt" % (i + 1)] = pose_limbs(model, posed) * DRAWING_SCALE + origin
    return poses


def generate_textured():
    """The textured man's files (the ``files`` of :func:`build_textured`): file name to bytes."""
    return build_textured()[0]



def write_textured(out_dir):
    """Write the textured man's files (see :func:`generate_textured`); returns their paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, data in generate_textured().items():
        (out_dir / name).write_bytes(data)
        written.append(out_dir / name)
    return written

"""Drawings made with Pillow for the meshing tests, and measures of a mesh over its drawing."""

from __future__ import annotations

import warnings

import numpy as np
from PIL import Image, ImageDraw

from shapeinterp import core
from shapeinterp.core.drawing import mesh_drawing


W, H = 240, 200
CLEAR = (0, 0, 0, 0)


# --- pictures -------------------------------------------------------------------------------

def canvas():
    image = Image.new("RGBA", (W, H), CLEAR)
    return image, ImageDraw.Draw(image)


def disc_with_hole():
    image, draw = canvas()
    draw.ellipse((30, 20, 210, 180), fill=(200, 120, 40, 255))
    draw.ellipse((90, 70, 150, 130), fill=CLEAR)
    return image


def two_blobs():
    image, draw = canvas()
    draw.ellipse((10, 30, 100, 150), fill=(255, 0, 0, 255))
    draw.rounded_rectangle((130, 40, 230, 180), radius=20, fill=(0, 0, 255, 255))
    return image


def star():
    image, draw = canvas()
    t = np.arange(10) * np.pi / 5 + np.pi / 2
    r = np.where(np.arange(10) % 2 == 0, 90, 38)
    draw.polygon(list(zip(120 + r * np.cos(t), 100 - r * np.sin(t))), fill=(250, 200, 0, 255))
    return image


def s_curve(width):
    image, draw = canvas()
    s = np.linspace(0, 1, 200)
    draw.line(list(zip(40 + 160 * s, 100 + 60 * np.sin(2 * np.pi * s))), fill=(0, 0, 0, 255), width=width,
              joint="curve")
    return image


#: name: (picture, components, holes)
PICTURES = {
    "disc with a hole": (disc_with_hole, 1, 1),
    "two separate blobs": (two_blobs, 2, 0),
    "star": (star, 1, 0),
    # one pixel wider than a 5-pixel stroke, the thinnest whose traced outline (through the midpoints
    # between pixel centres) stays below 5% over the background: at 3 px it is 5.4% before any simplification
    "thin S-curve": (lambda: s_curve(6), 1, 0),
}


def save(image, tmp_path, name="drawing.png"):
    path = tmp_path / name
    image.save(path)
    return path


def mesh_quietly(path, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", core.InputWarning)
        return mesh_drawing(path, **options)


# --- measures -------------------------------------------------------------------------------

def coverage(V, F, w, h, sub=1, eps=1e-9):
    """How many triangles cover each sample point: ``sub`` x ``sub`` samples per pixel, rows from the top."""
    count = np.zeros((h * sub, w * sub), np.int32)
    for a, b, c in V[F]:
        lo, hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
        c0, c1 = max(int(np.floor(lo[0] * sub - 0.5)), 0), min(int(np.ceil(hi[0] * sub - 0.5)), w * sub - 1)
        r0, r1 = max(int(np.floor((h - hi[1]) * sub - 0.5)), 0), min(int(np.ceil((h - lo[1]) * sub - 0.5)),
                                                                     h * sub - 1)
        if c1 < c0 or r1 < r0:
            continue
        cc, rr = np.meshgrid(np.arange(c0, c1 + 1), np.arange(r0, r1 + 1))
        px, py = (cc + 0.5) / sub, h - (rr + 0.5) / sub
        det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
        l1 = ((px - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (py - a[1])) / det
        l2 = ((b[0] - a[0]) * (py - a[1]) - (px - a[0]) * (b[1] - a[1])) / det
        inside = (l1 >= -eps) & (l2 >= -eps) & (1 - l1 - l2 >= -eps)
        count[rr[inside], cc[inside]] += 1
    return count


def uncovered_pixels(mesh, mask):
    return int((mask & (coverage(mesh.vertices, mesh.faces, mask.shape[1], mask.shape[0]) == 0)).sum())


def area_over_background(mesh, mask, sub=4):
    covered = coverage(mesh.vertices, mesh.faces, mask.shape[1], mask.shape[0], sub) > 0
    background = ~np.repeat(np.repeat(mask, sub, axis=0), sub, axis=1)
    return (covered & background).sum() / covered.sum()


def min_angles(V, F):
    def angle(p, q, r):
        u, v = q - p, r - p
        return np.degrees(np.arctan2(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]), (u * v).sum(axis=1)))
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.minimum(np.minimum(angle(a, b, c), angle(b, c, a)), angle(c, a, b))


def holes(mesh):
    """Boundary loops that are not a component's outer boundary (each component has one)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    edges = np.sort(mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    boundary = unique[counts == 1]
    n = mesh.n_vertices
    graph = coo_matrix((np.ones(len(boundary)), (boundary[:, 0], boundary[:, 1])), shape=(n, n))
    on = np.zeros(n, bool)
    on[boundary.ravel()] = True
    loops = connected_components(graph, directed=False)[1][on]
    return len(np.unique(loops)) - mesh.components()[1]


def opaque(image, threshold=128):
    return np.asarray(image)[..., 3] >= threshold

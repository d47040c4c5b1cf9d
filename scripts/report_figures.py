"""Redraw figures 1-3 of the report the project grew from, with the renderer and the core.

The report (``../shared/seed/shape-interpolation-report.md``) shows:

1. the start mesh and the end pose (its Figure 1a and 1b);
2. middle steps of linear interpolation against ARAP (Figure 2a, 2b);
3. its first attempt's WRONG rotation angle, ``theta = arccos(cos theta)``,
   which loses the sign so that triangles meant to turn clockwise turn
   anticlockwise (Figure 3), here beside the correct ARAP result.

The data are the report's own ``man.obj`` and ``keyframe.txt`` when
``../shared/seed-data`` is beside the repository (the mirrored keyframe is
corrected on loading, as everywhere in the tool), else the bundled
gingerbread man. The wrong angle lives only here, as a contrast: the core
has none of it.

Files written (in ``docs/`` unless ``--out`` says otherwise):
``report_fig1.png``, ``report_fig2.png``, ``report_fig3.png``.

Usage::

    .venv/bin/python scripts/report_figures.py [--out docs] [--bundled] [--size 360]
"""

from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import numpy as np

from shapeinterp.app.export import ExportJob, export_animation
from shapeinterp.app.loading import default_files, load_input
from shapeinterp.app.render import FrameRenderer, Panel, bounds_of, contact_sheet
from shapeinterp.core import ARAPInterpolator

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT.parent / "shared" / "seed-data"
#: Times of figure 2's middle steps, and of figure 3's two columns.
STEPS = (0.0, 0.25, 0.5, 0.75, 1.0)
WRONG_TIMES = (0.5, 1.0)


class ArccosARAP(ARAPInterpolator):
    """ARAP with the report's first, wrong rotation angle: ``theta = arccos(cos theta)``, never negative.

    The stretch of each triangle is the true one; only the sign of its
    rotation is lost, so a triangle meant to turn clockwise turns
    anticlockwise by the same amount. A contrast for figure 3, not a method.
    """

    _arccos = None

    @property
    def ideal(self):
        """core.IdealMaps : the true maps with every angle replaced by ``arccos(cos theta)``."""
        if self._arccos is None:
            maps = copy.copy(ARAPInterpolator.ideal.fget(self))
            maps.theta = np.arccos(np.cos(maps.theta))
            self._arccos = maps
        return self._arccos

    def at(self, t, anchor=None):
        """The frame at t, solved at every t: at t = 0 and 1 the core returns the input poses,
        which are the minimisers for the true angles only, not for these."""
        return self._solve(float(t))


def input_files(bundled=False):
    """The mesh and pose to draw: the report's seed data if present (and not ``bundled``), else the bundled man.

    Parameters
    ----------
    bundled : bool

    Returns
    -------
    (pathlib.Path, pathlib.Path)
    """
    if not bundled and (SEED / "man.obj").is_file() and (SEED / "keyframe.txt").is_file():
        return SEED / "man.obj", SEED / "keyframe.txt"
    return default_files()


def figure1(loaded, size):
    """The start mesh and the end pose, side by side, in one view."""
    P, Q = loaded.mesh.vertices, loaded.pose.positions
    renderer = FrameRenderer(loaded.mesh.faces, bounds_of([P, Q]), (size, size), panels=2)
    return renderer.render([Panel(P, f"start mesh ({Path(loaded.mesh.path).name})"),
                            Panel(Q, f"end pose ({Path(loaded.pose.path).name})")])


def figure2(loaded, size, out):
    """Middle steps, linear (top row) against ARAP (bottom row), written by the command line's contact sheet."""
    job = ExportJob(mesh=loaded.mesh, Q=loaded.pose.positions, out=out, format="png", size=(size, size),
                    side_by_side=True, times=STEPS)
    return export_animation(job)


def figure3(loaded, size):
    """The wrong angle (top row) beside the correct ARAP (bottom row), at :data:`WRONG_TIMES`.

    Each picture has the start (blue) and end (orange) outlines under it, so
    the wrong row's miss of the end pose shows at t = 1.
    """
    mesh, Q = loaded.mesh, loaded.pose.positions
    rows = [(ArccosARAP(mesh.vertices, Q, mesh.faces), "wrong: arccos angle"),
            (ARAPInterpolator(mesh.vertices, Q, mesh.faces), "ARAP (correct)")]
    frames = [[(interp.at(t), label, t) for t in WRONG_TIMES] for interp, label in rows]
    box = bounds_of([mesh.vertices, Q] + [X for row in frames for X, _, _ in row])
    renderer = FrameRenderer(mesh.faces, box, (size, size), outlines=(mesh.vertices, Q))
    pictures = [renderer.render([Panel(X, label)], t) for row in frames for X, label, t in row]
    return contact_sheet(pictures, len(WRONG_TIMES))


def main(argv=None):
    """Write the three figures.

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        The exit code.
    """
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs", help="folder of the figures (default: docs)")
    parser.add_argument("--bundled", action="store_true", help="draw the bundled man even if the seed data is there")
    parser.add_argument("--size", type=int, default=360, help="side of one picture in pixels (default: 360)")
    args = parser.parse_args(argv)
    mesh_path, pose_path = input_files(args.bundled)
    loaded = load_input(mesh_path, pose_path)
    args.out.mkdir(parents=True, exist_ok=True)
    paths = [args.out / f"report_fig{i}.png" for i in (1, 2, 3)]
    figure1(loaded, args.size).save(paths[0])
    figure2(loaded, args.size, paths[1])
    figure3(loaded, args.size).save(paths[2])
    print(f"figures of {mesh_path} and {pose_path}:")
    for path in paths:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

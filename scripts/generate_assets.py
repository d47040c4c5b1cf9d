"""Generate the example meshes and end poses shipped in ``assets/``.

Every asset is built from the parameter constants of ``assetgen/params.py``
(the package beside this script): outline control points, limb pivots and
rotation angles, and target edge lengths / triangle areas for Shewchuk's
Triangle (``triangle`` package). The output is deterministic: no randomness
is used and all coordinates are written with fixed ``%.6f`` formatting (the
core's writers with ``precision=6``), so running the script twice writes the
same bytes. Another version of Triangle, numpy or scipy may place a mesh's
interior points differently: ``--check`` (and ``tests/test_assets.py``)
compare what the generator decides instead of bytes (``assetgen/compare.py``).

The package's modules: ``params`` (the constants), ``curves`` (splines and
the outline), ``meshing`` (Triangle), ``posing`` (limbs, rigid motions, the
bent bar), ``shapes`` (each mesh and its pose), ``files`` (their text and
the waving scene), ``compare`` (the check of committed files, the textured
man's too) and ``textured`` (the drawing, its mesh and its keys).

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
    .venv/bin/python scripts/generate_assets.py --check    # exit 1 if committed files are not as generated

Needs the ``triangle`` package (a test dependency: ``pip install -e '.[test]'``).
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path

#: The repository's assets folder, which this script writes by default.
ASSETS_DIR = Path(__file__).resolve().parents[1] / "assets"
#: The package of the generator's modules, beside this script.
PACKAGE = Path(__file__).resolve().parent / "assetgen"


def load_package():
    """The ``assetgen`` package beside this script, loaded once, however this script was loaded.

    Run as ``python scripts/generate_assets.py`` its folder is on the import
    path, but not when a test loads this file by its path; the package is
    then loaded from its file.
    """
    if "assetgen" not in sys.modules:
        spec = importlib.util.spec_from_file_location("assetgen", PACKAGE / "__init__.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules["assetgen"] = module
        spec.loader.exec_module(module)
    return sys.modules["assetgen"]


load_package()

from assetgen.compare import committed_problems, stale_files, stale_textured, textured_problems  # noqa: E402
from assetgen.curves import (catmull_rom_closed, man_boundary, man_outline_dense, resample_closed,  # noqa: E402
                             signed_area, snapped_limbs, subdivide_polygon)
from assetgen.files import WAVE_KEYS, asset_files, generate_all, obj_text, pose_text, wave_files, write_all  # noqa: E402
from assetgen.meshing import components, merge_meshes, orient_ccw, quality_mesh, triangle_areas  # noqa: E402
from assetgen.params import *  # noqa: E402,F401,F403  (every parameter, by the names it had before the split)
from assetgen.posing import bend_bar, limb_weights, pose_limbs, rigid_motion, rotation, smoothstep  # noqa: E402
from assetgen.shapes import (MeshAsset, bar_asset, build_bar, build_man, build_two_parts, man_asset,  # noqa: E402
                             man_comments, mesh_assets, two_parts_asset)
from assetgen.textured import (TEXTURED_FILES, build_textured, draw_man, generate_textured,  # noqa: E402
                               key_poses, write_textured)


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

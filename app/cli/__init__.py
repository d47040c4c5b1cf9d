"""The ``shapeinterp`` command line.

::

    shapeinterp                          # the app on the bundled gingerbread man
    shapeinterp MESH POSE                # the app on these files
    shapeinterp info MESH POSE [--json]
    shapeinterp render MESH POSE --out anim.gif|anim.mp4|DIR [options]
    shapeinterp render MESH POSE --t 0,0.5,1 --out sheet.png [options]
    shapeinterp export MESH POSE --out DIR [--format obj|txt|json] [options]
    shapeinterp info|render|export SCENE.json ...               # a scene (app.scenes)
    shapeinterp info|render|export MESH POSE1 POSE2 ... [--times T ...] [--easing NAME]
    shapeinterp mesh IMAGE --out mesh.obj [options]   # see app/cli/mesh.py
    shapeinterp --version

The first word that is not an option decides: ``info``, ``render``,
``export`` or ``mesh`` run that command; an existing file, or a word that looks like a
path (it has a ``/`` or a ``.``), is the mesh of the app (write ``./info``
for a mesh file called ``info``); any other word is an unknown command.

Renders and exports that run longer than a second show a progress bar
(tqdm) on a terminal's stderr: frames done, rate, time left, then the
encoding of a GIF or MP4 as its own stage; nothing with ``--quiet`` or when
stderr is not a terminal.

Exit codes: 0 success; 2 bad input or bad option (one line on stderr,
naming the file and line); 130 interrupted (SIGINT) or cancelled, 143
SIGTERM, 129 SIGHUP (128 + the signal; see :mod:`app.signals`); 1 anything
else, e.g. a full disk (one line; the traceback too with ``--log-level
debug``). Outputs appear
only when complete (see :mod:`app.atomic`). Nothing here imports Dear
PyGui: the app's module is imported only when the app is started.

One module per command, as in meshio's command line: :mod:`.info`,
:mod:`.render`, :mod:`.export`, :mod:`.mesh` and :mod:`.launch` (the app),
their shared option types in :mod:`.arguments`, the render and export job
in :mod:`.jobs`, and :func:`main` in :mod:`.dispatch`.
"""

from .dispatch import SUBCOMMANDS, main

__all__ = ["main", "SUBCOMMANDS"]

"""Opening files beside the window: the document shown stays usable while the next one is built.

A mixin of :class:`app.state.AppState`. Every action that opens a new
document (:mod:`app.state_files`: a mesh and its pose, a scene, a recent
file, a mesh made from an image, an autosave recovered) hands
:meth:`LoadActions._load` what reads and builds it and what shows it. In
the app (``AppState(background=True)``) the reading and building, the
slow part (the files, the interpolators and their ARAP factorization),
runs in a worker thread (:class:`app.loading_task.LoadTask`): the status
line says "loading NAME...", the document shown stays usable, and
:meth:`LoadActions.poll_load`, which the view's loop calls every frame,
shows the new document between two frames once it is built. Opening
another file meanwhile replaces the pending one (the last asked for
wins); Esc forgets it. Headless (tests, scripts) everything happens at
once, so an action's return value says whether the file opened.
"""

from __future__ import annotations

import logging

from ..core import ShapeInterpError
from .atomic import OutputError
from .loading_task import LoadTask

__all__ = ["LoadActions"]

LOG = logging.getLogger(__name__)


class LoadActions:
    """Loading files in the background (mixed into :class:`app.state.AppState`)."""

    @property
    def loading(self):
        """str or None : the file being opened in the background (the status line says "loading NAME...")."""
        return None if self.load_task is None else self.load_task.name

    def _load(self, name, build, install):
        """Open a new document: ``build()`` reads the files and builds it, ``install(built)`` shows it.

        In the app (:attr:`background`) ``build`` runs in a worker thread
        while the document shown stays usable, and :meth:`poll_load`, every
        frame, installs what it built; a load still under way is replaced
        by this one (its result is dropped). Otherwise both run now.
        Errors keep the document shown and set :attr:`error`.

        Returns
        -------
        bool
            What ``install`` returned (False on an error), or True once
            started in the background.
        """
        if self.load_task is not None:
            LOG.info("loading %s instead of %s", name, self.load_task.name)
        else:
            self._before_load = (self.status_message, None)
        doc = self.document
        self._before_load = (self._before_load[0], (id(doc), doc.revision, self.modified))
        self.load_task = LoadTask(name, build, install).start(self.background)
        if not self.background:
            return self.poll_load()
        self.status_message = f"loading {name}..."
        LOG.info("%s", self.status_message)
        self._changed()
        return True

    def poll_load(self):
        """Every frame: show the document a background load has built, or its error (the document shown stays).

        Changes made to the document shown while it loaded are not lost:
        it asks first then (Save / Discard / Cancel), as opening did.

        Returns
        -------
        bool
            A load ended now and its document is shown.
        """
        task = self.load_task
        if task is None or not task.done:
            return False
        self.load_task = None
        status, before = self._before_load
        if self.status_message == f"loading {task.name}...":
            self.status_message = status
        error = task.error
        if error is not None:
            if not isinstance(error, (ShapeInterpError, OSError, OutputError)):
                if not self.background:
                    raise error  # a defect, as it was before loads could run in a thread
                LOG.error("loading %s failed", task.name, exc_info=error)
            return self._fail(error)
        doc = self.document
        if (id(doc), doc.revision, self.modified) != before:  # edited while it loaded: ask before it goes
            return self._guarded(f"open {task.name}", lambda: task.install(task.result))
        return bool(task.install(task.result))

    def cancel_load(self):
        """Esc while a file loads: forget it (the document shown stays); True if one was loading."""
        task, self.load_task = self.load_task, None
        if task is None:
            return False
        if self.status_message == f"loading {task.name}...":
            self.status_message = self._before_load[0]
        LOG.info("loading %s cancelled", task.name)
        self._changed()
        return True

    def cancel_gesture(self):
        """Esc: drop a drag under way (:meth:`app.state_keys.KeyActions.cancel_gesture`), else a file loading;
        True if either."""
        return super().cancel_gesture() or self.cancel_load()

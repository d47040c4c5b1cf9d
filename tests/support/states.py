"""Small app states for tests: a grid mesh with a rotated, stretched end pose."""

from __future__ import annotations

import numpy as np

from shapeinterp.core import Mesh

__all__ = ["square", "dead_folder", "as_if_killed"]


def square(n=3):
    """A small n x n grid mesh and a rotated, stretched end pose: ``(core.Mesh, (n*n, 2) array)``."""
    x, y = np.meshgrid(np.arange(n, dtype=float), np.arange(n, dtype=float))
    V = np.column_stack([x.ravel(), y.ravel()])
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    angle = 0.8
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    Q = (V * [1.5, 1.0]) @ R.T + [3.0, 1.0]
    return Mesh.from_arrays(V, F), Q


def dead_folder(root):
    """An autosave folder name (``PID-START``) of a process that cannot run: a PID above the system's largest."""
    try:
        pid_max = int(open("/proc/sys/kernel/pid_max").read())
    except OSError:
        pid_max = 4_194_304
    return root / f"{pid_max + 1}-1"


def as_if_killed(state):
    """Leave ``state``'s autosave as a killed app leaves it: its folder renamed to :func:`dead_folder`'s, which
    the next start offers to recover. Returns that folder."""
    folder = state.autosaver.folder
    dead = dead_folder(folder.parent)
    folder.rename(dead)
    return dead

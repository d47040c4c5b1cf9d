"""Hovering: the triangle under the pointer (in either mesh, side by side), or one named elsewhere.

:func:`hover_at` is what the canvas outlines and labels; ``app/gui/`` draws it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..picking import triangle_at
from .transform import CanvasTransform

__all__ = ["HoverTarget", "hover_at"]


class HoverTarget(NamedTuple):
    """A hovered triangle.

    Attributes
    ----------
    face : int or None
        None: nothing hovered.
    frame : app.state.Frame
        The frame it belongs to (the twin's, side by side).
    shift : (2,) float array or float
        World offset of that frame as drawn (0 for the current method's).
    at : (2,) float array or None
        Canvas pixels to label it at: the pointer, else the triangle's centre.
    """

    face: int | None
    frame: object
    shift: object
    at: object


def hover_at(state, transform: CanvasTransform, mouse=None, face=None, pick=True) -> HoverTarget:
    """The triangle under canvas pixel ``mouse`` (or, without a pointer, triangle ``face``).

    Parameters
    ----------
    state : app.state.AppState
    transform : CanvasTransform
    mouse : (2,) array_like, optional
        The pointer on the canvas (None: not on it).
    face : int, optional
        Without a pointer: the triangle to show (a bar of the per-triangle plot, the focused one).
    pick : bool
        Look under the pointer (False: a mesh too large to hover, nothing is under it).

    Returns
    -------
    HoverTarget
    """
    frame = state.frame()
    shift, at = 0.0, None if mouse is None else np.asarray(mouse, dtype=np.float64)
    if at is not None:
        face = None
    if at is not None and pick:
        world = transform.screen_to_world(at)
        face = triangle_at(frame.X, state.mesh.faces, world, frame.distortion.inverted)
        twin = state.twin()
        if face is None and twin is not None:  # the other method, beside
            face = triangle_at(twin.frame.X, state.mesh.faces, world - twin.offset, twin.frame.distortion.inverted)
            if face is not None:
                frame, shift = twin.frame, twin.offset
    if face is not None and at is None:  # label it beside the triangle itself
        at = transform.world_to_screen(frame.X[state.mesh.faces[face]].mean(axis=0))
    return HoverTarget(face, frame, shift, at)

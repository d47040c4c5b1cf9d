"""Closed-form best rotations in the complex plane, per group (the local steps of :mod:`core.deform`)."""

from __future__ import annotations

import numpy as np

from .arraytypes import AnyArray, ComplexArray

__all__ = ["rotation_fit", "group_sum", "unit_rotation"]


def rotation_fit(src: ComplexArray, dst: ComplexArray, labels: AnyArray,
                 count: int) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
    """Unit complex u per group minimising ``sum |u (src - mean) - (dst - mean)|^2`` (1 where undetermined).

    src, dst : (k,) complex arrays; labels : (k,) int array of groups 0..count-1.
    """
    size = np.maximum(np.bincount(labels, minlength=count), 1)
    ms, md = group_sum(src, labels, count) / size, group_sum(dst, labels, count) / size
    s = group_sum(np.conj(src - ms[labels]) * (dst - md[labels]), labels, count)
    return unit_rotation(s), ms, md


def group_sum(values: ComplexArray, labels: AnyArray, count: int) -> ComplexArray:
    """Sums of complex values per group."""
    return (np.bincount(labels, values.real, minlength=count)
            + 1j * np.bincount(labels, values.imag, minlength=count))


def unit_rotation(q: ComplexArray, fallback: ComplexArray | None = None) -> ComplexArray:
    """q / |q|, with ``fallback`` (default 1) where q is 0: any rotation is as good there."""
    r = np.abs(q)
    zero = r == 0
    r[zero] = 1.0
    u = q / r
    u[zero] = 1.0 if fallback is None else fallback[zero]
    return u

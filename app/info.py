"""The ``shapeinterp info`` report: counts, mirroring, rotation and distortion summary.

:func:`info_report` collects it as JSON-ready data, :func:`format_info`
lays it out as a table. Indices are 0-based.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, SupportsFloat

import numpy as np

from ..core import MEASURES, Interpolator, display_path
from ..core.anchor import Anchor
from .export import make_interpolator
from .loading import LoadedInput, collected_warnings

__all__ = ["info_report", "format_info", "distortion_lines", "distortion_summary"]


def info_report(loaded: LoadedInput, mirror: str = "auto", anchor: Anchor | Sequence[int] | None = None,
                weights: str = "uniform", samples: int = 101, turns: int = 0) -> dict[str, Any]:
    """Everything ``shapeinterp info`` shows, as plain data.

    Parameters
    ----------
    loaded : app.loading.LoadedInput
    mirror : str
        The ``--mirror`` choice the pose was read with.
    anchor, weights
        ARAP options; anchor None is the core's default.
    samples : int
        Times sampled in [0, 1] for the distortion summary.
    turns : int
        Extra whole turns of the rotation (the core's ``turns``).

    Returns
    -------
    dict
        JSON-ready; indices are 0-based; non-finite numbers are None.
    """
    mesh, pose = loaded.mesh, loaded.pose
    labels, count = mesh.components()
    with collected_warnings("cli") as notes:  # an ill-conditioned system, a mirror-image pose
        arap = make_interpolator(mesh, pose.positions, "arap", anchor, weights, turns)
    theta = np.degrees(np.abs(arap.ideal.theta))
    worst = int(np.argmax(theta))
    linear = make_interpolator(mesh, pose.positions, "linear", turns=turns)
    return {
        "mesh": str(mesh.path), "pose": str(pose.path),
        "vertices": mesh.n_vertices, "triangles": mesh.n_faces, "components": int(count),
        "unused_vertices": {"count": len(mesh.unused_vertices), "indices": mesh.unused_vertices.tolist()},
        "mirror": {"option": mirror, "applied": pose.mirrored,
                   "detected": bool(pose.mirrored) and mirror == "auto"},
        "inverted_end_triangles": int(pose.inverted),
        "max_rotation": {"degrees": float(theta[worst]), "triangle": worst},
        "turns": int(turns),
        "distortion": {"samples": int(samples), "anchor": arap.anchor, "weights": weights,
                       "linear": distortion_summary(linear, samples), "arap": distortion_summary(arap, samples)},
        "warnings": list(loaded.warnings) + notes,
    }


def distortion_summary(interp: Interpolator, samples: int) -> dict[str, Any]:
    """The max and mean of each distortion measure over ``samples`` times, as the ``info`` report gives them.

    Parameters
    ----------
    interp : Interpolator
        Anything with ``distortion_summary(samples)`` (a two-pose or a key interpolator).
    samples : int

    Returns
    -------
    dict
        ``{measure: {"max": float or None, "mean": float or None}, "inverted_max": int}``; None
        stands for a value that is not finite (JSON has no infinity).
    """
    summary = interp.distortion_summary(samples)
    out: dict[str, Any] = {
        name: {"max": _finite(np.max(summary.max[name])), "mean": _finite(np.mean(summary.mean[name]))}
        for name in MEASURES}
    out["inverted_max"] = int(summary.inverted.max())
    return out


def _finite(value: SupportsFloat) -> float | None:
    value = float(value)
    return value if np.isfinite(value) else None


def format_info(report: dict[str, Any]) -> str:
    """The ``info`` report as a plain-text table.

    Parameters
    ----------
    report : dict
        From :func:`info_report`.

    Returns
    -------
    str
    """
    unused = report["unused_vertices"]
    indices = ", ".join(map(str, unused["indices"][:10])) + (", ..." if unused["count"] > 10 else "")
    rows = [
        ("mesh", display_path(report["mesh"])), ("pose", display_path(report["pose"])),
        ("vertices", report["vertices"]), ("triangles", report["triangles"]),
        ("components", report["components"]),
        ("unused vertices", f"{unused['count']}" + (f" (index {indices})" if unused["count"] else "")),
        ("mirrored pose", _mirror_text(report["mirror"])),
        ("inverted end pose", f"{report['inverted_end_triangles']} of {report['triangles']} triangles"),
        ("largest rotation", f"{report['max_rotation']['degrees']:.2f} degrees "
                             f"(triangle index {report['max_rotation']['triangle']})"),
    ]
    if report.get("turns"):
        rows.append(("extra turns", f"{report['turns']} (--turns)"))
    lines = [f"{name:<19} {value}" for name, value in rows]
    return "\n".join(lines + distortion_lines(report, "t in [0, 1]", "t"))


def distortion_lines(report: dict[str, Any], span: str, over: str) -> list[str]:
    """The distortion table and the notes of a report, as lines.

    Parameters
    ----------
    report : dict
        With ``distortion`` (both methods' summaries) and ``warnings``.
    span, over : str
        What the samples cover and what the max and mean are over, e.g.
        ``"t in [0, 1]"`` and ``"t"``.

    Returns
    -------
    list of str
    """
    d = report["distortion"]
    lines = ["", f"distortion over {span} ({d['samples']} samples; max and mean over {over} of the per-frame "
             "max and mean)", f"{'':<19} {'linear max':>12} {'linear mean':>12} {'ARAP max':>12} {'ARAP mean':>12}"]
    for name in MEASURES:
        cells = [_num(d[m][name][k]) for m in ("linear", "arap") for k in ("max", "mean")]
        lines.append(f"{name:<19} " + " ".join(f"{c:>12}" for c in cells))
    lines.append(f"{'inverted (max)':<19} {d['linear']['inverted_max']:>12} {'':>12} {d['arap']['inverted_max']:>12}")
    if report["warnings"]:
        lines += ["", "notes:"] + [f"  {w}" for w in report["warnings"]]
    return lines


def _mirror_text(mirror: dict[str, Any]) -> str:
    axis = {"flip-y": "y -> -y", "flip-x": "x -> -x"}
    if mirror["detected"]:
        return f"yes: detected and corrected ({mirror['applied']}, {axis[mirror['applied']]})"
    if mirror["applied"]:
        return f"reflected by --mirror {mirror['applied']} ({axis[mirror['applied']]})"
    return "not checked (--mirror never)" if mirror["option"] == "never" else "no"


def _num(value: float | None) -> str:
    return "inf" if value is None else f"{value:.4g}"

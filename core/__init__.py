"""shapeinterp core: 2D triangle-mesh shape interpolation.

Mesh and pose I/O with clear errors, linear and as-rigid-as-possible
interpolators (factor once, solve per frame) and per-triangle distortion.
No GUI code lives here.

>>> from core import read_mesh, read_pose, ARAPInterpolator   # doctest: +SKIP
>>> mesh = read_mesh("man.obj")                               # doctest: +SKIP
>>> Q = read_pose("keyframe.txt", mesh)                       # doctest: +SKIP
>>> X = ARAPInterpolator(mesh.vertices, Q, mesh.faces).at(0.5)  # doctest: +SKIP
"""

from .anchor import default_anchor, parse_anchor, resolve_anchor
from .distortion import MEASURES, Distortion, DistortionSummary
from .errors import (
    AnchorError,
    ArrayError,
    BinaryFileError,
    DegenerateTriangleError,
    EmptyFileError,
    FaceIndexError,
    FaceMismatchError,
    InputError,
    InputWarning,
    LimitError,
    ParseError,
    ShapeInterpError,
    VertexCountError,
)
from .ideal import IdealMaps
from .interpolate import WEIGHTS, ARAPInterpolator, LinearInterpolator, interpolate_frame
from .mesh import Mesh
from .obj import parse_obj, read_mesh
from .pose import MIRROR_CHOICES, Pose, load_pose, parse_keyframe, read_pose
from .obj import format_obj, write_obj
from .pose import format_pose, write_pose
from .distortion import MEASURE_INFO, Measure, measure_info

__all__ = [
    "read_mesh", "parse_obj", "read_pose", "load_pose", "parse_keyframe", "Mesh", "Pose",
    "LinearInterpolator", "ARAPInterpolator", "IdealMaps", "interpolate_frame",
    "parse_anchor", "default_anchor", "resolve_anchor",
    "Distortion", "DistortionSummary", "MEASURES", "WEIGHTS", "MIRROR_CHOICES",
    "ShapeInterpError", "InputError", "ParseError", "EmptyFileError", "BinaryFileError",
    "FaceIndexError", "DegenerateTriangleError", "VertexCountError", "FaceMismatchError",
    "LimitError", "ArrayError", "AnchorError", "InputWarning",
    "format_obj", "write_obj", "format_pose", "write_pose", "Measure", "MEASURE_INFO", "measure_info",
]

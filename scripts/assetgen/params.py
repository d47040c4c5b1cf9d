"""The parameters of every generated asset: outlines, limbs, mesh sizes and motions."""

from __future__ import annotations

from typing import NamedTuple

__all__ = ["MAN_HALF_OUTLINE", "SPLINE_SAMPLES", "MAN_EDGE", "MAN_MAX_AREA", "LARGE_EDGE", "LARGE_MAX_AREA",
           "MIN_ANGLE_DEG", "Limb", "RAISED_ARM_DEG", "MAN_LIMBS", "BAR_LENGTH", "BAR_WIDTH", "BAR_EDGE",
           "BAR_MAX_AREA", "BAR_TURN_DEG", "L_CORNERS", "BEAN_OUTLINE", "TWO_PARTS_MOTIONS", "TWO_PARTS_EDGE",
           "TWO_PARTS_MAX_AREA", "PRECISION"]

#: Control points of the right (+x) half of the gingerbread man outline, from
#: the top of the head clockwise down to the crotch.  The left half is the
#: mirror image.  A closed centripetal Catmull-Rom spline passes through them.
MAN_HALF_OUTLINE = (
    (0.000, 1.500),  # top of head
    (0.175, 1.455),
    (0.300, 1.335),
    (0.345, 1.165),
    (0.300, 0.995),
    (0.200, 0.880),
    (0.160, 0.815),  # neck
    (0.260, 0.745),
    (0.420, 0.712),  # top of shoulder (raised arm pivot)
    (0.640, 0.690),
    (0.840, 0.665),  # arm top near the hand
    (0.935, 0.600),
    (0.950, 0.500),  # hand tip
    (0.900, 0.420),
    (0.820, 0.400),  # arm bottom near the hand
    (0.620, 0.425),
    (0.440, 0.435),
    (0.360, 0.380),  # armpit
    (0.345, 0.150),
    (0.355, -0.150),
    (0.380, -0.420),  # hip
    (0.430, -0.800),
    (0.480, -1.150),
    (0.540, -1.360),  # outer foot
    (0.500, -1.480),
    (0.380, -1.520),  # sole
    (0.250, -1.460),  # inner foot
    (0.205, -1.100),
    (0.150, -0.750),
    (0.090, -0.610),
    (0.000, -0.560),  # crotch
)

#: Spline samples per control-point interval before arc-length resampling.
SPLINE_SAMPLES = 64

#: Boundary spacing and maximum triangle area of ``man.obj``.
MAN_EDGE = 0.100
MAN_MAX_AREA = 0.0052

#: Boundary spacing and maximum triangle area of ``large.obj``.
LARGE_EDGE = 0.0135
LARGE_MAX_AREA = 0.0000700

#: Minimum angle (degrees) requested from Triangle's quality refinement.
MIN_ANGLE_DEG = 30.0


class Limb(NamedTuple):
    """Rigid rotation of one limb blended into the body near its joint.

    Attributes
    ----------
    name : str
        Human-readable name.
    pivot : tuple of float
        Joint position (x, y) about which the limb rotates.
    axis_deg : float
        Direction of the limb from the pivot towards its tip, in degrees.
    rotation_deg : float
        Rotation of the limb, counter-clockwise positive, in degrees.
    ramp : float
        Distance along the axis over which the weight rises from 0 to 1.
    band : tuple of float
        Allowed range of the signed offset from the axis (positive to the left
        of the axis direction); vertices outside it do not move.
    side : int
        +1 or -1: only vertices with ``side * x > 0`` belong to the limb.
    snap : bool
        If true, the pivot is snapped onto the outline and becomes vertex 0.
    """

    name: str
    pivot: tuple[float, float]
    axis_deg: float
    rotation_deg: float
    ramp: float
    band: tuple[float, float]
    side: int
    snap: bool


#: Rotation of the raised (+x) arm in degrees.
RAISED_ARM_DEG = 95.0

#: Limbs of the gingerbread man and their end-pose rotations.  The raised arm
#: pivots on its upper edge so the joint only stretches; the lowered arm and
#: the legs rotate about points on their centre lines.
MAN_LIMBS = (
    Limb("raised arm (+x)", (0.42, 0.712), -3.0, RAISED_ARM_DEG, 0.32,
         (-0.50, 0.10), +1, True),
    Limb("lowered arm (-x)", (-0.42, 0.570), 180.0, 40.0, 0.30,
         (-0.30, 0.30), -1, False),
    Limb("right leg (+x)", (0.210, -0.560), -82.0, -20.0, 0.30,
         (-0.40, 0.40), +1, False),
    Limb("left leg (-x)", (-0.210, -0.560), -98.0, -20.0, 0.30,
         (-0.40, 0.40), -1, False),
)

#: Bar length, width, boundary spacing, maximum triangle area, bend angle.
BAR_LENGTH = 4.0
BAR_WIDTH = 0.25
BAR_EDGE = 0.05
BAR_MAX_AREA = 0.0011
BAR_TURN_DEG = 270.0

#: Letter L (polygon corners, counter-clockwise) of ``two_parts.obj``.
L_CORNERS = (
    (-1.50, -0.60), (-0.50, -0.60), (-0.50, -0.30),
    (-1.20, -0.30), (-1.20, 0.60), (-1.50, 0.60),
)

#: Control points of the bean (closed spline) of ``two_parts.obj``.
BEAN_OUTLINE = (
    (0.45, 0.20), (0.80, 0.55), (1.25, 0.50), (1.48, 0.10),
    (1.30, -0.40), (0.90, -0.55), (0.50, -0.38), (0.72, -0.05),
)

#: Rigid motions (pivot, rotation in degrees, translation) of the L and the
#: bean in ``two_parts_pose.txt``.
TWO_PARTS_MOTIONS = (
    ((-1.10, -0.20), 120.0, (0.00, 0.00)),
    ((0.95, 0.00), -60.0, (0.40, -0.50)),
)

#: Boundary spacing and maximum triangle area of ``two_parts.obj``.
TWO_PARTS_EDGE = 0.075
TWO_PARTS_MAX_AREA = 0.0028

#: Decimals of every written coordinate (``%.6f``).
PRECISION = 6

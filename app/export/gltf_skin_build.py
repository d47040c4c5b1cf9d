"""The glTF skin of a bone animation (:class:`app.export.gltf_skin.Skin`), built with pygltflib.

Added by :func:`app.export.gltf_build.build_document` to its document in place
of the morph targets: the mesh node gets the skin; a root node ``skeleton``
holds one joint node per bone, at the bone's pivot at rest; each joint's
inverse bind matrix moves its pivot back to the origin; the primitive gets
``JOINTS_0`` (unsigned bytes, or shorts beyond 255 bones) and ``WEIGHTS_0``
(float32, summing to 1); the animation has a translation and a rotation
channel per joint, LINEAR samplers over the sample times.
"""

from __future__ import annotations

import numpy as np
import pygltflib as g

__all__ = ["add_skin"]


def add_skin(document: g.GLTF2, blob, skin, times: int) -> None:
    """Add the skin, its joints and their animation to a document whose node 0 shows mesh 0.

    Parameters
    ----------
    document : pygltflib.GLTF2
    blob : object
        The document's buffer builder (``accessor(array, kind, target, bounds)``, :mod:`.gltf_build`).
    skin : app.export.gltf_skin.Skin
    times : int
        The accessor of the sample times (the animation's input).
    """
    attributes = document.meshes[0].primitives[0].attributes
    joint_type = np.uint8 if skin.bones <= 255 else np.uint16
    attributes.JOINTS_0 = blob.accessor(skin.joints.astype(joint_type), g.VEC4, g.ARRAY_BUFFER)
    attributes.WEIGHTS_0 = blob.accessor(skin.weights.astype(np.float32), g.VEC4, g.ARRAY_BUFFER)
    first = len(document.nodes) + 1
    joints = list(range(first, first + skin.bones))
    root = len(document.nodes)
    document.nodes.append(g.Node(name="skeleton", children=joints))
    for j, pivot in enumerate(skin.pivots):
        document.nodes.append(g.Node(name=f"bone_{j}", translation=[float(pivot[0]), float(pivot[1]), 0.0]))
    inverse = np.tile(np.eye(4, dtype=np.float32), (skin.bones, 1, 1))
    inverse[:, :2, 3] = -skin.pivots
    column_major = np.ascontiguousarray(inverse.transpose(0, 2, 1)).astype(np.float32)
    document.skins.append(g.Skin(name="bones", joints=joints, skeleton=root,
                                 inverseBindMatrices=blob.accessor(column_major, g.MAT4)))
    document.nodes[0].skin = 0
    document.scenes[0].nodes = [0, root]
    quaternions = skin.quaternions().astype(np.float32)
    samplers, channels = [], []
    for j, node in enumerate(joints):
        moves = np.column_stack([skin.positions[:, j], np.zeros(len(skin.times))]).astype(np.float32)
        for path, values, kind in ((g.TRANSLATION, moves, g.VEC3), (g.ROTATION, quaternions[:, j], g.VEC4)):
            samplers.append(g.AnimationSampler(input=times, interpolation=g.ANIM_LINEAR,
                                               output=blob.accessor(np.ascontiguousarray(values), kind)))
            channels.append(g.AnimationChannel(sampler=len(samplers) - 1,
                                               target=g.AnimationChannelTarget(node=node, path=path)))
    document.animations.append(g.Animation(name="shapeinterp", samplers=samplers, channels=channels))

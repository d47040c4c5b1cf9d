"""The glTF 2.0 document of a morph-target animation, built with pygltflib.

One mesh (z = 0 triangles with indices), one node, one animation of the
node's ``weights`` with a LINEAR sampler. The first sample's frame is the
base mesh; every later sample ``i`` is a morph target holding ``X_i - X_0``
(float32), and the weights at sample ``i`` are 1 for its target and 0 for the
others, so a player shows each sample's frame exactly and blends linearly
between neighbours. The weights' output accessor is sparse (one non-zero per
sample), so the file grows linearly with the samples, not with their square.
Everything lives in one buffer; :func:`glb_bytes` and :func:`gltf_text` write it
as a ``.glb`` or as a ``.gltf`` with the buffer in a data URI.
"""

from __future__ import annotations

import base64
import struct
from dataclasses import dataclass, field

import numpy as np
import pygltflib as g

from .gltf_skin_build import add_skin

__all__ = ["UNLIT", "Contents", "build_document", "glb_chunks", "glb_bytes", "gltf_text", "srgb_to_linear"]

#: The extension of the materials (no lighting: the colours as the project draws them).
UNLIT = "KHR_materials_unlit"
_ALIGN = 4


@dataclass
class Contents:
    """What goes into the file.

    Attributes
    ----------
    faces : (m, 3) int64 array
    times : (k,) float64 array
        Sample times (k >= 2), increasing.
    frames : (k, n, 2) float64 array
        The frame at each sample.
    uv : (n, 2) float64 array or None
        Texture coordinates as OBJ's ``vt`` (v up); with ``png``.
    png : bytes or None
        The texture image, PNG encoded.
    colors : (n, 3) float64 array or None
        Linear RGB vertex colours in [0, 1] (COLOR_0).
    base_color : (4,) sequence of float
        Linear RGBA of the material.
    extras : dict
        The document's ``extras`` (JSON values).
    name : str
    skin : app.export.gltf_skin.Skin or None
        Bones instead of morph targets (:mod:`.gltf_skin_build`); ``frames`` then holds the rest pose first.
    """

    faces: np.ndarray
    times: np.ndarray
    frames: np.ndarray
    uv: np.ndarray | None = None
    png: bytes | None = None
    colors: np.ndarray | None = None
    base_color: tuple = (1.0, 1.0, 1.0, 1.0)
    extras: dict = field(default_factory=dict)
    name: str = "shapeinterp"
    skin: object = None


def srgb_to_linear(rgb):
    """sRGB colour components in [0, 1] to linear ones (glTF's colour factors and vertex colours are linear).

    Parameters
    ----------
    rgb : array_like of float

    Returns
    -------
    float64 array of the same shape
    """
    c = np.asarray(rgb, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


class _Blob:
    """The one buffer, filled view by view (each 4-byte aligned); the pieces are joined once, at the end."""

    def __init__(self, document: g.GLTF2) -> None:
        self.document, self.length = document, 0
        self.pieces: list[bytes | memoryview] = []

    def view(self, data, target: int | None = None) -> int:
        """A buffer view of ``data`` (bytes-like, kept as it is until :meth:`joined`)."""
        self.pad()
        data = memoryview(data).cast("B")
        self.document.bufferViews.append(g.BufferView(buffer=0, byteOffset=self.length, byteLength=len(data),
                                                      target=target))
        self.pieces.append(data)
        self.length += len(data)
        return len(self.document.bufferViews) - 1

    def pad(self) -> None:
        padding = -self.length % _ALIGN
        if padding:
            self.pieces.append(b"\0" * padding)
            self.length += padding

    def joined(self) -> bytes:
        self.pad()
        return b"".join(self.pieces)

    def accessor(self, array: np.ndarray, kind: str, target: int | None = None, bounds: bool = False,
                 extent: tuple[np.ndarray, np.ndarray] | None = None) -> int:
        """An accessor of a tightly packed float32 or unsigned integer array, with min and max if asked
        (computed here, or given as ``extent``, the per-component (min, max))."""
        component = {np.dtype(np.float32): g.FLOAT, np.dtype(np.uint32): g.UNSIGNED_INT,
                     np.dtype(np.uint16): g.UNSIGNED_SHORT, np.dtype(np.uint8): g.UNSIGNED_BYTE}[array.dtype]
        rows = array.reshape(len(array), -1)
        accessor = g.Accessor(bufferView=self.view(np.ascontiguousarray(array), target), componentType=component,
                              count=len(rows), type=kind)
        if bounds and extent is None:
            extent = (rows.min(axis=0), rows.max(axis=0))
        if extent is not None:
            accessor.min = [float(v) for v in extent[0]]
            accessor.max = [float(v) for v in extent[1]]
        self.document.accessors.append(accessor)
        return len(self.document.accessors) - 1


def _positions(X: np.ndarray) -> np.ndarray:
    """(n, 3) float32: the 2D points at z = 0."""
    return np.column_stack([X, np.zeros(len(X))]).astype(np.float32)


def build_document(contents: Contents) -> tuple[g.GLTF2, bytes]:
    """The glTF document and its binary buffer.

    Parameters
    ----------
    contents : Contents

    Returns
    -------
    document : pygltflib.GLTF2
        Its one buffer has no URI yet (:func:`glb_bytes`, :func:`gltf_text`).
    buffer : bytes
    """
    c = contents
    document = g.GLTF2(asset=g.Asset(generator="shapeinterp (pygltflib)", version="2.0"), scene=0,
                       scenes=[g.Scene(nodes=[0])], extensionsUsed=[UNLIT], extras=c.extras)
    blob = _Blob(document)
    n = c.frames.shape[1]
    index_type = np.uint16 if n <= 65535 else np.uint32
    indices = blob.accessor(np.asarray(c.faces, dtype=index_type).reshape(-1), g.SCALAR, g.ELEMENT_ARRAY_BUFFER)
    base32 = _positions(c.frames[0])
    attributes = g.Attributes(POSITION=blob.accessor(base32, g.VEC3, g.ARRAY_BUFFER, bounds=True))
    material = g.Material(name="shapeinterp", doubleSided=True, extensions={UNLIT: {}},
                          pbrMetallicRoughness=g.PbrMetallicRoughness(
                              baseColorFactor=[float(v) for v in c.base_color], metallicFactor=0.0,
                              roughnessFactor=1.0))
    if c.png is not None and c.uv is not None:
        uv = np.column_stack([c.uv[:, 0], 1.0 - c.uv[:, 1]]).astype(np.float32)  # glTF's v runs down
        attributes.TEXCOORD_0 = blob.accessor(uv, g.VEC2, g.ARRAY_BUFFER)
        document.images.append(g.Image(bufferView=blob.view(c.png), mimeType=g.IMAGEPNG, name="texture"))
        document.samplers.append(g.Sampler(magFilter=g.LINEAR, minFilter=g.LINEAR_MIPMAP_LINEAR,
                                           wrapS=g.CLAMP_TO_EDGE, wrapT=g.CLAMP_TO_EDGE))
        document.textures.append(g.Texture(sampler=0, source=0))
        material.pbrMetallicRoughness.baseColorTexture = g.TextureInfo(index=0)
        material.alphaMode = g.BLEND
    if c.colors is not None:
        attributes.COLOR_0 = blob.accessor(np.asarray(c.colors, dtype=np.float32), g.VEC3, g.ARRAY_BUFFER)
    document.materials.append(material)
    targets = []
    if c.skin is None and len(c.frames) > 1:
        deltas, low, high = _deltas(c.frames, base32)
        for i, delta in enumerate(deltas):
            targets.append(g.Attributes(POSITION=blob.accessor(delta, g.VEC3, g.ARRAY_BUFFER,
                                                               extent=(low[i], high[i]))))
    count = len(targets)
    document.meshes.append(g.Mesh(name=c.name, weights=[0.0] * count if count else None, primitives=[
        g.Primitive(attributes=attributes, indices=indices, material=0, mode=g.TRIANGLES, targets=targets or None)]))
    document.nodes.append(g.Node(mesh=0, name=c.name))
    times = blob.accessor(np.asarray(c.times, dtype=np.float32), g.SCALAR, bounds=True)
    if c.skin is not None:
        add_skin(document, blob, c.skin, times)
    else:
        document.animations.append(g.Animation(name="shapeinterp", samplers=[
            g.AnimationSampler(input=times, interpolation=g.ANIM_LINEAR, output=_weights(blob, count))],
            channels=[g.AnimationChannel(sampler=0, target=g.AnimationChannelTarget(node=0, path=g.WEIGHTS))]))
    data = blob.joined()
    document.buffers.append(g.Buffer(byteLength=len(data)))
    return document, data


def _deltas(frames: np.ndarray, base32: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each later frame at z = 0, as float32, minus the float32 base (``base32``), and the bounds of each.

    Returns
    -------
    deltas : (k - 1, n, 3) float32 array
    low, high : (k - 1, 3) float32 arrays
        Per target and component, the least and greatest (z: 0).
    """
    count, n = len(frames) - 1, frames.shape[1]
    deltas = np.zeros((count, n, 3), dtype=np.float32)
    low, high = np.zeros((count, 3), dtype=np.float32), np.zeros((count, 3), dtype=np.float32)
    base = np.ascontiguousarray(base32[:, :2].T)  # (2, n): each component contiguous, for fast reductions
    for i, X in enumerate(frames[1:]):  # one frame at a time: no float32 copy of all the frames
        d = np.ascontiguousarray(X.T, dtype=np.float32)
        d -= base
        low[i, :2], high[i, :2] = d.min(axis=1), d.max(axis=1)
        deltas[i, :, :2] = d.T
    return deltas, low, high


def _weights(blob: _Blob, count: int) -> int:
    """The sparse weights output: ``count + 1`` samples of ``count`` weights, weight ``i - 1`` = 1 at sample ``i``."""
    samples = count + 1
    positions = np.arange(1, samples, dtype=np.uint32) * count + np.arange(count, dtype=np.uint32)
    ones = np.ones(count, dtype=np.float32)
    sparse = g.Sparse(count=count,
                      indices=g.AccessorSparseIndices(bufferView=blob.view(positions.tobytes()),
                                                      componentType=g.UNSIGNED_INT),
                      values=g.AccessorSparseValues(bufferView=blob.view(ones.tobytes())))
    blob.document.accessors.append(g.Accessor(byteOffset=None, componentType=g.FLOAT, count=samples * count,
                                              type=g.SCALAR, sparse=sparse))  # no bufferView: zeros
    return len(blob.document.accessors) - 1


def glb_chunks(document: g.GLTF2, buffer: bytes) -> list[bytes]:
    """The ``.glb`` file in pieces, to be written in order: the header, the JSON chunk (pygltflib's JSON,
    padded with spaces), then the buffer as the BIN chunk, itself and not a copy (it is 4-byte aligned).

    Parameters
    ----------
    document : pygltflib.GLTF2
        As :func:`build_document` made it (one buffer, no URI).
    buffer : bytes
        Its buffer.

    Returns
    -------
    list of bytes
        Their total length is the file's.
    """
    text = document.gltf_to_json(separators=(",", ":"), indent=None).encode("utf-8")
    text += b" " * (-len(text) % _ALIGN)
    binary = buffer if len(buffer) % _ALIGN == 0 else buffer + b"\0" * (-len(buffer) % _ALIGN)
    length = 12 + 8 + len(text) + 8 + len(binary)
    return [struct.pack("<4sII", b"glTF", 2, length), struct.pack("<I4s", len(text), b"JSON"), text,
            struct.pack("<I4s", len(binary), b"BIN\0"), binary]


def glb_bytes(document: g.GLTF2, buffer: bytes) -> bytes:
    """The ``.glb`` file as one bytes object (:func:`glb_chunks` joined)."""
    return b"".join(glb_chunks(document, buffer))


def gltf_text(document: g.GLTF2, buffer: bytes) -> str:
    """The ``.gltf`` file: JSON, the buffer embedded as a base64 data URI."""
    document.buffers[0].uri = "data:application/octet-stream;base64," + base64.b64encode(buffer).decode("ascii")
    try:
        return document.gltf_to_json(separators=(",", ":"), indent=None)
    finally:
        document.buffers[0].uri = None

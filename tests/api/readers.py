"""Independent readers of the server's binary outputs, written from the format specifications
(PNG: RFC 2083; PCD: PCL's file format) with only zlib, struct and numpy."""

import struct
import zlib

import numpy as np

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def read_png(data):
    """Decodes a non-interlaced 8-bit RGB or 16-bit grayscale PNG into a numpy array."""
    assert data[:8] == PNG_SIGNATURE, "not a PNG"
    pos = 8
    idat = b""
    header = None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        crc, = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(kind + body) & 0xFFFFFFFF == crc, f"bad CRC in {kind}"
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert interlace == 0
    channels = {0: 1, 2: 3}[colour]
    bpp = channels * depth // 8
    stride = width * bpp
    raw = zlib.decompress(idat)
    assert len(raw) == height * (stride + 1)
    rows = np.zeros((height, stride), dtype=np.int32)
    previous = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride,
                             offset=y * (stride + 1) + 1).astype(np.int32)
        out = np.zeros(stride, dtype=np.int32)
        if kind == 0:
            out = line
        elif kind == 2:
            out = (line + previous) & 0xFF
        else:  # 1 sub, 3 average, 4 Paeth: byte by byte
            for x in range(stride):
                a = out[x - bpp] if x >= bpp else 0
                b = previous[x]
                c = previous[x - bpp] if x >= bpp else 0
                if kind == 1:
                    predictor = a
                elif kind == 3:
                    predictor = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    predictor = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                out[x] = (line[x] + predictor) & 0xFF
        rows[y] = out
        previous = out
    if depth == 16:
        pixels = (rows[:, 0::2] << 8) | rows[:, 1::2]
        return pixels.reshape(height, width, channels).squeeze(-1) if channels == 1 else \
            pixels.reshape(height, width, channels)
    return rows.reshape(height, width, channels).astype(np.uint8)


def read_pcd(data):
    """Parses a binary PCD into (header dict, numpy structured array)."""
    header = {}
    pos = 0
    while True:
        end = data.index(b"\n", pos)
        line = data[pos:end].decode()
        pos = end + 1
        if line.startswith("#"):
            continue
        key, _, value = line.partition(" ")
        header[key] = value.split()
        if key == "DATA":
            break
    assert header["DATA"] == ["binary"]
    fields = header["FIELDS"]
    sizes = [int(s) for s in header["SIZE"]]
    types = header["TYPE"]
    dtype = np.dtype([(f, {"F": "<f", "U": "<u", "I": "<i"}[t] + str(s))
                      for f, s, t in zip(fields, sizes, types)])
    count = int(header["POINTS"][0])
    assert int(header["WIDTH"][0]) * int(header["HEIGHT"][0]) == count
    assert len(data) - pos == count * dtype.itemsize, "binary size does not match POINTS"
    return header, np.frombuffer(data, dtype=dtype, count=count, offset=pos)


# OctoMap files (octomap's OcTree formats, read from the format as octomap 1.9 writes it):
# a text header ("# Octomap OcTree ... file", "id OcTree", "size N", "res R", "data") and the
# tree depth-first from the root (16 levels below it). A node's child i covers the octant with
# x, y, z offset by bits 0, 1, 2 of i; the root spans [-32768 res, 32768 res] on each axis.
OCTREE_DEPTH = 16


def _octomap_header(data, magic):
    header = {}
    pos = 0
    first = True
    while True:
        end = data.index(b"\n", pos)
        line = data[pos:end].decode("ascii").strip()
        pos = end + 1
        if first:
            assert line.startswith(magic), f"not an OctoMap file: {line!r}"
            first = False
            continue
        if line.startswith("#") or not line:
            continue
        if line == "data":
            return header, pos
        key, _, value = line.partition(" ")
        header[key] = value


def _child_box(origin, size, i):
    half = size / 2
    return (origin[0] + half * (i & 1), origin[1] + half * ((i >> 1) & 1),
            origin[2] + half * ((i >> 2) & 1)), half


class OctreeLeaves:
    """The leaves of a decoded tree: `centers` (n x 3, m), `sizes` (n, m), `occupied` (n, bool)
    and, for the full format, `log_odds` (n); `inner_log_odds` holds (node, max of children)
    pairs of every inner node (.ot only)."""

    def __init__(self, header, centers, sizes, occupied, log_odds=None, inner=None):
        self.header = header
        self.resolution = float(header["res"])
        self.size = int(header["size"])
        self.centers = np.array(centers, dtype=float).reshape(-1, 3)
        self.sizes = np.array(sizes, dtype=float)
        self.occupied = np.array(occupied, dtype=bool)
        self.log_odds = None if log_odds is None else np.array(log_odds, dtype=float)
        self.inner = inner or []

    @property
    def leaf_count(self):
        return len(self.sizes)

    @property
    def occupied_count(self):
        return int(self.occupied.sum())


def read_octomap_bt(data):
    """Decodes a binary .bt OcTree: two bytes per inner node (children 0-3, then 4-7), two bits
    per child, low bit first: 00 unknown, 10 occupied leaf (high bit set), 01 free leaf (low bit
    set), 11 inner node; then the inner children, depth first."""
    header, pos = _octomap_header(data, "# Octomap OcTree binary file")
    assert header["id"] == "OcTree", header
    res = float(header["res"])
    half_extent = res * (1 << (OCTREE_DEPTH - 1))
    centers, sizes, occupied = [], [], []
    nodes = 1
    stack = [((-half_extent,) * 3, 2 * half_extent)]  # boxes of the inner nodes still to read
    while stack:
        origin, size = stack.pop()
        bits = data[pos] | (data[pos + 1] << 8)
        pos += 2
        inner = []
        for i in range(8):
            kind = (bits >> (2 * i)) & 3
            if kind == 0:
                continue
            nodes += 1
            child, half = _child_box(origin, size, i)
            if kind == 3:
                inner.append((child, half))
            else:
                centers.append([c + half / 2 for c in child])
                sizes.append(half)
                occupied.append(kind == 2)
        stack.extend(reversed(inner))  # depth first, child 0 first
    assert pos == len(data), f"{len(data) - pos} bytes after the tree"
    assert nodes == int(header["size"]), (nodes, header["size"])
    return OctreeLeaves(header, centers, sizes, occupied)


def read_octomap_ot(data):
    """Decodes a full .ot OcTree: per node its log-odds (float32) and a byte whose bit i says
    child i exists, then those children depth first. Occupied = log-odds > 0 (p > 0.5)."""
    header, pos = _octomap_header(data, "# Octomap OcTree file")
    assert header["id"] == "OcTree", header
    res = float(header["res"])
    half_extent = res * (1 << (OCTREE_DEPTH - 1))
    centers, sizes, occupied, log_odds, inner = [], [], [], [], []
    nodes = 0

    def read_node(origin, size):
        nonlocal pos, nodes
        value, children = struct.unpack_from("<fB", data, pos)
        pos += 5
        nodes += 1
        if children == 0:
            centers.append([c + size / 2 for c in origin])
            sizes.append(size)
            occupied.append(value > 0.0)
            log_odds.append(value)
            return value
        child_values = []
        for i in range(8):
            if children & (1 << i):
                child, half = _child_box(origin, size, i)
                child_values.append(read_node(child, half))
        inner.append((value, max(child_values)))
        return value

    read_node((-half_extent,) * 3, 2 * half_extent)
    assert pos == len(data), f"{len(data) - pos} bytes after the tree"
    assert nodes == int(header["size"]), (nodes, header["size"])
    return OctreeLeaves(header, centers, sizes, occupied, log_odds, inner)

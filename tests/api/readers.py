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

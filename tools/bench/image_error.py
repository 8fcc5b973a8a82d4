#!/usr/bin/python3
"""Error between two 8-bit images, as the volume-rendering benchmarks count it, as one JSON object.

    /usr/bin/python3 tools/bench/image_error.py A.png B.png

Prints {"psnr_db", "rmse", "max_abs", "width", "height", "identical"} over the R, G and B
channels of both images (values 0..255): rmse = sqrt(mean((A - B)^2)) in 8-bit units over all
pixels and the three channels, max_abs = the largest |A - B| of any channel, PSNR = 20 log10(255 /
rmse). Identical images have an infinite PSNR, which JSON cannot hold: it is printed as 999
(PSNR_IDENTICAL_DB) with "identical": true. Grey images count as R = G = B; an alpha channel is
ignored (the renderers write opaque images over a black background). Images of different sizes
are refused with a message on stderr and exit code 2; an unreadable file gives exit code 1.

PNG is read by the small zlib/numpy decoder below (8-bit grey, grey+alpha, RGB, RGBA and palette,
non-interlaced: what angiofuse, OpenCV and VTK write); 16-bit PNG is refused. Other scripts
import read_png, write_png and compare from here (tools/bench/vtk_volume_render.py does).
"""
import argparse
import json
import math
import struct
import sys
import zlib

import numpy as np

PSNR_IDENTICAL_DB = 999.0
_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class PngError(Exception):
    pass


def _unfilter(raw, width, height, bpp):
    """Undoes the PNG scanline filters (types 0..4); returns an (height, width * bpp) uint8 array."""
    stride = width * bpp
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    pos = 0
    for y in range(height):
        ftype = raw[pos]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=pos + 1).astype(np.int32)
        pos += stride + 1
        if ftype == 0:
            cur = line
        elif ftype == 1:  # Sub: left neighbour, a running sum per byte lane
            cur = line.copy()
            for x in range(bpp, stride):
                cur[x] = (cur[x] + cur[x - bpp]) & 0xFF
        elif ftype == 2:  # Up
            cur = (line + prev) & 0xFF
        elif ftype == 3:  # Average
            cur = line.copy()
            for x in range(stride):
                left = cur[x - bpp] if x >= bpp else 0
                cur[x] = (cur[x] + ((left + prev[x]) >> 1)) & 0xFF
        elif ftype == 4:  # Paeth
            cur = line.copy()
            for x in range(stride):
                a = cur[x - bpp] if x >= bpp else 0
                b = prev[x]
                c = prev[x - bpp] if x >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if (pa <= pb and pa <= pc) else (b if pb <= pc else c)
                cur[x] = (cur[x] + pred) & 0xFF
        else:
            raise PngError(f"unknown PNG filter type {ftype} in row {y}")
        out[y] = cur
        prev = cur
    return out


def read_png(path):
    """Reads an 8-bit PNG; returns an (H, W, 3) uint8 RGB array, row 0 = the top row of the file."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != _SIGNATURE:
        raise PngError(f"{path}: not a PNG file")
    pos, idat, palette, header = 8, [], None, None
    while pos + 8 <= len(data):
        length, ctype = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if ctype == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif ctype == b"PLTE":
            palette = np.frombuffer(body, dtype=np.uint8).reshape(-1, 3)
        elif ctype == b"IDAT":
            idat.append(body)
        elif ctype == b"IEND":
            break
    if header is None:
        raise PngError(f"{path}: no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8:
        raise PngError(f"{path}: {depth}-bit PNG; only 8-bit images are compared")
    if interlace != 0:
        raise PngError(f"{path}: interlaced PNG is not supported")
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}.get(colour)
    if channels is None:
        raise PngError(f"{path}: unknown PNG colour type {colour}")
    raw = zlib.decompress(b"".join(idat))
    if len(raw) < height * (width * channels + 1):
        raise PngError(f"{path}: truncated image data")
    pix = _unfilter(raw, width, height, channels).reshape(height, width, channels)
    if colour == 3:
        if palette is None:
            raise PngError(f"{path}: palette image without PLTE")
        return palette[pix[:, :, 0]]
    if colour in (0, 4):
        return np.repeat(pix[:, :, :1], 3, axis=2)
    return np.ascontiguousarray(pix[:, :, :3])


def write_png(path, rgb):
    """Writes an (H, W, 3) uint8 array as an 8-bit RGB PNG, row 0 at the top."""
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError("write_png wants an (H, W, 3) array")
    h, w, _ = rgb.shape
    raw = np.zeros((h, w * 3 + 1), dtype=np.uint8)  # filter type 0 on every row
    raw[:, 1:] = rgb.reshape(h, w * 3)

    def chunk(ctype, body):
        return struct.pack(">I", len(body)) + ctype + body + struct.pack(">I", zlib.crc32(ctype + body) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(_SIGNATURE + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)) + chunk(b"IEND", b""))


def compare(a, b):
    """PSNR (dB, 999 when identical), RMSE and max |difference| of two same-size uint8 RGB arrays."""
    if a.shape != b.shape:
        raise ValueError(f"image sizes differ: {a.shape[1]}x{a.shape[0]} and {b.shape[1]}x{b.shape[0]}")
    d = a.astype(np.float64) - b.astype(np.float64)
    rmse = float(math.sqrt(np.mean(d * d)))
    psnr = PSNR_IDENTICAL_DB if rmse == 0.0 else 20.0 * math.log10(255.0 / rmse)
    return {"psnr_db": psnr, "rmse": rmse, "max_abs": int(np.max(np.abs(d))) if d.size else 0,
            "identical": rmse == 0.0}


def main():
    p = argparse.ArgumentParser(description="PSNR / RMSE / max |difference| of two 8-bit images")
    p.add_argument("a", help="first image (PNG)")
    p.add_argument("b", help="second image (PNG)")
    a = p.parse_args()
    try:
        ia, ib = read_png(a.a), read_png(a.b)
    except (OSError, PngError, zlib.error) as e:
        print(f"image_error: {e}", file=sys.stderr)
        return 1
    if ia.shape != ib.shape:
        print(f"image_error: {a.a} is {ia.shape[1]}x{ia.shape[0]} but {a.b} is {ib.shape[1]}x{ib.shape[0]};"
              " images of different sizes are not compared", file=sys.stderr)
        return 2
    result = {"a": a.a, "b": a.b, "width": int(ia.shape[1]), "height": int(ia.shape[0])}
    result.update(compare(ia, ib))
    if result["identical"]:
        result["note"] = f"identical images: PSNR is infinite, printed as {PSNR_IDENTICAL_DB:g}"
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())

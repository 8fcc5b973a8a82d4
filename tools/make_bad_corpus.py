#!/usr/bin/env python3
"""Regenerates the NIfTI, raw-sidecar and miscellaneous files of tests/data/bad/, and the crafted
PLY, PNG and calibration files of tests/data/bad_mesh/, bad_frames/ and bad_calibration/ (the
fuzzer finds there are kept byte for byte and not written here).

Only the standard library is used (struct, gzip, json), so the committed corpus is reproducible
on any machine; the tests read the committed files and never run this script. The DICOM folders
come from the C++ tool make_dicom_corpus (tests/unit/io/make_dicom_corpus.cpp), since writing
DICOM needs GDCM. Each file is described in tests/data/README.md.

Usage: tools/make_bad_corpus.py [OUT_DIR]   (default: tests/data/bad next to this script; the
other folders are OUT_DIR's siblings)
"""
import gzip
import json
import os
import random
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "tests", "data", "bad")

DT_UINT8, DT_INT16, DT_FLOAT32, DT_COMPLEX64, DT_RGB24 = 2, 4, 16, 32, 128


def nifti1(dims=(4, 4, 4), datatype=DT_INT16, bitpix=16, pixdim=(1.0, 1.0, 1.0, 1.0), vox_offset=352.0,
           slope=1.0, inter=0.0, qform_code=0, sform_code=1, sizeof_hdr=348, magic=b"n+1\0", dim0=None,
           quatern=(0.0, 0.0, 0.0), raw_dims=None):
    """A NIfTI-1 header (348 bytes) plus the 4-byte extension flag; fields as named."""
    h = bytearray(348)
    struct.pack_into("<i", h, 0, sizeof_hdr)
    d = list(raw_dims) if raw_dims else [dim0 if dim0 is not None else len(dims)] + list(dims)
    d += [1] * (8 - len(d))
    struct.pack_into("<8h", h, 40, *d)
    struct.pack_into("<hh", h, 70, datatype, bitpix)
    pd = list(pixdim) + [1.0] * (8 - len(pixdim))
    struct.pack_into("<8f", h, 76, *pd)
    struct.pack_into("<fff", h, 108, vox_offset, slope, inter)
    h[123] = 2  # xyzt_units: mm
    struct.pack_into("<hh", h, 252, qform_code, sform_code)
    struct.pack_into("<3f", h, 256, *quatern)
    struct.pack_into("<4f", h, 280, pd[1], 0.0, 0.0, -10.0)
    struct.pack_into("<4f", h, 296, 0.0, pd[2], 0.0, -20.0)
    struct.pack_into("<4f", h, 312, 0.0, 0.0, pd[3], -30.0)
    h[344:348] = magic
    return bytes(h) + b"\0\0\0\0"


def nifti2(dims=(4, 4, 4), datatype=DT_INT16, bitpix=16, vox_offset=544, magic=b"n+2\0\r\n\x1a\n", dim0=None):
    """A NIfTI-2 header (540 bytes) plus the 4-byte extension flag; sform = diag(1) at (-10,-20,-30)."""
    h = bytearray(540)
    struct.pack_into("<i", h, 0, 540)
    h[4:12] = magic
    struct.pack_into("<hh", h, 12, datatype, bitpix)
    d = [dim0 if dim0 is not None else len(dims)] + list(dims)
    d += [1] * (8 - len(d))
    struct.pack_into("<8q", h, 16, *d)
    struct.pack_into("<8d", h, 104, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0)
    struct.pack_into("<q", h, 168, vox_offset)
    struct.pack_into("<dd", h, 176, 1.0, 0.0)
    struct.pack_into("<ii", h, 344, 0, 1)
    struct.pack_into("<4d", h, 400, 1.0, 0.0, 0.0, -10.0)
    struct.pack_into("<4d", h, 432, 0.0, 1.0, 0.0, -20.0)
    struct.pack_into("<4d", h, 464, 0.0, 0.0, 1.0, -30.0)
    struct.pack_into("<i", h, 500, 2)
    return bytes(h) + b"\0\0\0\0"


def data(count, bytes_per_voxel=2):
    return bytes((i * 7) % 251 for i in range(count * bytes_per_voxel))


def random_bytes(seed, count):
    rng = random.Random(seed)
    return bytes(rng.randrange(256) for _ in range(count))


def write(name, content, folder=None):
    out = OUT if folder is None else os.path.join(OUT, "..", folder)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, name), "wb") as f:
        f.write(content)


def gzip_damaged(payload, how):
    """A stored (uncompressed) gzip member whose deflate data stay valid, damaged so that only the
    trailer check can tell: a flipped voxel byte, a wrong length, or no trailer at all."""
    comp = bytearray(gzip.compress(payload, compresslevel=0, mtime=0))
    if how == "crc":
        at = bytes(comp).find(payload[352:352 + 32]) + 10
        comp[at] ^= 0x01  # voxel 5 changes; CRC-32 no longer matches
    elif how == "length":
        struct.pack_into("<I", comp, len(comp) - 4, len(payload) + 2)
    elif how == "cut":
        del comp[-8:]
    return bytes(comp)


def ply(header_lines, body):
    return ("ply\n" + "".join(line + "\n" for line in header_lines) + "end_header\n").encode() + body


def ply_triangle(normal=(0.0, 0.0, 1.0)):
    """Three vertices with normals and one triangle, as the writer lays them out."""
    verts = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    body = b"".join(struct.pack("<6f", *v, *normal) for v in verts)
    return body + struct.pack("<B3I", 3, 0, 1, 2)


PLY_HEAD = ["format binary_little_endian 1.0", "element vertex 3", "property float x", "property float y",
            "property float z", "property float nx", "property float ny", "property float nz", "element face 1",
            "property list uchar uint vertex_indices"]


def png_chunk(kind, data, crc=None):
    c = zlib.crc32(kind + data) & 0xFFFFFFFF if crc is None else crc
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", c)


def png(width, height, bit_depth, colour_type, idat_parts, idat_crc=None, iend_crc=None):
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    chunks = [png_chunk(b"IHDR", ihdr)]
    for k, part in enumerate(idat_parts):
        chunks.append(png_chunk(b"IDAT", part, idat_crc if k == len(idat_parts) - 1 else None))
    chunks.append(png_chunk(b"IEND", b"", iend_crc))
    return b"\x89PNG\r\n\x1a\n" + b"".join(chunks)


def write_json(name, obj_or_text):
    text = obj_or_text if isinstance(obj_or_text, str) else json.dumps(obj_or_text, indent=2) + "\n"
    write(name, text.encode())


def write_mesh_corpus():
    """bad_mesh/: what the PLY reader used to pass without understanding it."""
    tri = ply_triangle()
    write("ply_face_property_not_list.ply", ply(PLY_HEAD[:-1] + ["property int vertex_indices"], tri), "bad_mesh")
    write("ply_face_before_vertex.ply", ply([PLY_HEAD[0]] + PLY_HEAD[8:] + PLY_HEAD[1:8], tri), "bad_mesh")
    write("ply_format_two_formats.ply", ply(["format binary_little_endian ascii 1.0"] + PLY_HEAD[1:], tri), "bad_mesh")
    write("ply_two_format_lines.ply", ply(PLY_HEAD[:1] + ["format ascii 1.0"] + PLY_HEAD[1:], tri), "bad_mesh")
    write("ply_vertex_count_overflow.ply", ply(PLY_HEAD[:1] + ["element vertex 99999999999999999999999"] + PLY_HEAD[2:], tri),
          "bad_mesh")
    write("ply_normal_nan.ply", ply(PLY_HEAD, ply_triangle((float("nan"), 0.0, 1.0))), "bad_mesh")
    write("ply_normal_inf.ply", ply(PLY_HEAD, ply_triangle((0.0, float("inf"), 1.0))), "bad_mesh")
    write("ply_vertex_property_uchar.ply", ply(PLY_HEAD[:2] + ["property uchar x"] + PLY_HEAD[3:], tri), "bad_mesh")
    write("ply_unknown_vertex_property.ply", ply(PLY_HEAD[:5] + ["property float w"] + PLY_HEAD[5:], tri), "bad_mesh")
    write("ply_duplicate_property.ply", ply(PLY_HEAD[:3] + ["property float x"] + PLY_HEAD[3:], tri), "bad_mesh")
    write("ply_bytes_after_faces.ply", ply(PLY_HEAD, tri + b"\0\0\0\0"), "bad_mesh")
    quad = tri[:-13] + struct.pack("<B4I", 4, 0, 1, 2, 0)
    write("ply_quad_face.ply", ply(PLY_HEAD, quad), "bad_mesh")


def write_frame_corpus():
    """bad_frames/: PNGs that OpenCV's imread loaded or decoded in full."""
    rows = b"".join(b"\0" + bytes((x * 4 + y) & 255 for x in range(64)) for y in range(64))  # 64 x 64 grey
    good = zlib.compress(rows)
    adler = bytearray(good)
    adler[-1] ^= 0xFF
    # The Adler-32 alone in the last IDAT chunk: libpng checks it after the last row, as a
    # "benign" error, which OpenCV's imread left a warning.
    write("frame_png_adler32.png", png(64, 64, 8, 0, [bytes(adler[:-4]), bytes(adler[-4:])]), "bad_frames")
    write("frame_png_idat_crc.png", png(64, 64, 8, 0, [good], idat_crc=0x12345678), "bad_frames")
    write("frame_png_iend_crc.png", png(64, 64, 8, 0, [good], iend_crc=0), "bad_frames")
    # A header claiming 20000 x 20000 RGBA 16-bit (3.2 GB decoded) over a few hundred bytes.
    row = b"\0" + bytes(20000 * 8)
    z = zlib.compressobj(9)
    bomb = z.compress(row * 4) + z.flush(zlib.Z_SYNC_FLUSH)
    write("frame_png_20000x20000.png", png(20000, 20000, 16, 6, [bomb]), "bad_frames")


def write_calibration_corpus():
    """bad_calibration/: 500 samples on a diagonal span a 500 x 500 grid."""
    samples = [{"primary_deg": round(-100 + 0.4 * k, 6), "secondary_deg": round(-50 + 0.2 * k, 6),
                "rotation_deg": [0, 0, 0], "source_offset_mm": [0, 0, 0], "detector_offset_mm": [0, 0, 0]}
               for k in range(500)]
    text = json.dumps({"format": "angiofuse-carm-calibration", "version": 1, "samples": samples},
                      separators=(",", ":"))
    write("calibration_diagonal_samples.json", text.encode() + b"\n", "bad_calibration")


def main():
    os.makedirs(OUT, exist_ok=True)
    good = nifti1() + data(64)
    # --- truncation and compression damage ---
    write("nifti_header_only.nii", nifti1())
    write("nifti_half_data.nii", good[: 352 + 64])
    write("nifti_header_cut.nii", good[:200])
    gz = gzip.compress(good + data(4000), mtime=0)  # bigger payload so the cut lands mid-stream
    noisy = random_bytes(3, 8192)  # incompressible: the cut lands mid-data
    whole = gzip.compress(nifti1(dims=(16, 16, 16)) + noisy, mtime=0)
    write("nifti_gz_truncated.nii.gz", whole[: len(whole) // 2])
    corrupt = bytearray(gz)
    for i in range(20, 60):
        corrupt[i] ^= 0x5A  # damage the deflate stream right after the gzip header
    write("nifti_gz_corrupt.nii.gz", bytes(corrupt))
    write("nifti_gz_not_gzip.nii.gz", b"\x1f\x8b\x08\x00" + random_bytes(7, 300))
    write("nifti_gz_crc_mismatch.nii.gz", gzip_damaged(good, "crc"))
    write("nifti_gz_length_mismatch.nii.gz", gzip_damaged(good, "length"))
    write("nifti_gz_trailer_cut.nii.gz", gzip_damaged(good, "cut"))
    # --- dims ---
    write("nifti_dims_exceed_file.nii", nifti1(dims=(100, 100, 100)) + data(64))
    write("nifti_dims_1000_cubed.nii", nifti1(dims=(1000, 1000, 1000)) + data(64))
    write("nifti_dims_1000_cubed.nii.gz", gzip.compress(nifti1(dims=(1000, 1000, 1000)) + data(64), mtime=0))
    write("nifti_dim_zero.nii", nifti1(dims=(4, 0, 4)) + data(64))
    write("nifti_dim_negative.nii", nifti1(dims=(-4, 4, 4)) + data(64))
    write("nifti_dim0_zero.nii", nifti1(dim0=0) + data(64))
    write("nifti_dim0_eight.nii", nifti1(dim0=8) + data(64))
    write("nifti_product_over_2_32.nii", nifti1(dims=(32767, 32767, 32767)) + data(64))
    write("nifti_4d.nii", nifti1(dims=(4, 4, 4, 2)) + data(128))
    write("nifti2_dim_65536.nii", nifti2(dims=(65536, 4, 4)) + data(64))
    write("nifti2_dims_60000_cubed.nii", nifti2(dims=(60000, 60000, 60000)) + data(64))
    write("nifti2_product_over_2_64.nii", nifti2(dims=(1 << 62, 1 << 62, 16)) + data(64))
    write("nifti2_dim_negative.nii", nifti2(dims=(4, -1, 4)) + data(64))
    write("nifti2_header_only.nii", nifti2())
    write("nifti2_bad_magic.nii", nifti2(magic=b"n+2\0\n\n\x1a\n") + data(64))
    write("nifti2_vox_offset_negative.nii", nifti2(vox_offset=-8) + data(64))
    # --- geometry ---
    nan, inf = float("nan"), float("inf")
    write("nifti_pixdim_nan.nii", nifti1(pixdim=(1.0, nan, 1.0, 1.0), qform_code=1, sform_code=0) + data(64))
    write("nifti_pixdim_inf.nii", nifti1(pixdim=(1.0, 1.0, inf, 1.0), qform_code=1, sform_code=0) + data(64))
    write("nifti_pixdim_zero.nii", nifti1(pixdim=(1.0, 1.0, 1.0, 0.0), qform_code=0, sform_code=0) + data(64))
    write("nifti_pixdim_negative.nii", nifti1(pixdim=(1.0, -1.0, 1.0, 1.0), qform_code=1, sform_code=0) + data(64))
    write("nifti_quatern_nan.nii", nifti1(quatern=(nan, 0.0, 0.0), qform_code=1, sform_code=0) + data(64))
    singular = bytearray(nifti1())
    struct.pack_into("<4f", singular, 296, 0.0, 0.0, 0.0, 0.0)  # srow_y all zero: no y axis
    write("nifti_sform_singular.nii", bytes(singular) + data(64))
    # --- scaling and datatype ---
    write("nifti_scl_slope_nan.nii", nifti1(slope=nan) + data(64))
    write("nifti_scl_slope_inf.nii", nifti1(slope=inf) + data(64))
    write("nifti_scl_inter_inf.nii", nifti1(inter=-inf) + data(64))
    write("nifti_datatype_unknown.nii", nifti1(datatype=999, bitpix=16) + data(64))
    write("nifti_datatype_complex64.nii", nifti1(datatype=DT_COMPLEX64, bitpix=64) + data(64, 8))
    write("nifti_datatype_rgb24.nii", nifti1(datatype=DT_RGB24, bitpix=24) + data(64, 3))
    # --- offsets and header identity ---
    write("nifti_vox_offset_past_eof.nii", nifti1(vox_offset=1e6) + data(64))
    write("nifti_vox_offset_negative.nii", nifti1(vox_offset=-352.0) + data(64))
    write("nifti_vox_offset_inside_header.nii", nifti1(vox_offset=100.0) + data(64))
    write("nifti_vox_offset_fraction.nii", nifti1(vox_offset=352.5) + data(64))
    write("nifti_sizeof_hdr_wrong.nii", nifti1(sizeof_hdr=300) + data(64))
    write("nifti_bad_magic.nii", nifti1(magic=b"abc\0") + data(64))
    write("nifti_pair_magic.nii", nifti1(magic=b"ni1\0") + data(64))
    write("empty.nii", b"")
    write("empty.nii.gz", b"")
    write("random_bytes.nii", random_bytes(1, 700))
    write("random_bytes.nii.gz", gzip.compress(random_bytes(2, 700), mtime=0))
    write("unknown_extension.xyz", b"not a volume\n")
    write("three_bytes.nii", b"n+1")
    # --- raw + sidecar ---
    write("raw_voxels_4x4x4_uint16.raw", data(64))  # shared by the sidecars below; no own sidecar
    base = {"file": "raw_voxels_4x4x4_uint16.raw", "dims": [4, 4, 4], "voxel_type": "uint16",
            "spacing_mm": [1.0, 1.0, 1.0]}

    def variant(name, **changes):
        obj = dict(base)
        for k, v in changes.items():
            if v is None:
                obj.pop(k, None)
            else:
                obj[k] = v
        write_json(name, obj)

    variant("raw_missing_dims.json", dims=None)
    variant("raw_missing_file.json", file=None)
    variant("raw_missing_voxel_type.json", voxel_type=None)
    variant("raw_missing_spacing.json", spacing_mm=None)
    variant("raw_dims_wrong_type.json", dims="4x4x4")
    variant("raw_dims_two_entries.json", dims=[4, 16])
    variant("raw_dims_float.json", dims=[4, 4, 4.5])
    variant("raw_dims_zero.json", dims=[4, 0, 4])
    variant("raw_dims_huge.json", dims=[65536, 65536, 65536])
    variant("raw_size_mismatch.json", dims=[4, 4, 5])
    variant("raw_size_too_small_for_file.json", dims=[4, 4, 2])
    variant("raw_unknown_voxel_type.json", voxel_type="complex128")
    variant("raw_voxel_type_wrong_type.json", voxel_type=16)
    variant("raw_spacing_string.json", spacing_mm=["NaN", 1.0, 1.0])
    variant("raw_spacing_zero.json", spacing_mm=[1.0, 0.0, 1.0])
    variant("raw_spacing_negative.json", spacing_mm=[1.0, 1.0, -2.0])
    variant("raw_spacing_two_entries.json", spacing_mm=[1.0, 1.0])
    variant("raw_byte_order_bad.json", byte_order="middle")
    variant("raw_header_bytes_negative.json", header_bytes=-4)
    variant("raw_slope_zero.json", rescale_slope=0)
    variant("raw_unknown_field.json", spacing=[1, 1, 1])
    variant("raw_data_file_missing.json", file="does_not_exist.raw")
    variant("raw_world_and_spacing.json", world_from_voxel=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    variant("raw_world_singular.json", spacing_mm=None,
            world_from_voxel=[[1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    variant("raw_world_3_rows.json", spacing_mm=None, world_from_voxel=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]])
    write_json("raw_spacing_overflow.json", json.dumps(base).replace("[1.0, 1.0, 1.0]", "[1e999, 1.0, 1.0]"))
    write_json("raw_not_json.json", '{"file": "raw_voxels_4x4x4_uint16.raw", "dims": [4, 4, 4],,}\n')
    write_json("raw_top_level_array.json", [1, 2, 3])
    write("raw_orphan.raw", data(64))  # no raw_orphan.json beside it


if __name__ == "__main__":
    main()
    write_mesh_corpus()
    write_frame_corpus()
    write_calibration_corpus()

#!/usr/bin/python3
"""Checks that tools/bench/vtk_volume_render.py shows VTK the view our camera defines: a bright
blob at a known world point P must land on the pixel that DESIGN.md "Cameras" gives for P.

    xvfb-run -a -s "-screen 0 1024x1024x24" /usr/bin/python3 tools/bench/vtk_camera_check.py \\
        [--mapper gpu|cpu|both] [--tolerance-px 1.0] [--keep DIR] [--skip-diagnostics]

It writes small synthetic NIfTI volumes (65^3 voxels of 1 mm, uint16 with scl_slope 0.5 and
scl_inter 10) whose grids are oblique (rotated and offset) and holds one Gaussian blob centred
on a voxel centre, whose world point is P = affine @ [i, j, k, 1]. The volumes exercise the
sform (with a different, wrong qform beside it, so reading the qform would fail the check), a
qform-only file, and a mirrored sform (det < 0). For each view it runs vtk_volume_render.py
--mode mip --frames 1 as a subprocess, reads the PNG it wrote, and compares the blob's pixel
with the closed form of our camera:
    f = D/|D|, r = normalize(f x U), u = r x f, s = 2 tan(F/2) / H,
    i = (W-1)/2 + (P-E).r / ((P-E).f s),   j = (H-1)/2 - (P-E).u / ((P-E).f s).
The measured pixel is the intensity-weighted centroid of the pixels above half the peak near the
brightest pixel; it must be within --tolerance-px (Euclidean) of the closed form, and the
brightest pixel within one pixel in i and in j. The orbit view also checks the eye that
vtk_volume_render.py reports against the orbit definition computed here independently, and the
value range against slope/intercept. The views include non-square images.

Diagnostics (reported, never failing; --skip-diagnostics leaves them out): the same view with
the orientation passed as vtkImageData.SetDirectionMatrix instead of a vtkVolume user matrix,
per mapper, to show which of the Debian build's mappers honour the direction matrix.

Prints one JSON object {"passed", "views": [...], "diagnostics": [...]}; exit code 1 if any
view fails, 2 if a render could not be run.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import nibabel as nib
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from image_error import read_png  # noqa: E402

N = 65
SLOPE, INTER = 0.5, 10.0


def rotation(axis, deg):
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def make_affine(rot, offset, mirror=False):
    a = np.eye(4)
    a[:3, :3] = rot
    if mirror:
        a[:3, 0] = -a[:3, 0]
    a[:3, 3] = offset
    return a


def write_volume(path, affine, blob_index, use="sform"):
    idx = np.indices((N, N, N)).astype(np.float64)
    d2 = sum((idx[a] - blob_index[a]) ** 2 for a in range(3))
    stored = np.round(2000.0 * np.exp(-d2 / (2.0 * 1.5 ** 2))).astype(np.uint16)
    img = nib.Nifti1Image(stored, affine)
    if use == "sform":
        img.set_sform(affine, code=1)
        wrong = np.eye(4)
        wrong[:3, 3] = [-32.0, -32.0, -32.0]
        img.set_qform(wrong, code=1)  # a different qform: reading it would misplace the blob
    else:
        img.set_sform(np.eye(4), code=0)
        img.set_qform(affine, code=1)
    img.header.set_data_dtype(np.uint16)
    img.header.set_slope_inter(SLOPE, INTER)
    nib.save(img, path)
    world = affine @ np.array([*blob_index, 1.0])
    # nibabel stores the qform as a quaternion: use the affine the file really holds
    back = nib.load(path)
    held = back.header.get_sform() if use == "sform" else back.header.get_qform()
    return (held @ np.array([*blob_index, 1.0]))[:3], world[:3], float(stored.max())


def expected_pixel(p, eye, center, up, fov_deg, w, h):
    f = np.asarray(center, float) - np.asarray(eye, float)
    f /= np.linalg.norm(f)
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    s = 2.0 * math.tan(math.radians(fov_deg) / 2.0) / h
    d = np.asarray(p, float) - np.asarray(eye, float)
    depth = d @ f
    return (w - 1) / 2.0 + (d @ r) / (depth * s), (h - 1) / 2.0 - (d @ u) / (depth * s)


def measure_blob(rgb):
    grey = rgb.astype(np.float64).mean(axis=2)
    j0, i0 = np.unravel_index(np.argmax(grey), grey.shape)
    peak = grey[j0, i0]
    lo_j, hi_j = max(0, j0 - 12), min(grey.shape[0], j0 + 13)
    lo_i, hi_i = max(0, i0 - 12), min(grey.shape[1], i0 + 13)
    win = grey[lo_j:hi_j, lo_i:hi_i]
    weight = np.where(win >= 0.5 * peak, win, 0.0)
    jj, ii = np.mgrid[lo_j:hi_j, lo_i:hi_i]
    ci = float((weight * ii).sum() / weight.sum())
    cj = float((weight * jj).sum() / weight.sum())
    return {"argmax": [int(i0), int(j0)], "centroid": [ci, cj], "peak": float(peak),
            "pixels_lit": int((grey > 0.5 * peak).sum())}


def orbit_eye(lo, hi, az_deg, fov_deg):
    center = 0.5 * (lo + hi)
    radius = 0.5 * np.linalg.norm(hi - lo)
    dist = radius / math.sin(math.radians(fov_deg) / 2.0)
    offset = rotation("z", az_deg) @ np.array([0.0, dist, 0.0])  # eye at c + dist * y (anterior), turned about +z
    return center + offset, center


def faces_bounds(affine):
    corners = np.array([[i, j, k, 1.0] for i in (-0.5, N - 0.5) for j in (-0.5, N - 0.5) for k in (-0.5, N - 0.5)])
    w = (affine @ corners.T).T[:, :3]
    return w.min(axis=0), w.max(axis=0)


def run_render(volume, view, mapper, out_prefix, extra=()):
    cmd = [sys.executable, os.path.join(HERE, "vtk_volume_render.py"), "--in", volume, "--mode", "mip",
           "--width", str(view["width"]), "--height", str(view["height"]), "--frames", "1",
           "--sample-mm", "0.25", "--mapper", mapper, "--out-prefix", out_prefix, "--fov-deg", str(view["fov_deg"])]
    if "orbit_deg" in view:
        cmd += ["--orbit-deg", str(view["orbit_deg"])]
    else:
        for key in ("eye", "center", "up"):
            cmd += [f"--{key}"] + [repr(float(v)) for v in view[key]]
    cmd += list(extra)
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"vtk_volume_render.py failed ({proc.returncode}): {proc.stderr.strip()[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main():
    p = argparse.ArgumentParser(description="checks vtk_volume_render.py's camera against DESIGN.md")
    p.add_argument("--mapper", choices=["gpu", "cpu", "both"], default="both")
    p.add_argument("--tolerance-px", type=float, default=1.0)
    p.add_argument("--keep", help="keep the volumes and images in this directory")
    p.add_argument("--skip-diagnostics", action="store_true")
    a = p.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="vtk_camera_check_")
    os.makedirs(work, exist_ok=True)
    mappers = ["gpu", "cpu"] if a.mapper == "both" else [a.mapper]

    rot = rotation("z", 25.0) @ rotation("x", -35.0) @ rotation("y", 10.0)
    vols = {
        "sform_oblique": (make_affine(rot, [12.5, -40.0, 30.0]), (44, 21, 30), "sform"),
        "qform_only": (make_affine(rotation("y", 20.0) @ rotation("z", -50.0), [-20.0, 15.0, -45.0]), (18, 40, 36), "qform"),
        "sform_mirrored": (make_affine(rot, [5.0, 5.0, 5.0], mirror=True), (30, 45, 20), "sform"),
    }
    blob = {}
    for name, (aff, idx, use) in vols.items():
        path = os.path.join(work, f"{name}.nii.gz")
        p_held, p_nominal, stored_max = write_volume(path, aff, idx, use)
        held = nib.load(path)
        held_aff = held.header.get_sform() if use == "sform" else held.header.get_qform()
        blob[name] = {"path": path, "P": p_held, "affine": held_aff, "range": [INTER, INTER + SLOPE * stored_max]}

    def centre_of(name):
        lo, hi = faces_bounds(blob[name]["affine"])
        return 0.5 * (lo + hi)

    c1, c2, c3 = centre_of("sform_oblique"), centre_of("qform_only"), centre_of("sform_mirrored")
    views = [
        {"name": "sform oblique, 256x256, fov 40", "volume": "sform_oblique", "width": 256, "height": 256,
         "eye": (c1 + [90.0, -140.0, 60.0]).tolist(), "center": (c1 + [3.0, -2.0, 4.0]).tolist(),
         "up": [0.1, 0.2, 1.0], "fov_deg": 40.0},
        {"name": "qform only, 320x200, fov 25, tilted up", "volume": "qform_only", "width": 320, "height": 200,
         "eye": (c2 + [-170.0, 60.0, -80.0]).tolist(), "center": (c2 + [-4.0, 6.0, 0.0]).tolist(),
         "up": [0.4, 0.3, 1.0], "fov_deg": 25.0},
        {"name": "mirrored sform, 200x300, fov 60, eye near", "volume": "sform_mirrored", "width": 200, "height": 300,
         "eye": (c3 + [30.0, 75.0, -40.0]).tolist(), "center": c3.tolist(),
         "up": [0.0, 0.0, 1.0], "fov_deg": 60.0},
        {"name": "orbit 40 deg, 240x180, fov 30", "volume": "sform_oblique", "width": 240, "height": 180,
         "orbit_deg": 40.0, "fov_deg": 30.0},
        {"name": "sform oblique, 256x256, --extent faces", "volume": "sform_oblique", "width": 256, "height": 256,
         "eye": (c1 + [90.0, -140.0, 60.0]).tolist(), "center": (c1 + [3.0, -2.0, 4.0]).tolist(),
         "up": [0.1, 0.2, 1.0], "fov_deg": 40.0, "extra": ["--extent", "faces"]},
    ]
    report = {"tolerance_px": a.tolerance_px, "work_dir": work, "views": [], "diagnostics": []}
    passed = True
    try:
        for n, view in enumerate(views):
            b = blob[view["volume"]]
            prefix = os.path.join(work, f"view{n}")
            out = run_render(b["path"], view, a.mapper, prefix, view.get("extra", ()))
            entry = {"name": view["name"], "P_world": b["P"].tolist()}
            if "orbit_deg" in view:
                lo, hi = faces_bounds(b["affine"])
                eye, center = orbit_eye(lo, hi, view["orbit_deg"], view["fov_deg"])
                cam = out["camera"]
                eye_err = float(np.linalg.norm(np.array(cam["eye"]) - eye))
                centre_err = float(np.linalg.norm(np.array(cam["center"]) - center))
                entry["orbit_eye_error_mm"], entry["orbit_center_error_mm"] = eye_err, centre_err
                view_cam = (eye, center, np.array([0.0, 0.0, 1.0]))
                if eye_err > 1e-6 or centre_err > 1e-6:
                    passed = False
                    entry["orbit_ok"] = False
            else:
                view_cam = (view["eye"], view["center"], view["up"])
            range_err = max(abs(x - y) for x, y in zip(out["value_range"], b["range"]))
            entry["value_range"], entry["value_range_error"] = out["value_range"], range_err
            if range_err > 1e-3:
                passed = False
            ei, ej = expected_pixel(b["P"], *view_cam, view["fov_deg"], view["width"], view["height"])
            entry["expected_px"] = [ei, ej]
            if not (12 <= ei <= view["width"] - 13 and 12 <= ej <= view["height"] - 13):
                raise RuntimeError(f"view {view['name']}: the blob projects to ({ei:.1f}, {ej:.1f}), too near the border")
            for kind in mappers:
                rgb = read_png(out[kind]["image"])
                if rgb.shape[:2] != (view["height"], view["width"]):
                    raise RuntimeError(f"{out[kind]['image']} is {rgb.shape[1]}x{rgb.shape[0]}")
                m = measure_blob(rgb)
                dist = math.hypot(m["centroid"][0] - ei, m["centroid"][1] - ej)
                am = max(abs(m["argmax"][0] - ei), abs(m["argmax"][1] - ej))
                ok = bool(dist <= a.tolerance_px and am <= 1.0)
                m.update({"centroid_error_px": dist, "argmax_error_px_chebyshev": am, "ok": ok,
                          "image": out[kind]["image"]})
                entry[kind] = m
                passed = passed and ok
            report["views"].append(entry)
        if not a.skip_diagnostics:
            view = views[0]
            b = blob[view["volume"]]
            ei, ej = expected_pixel(b["P"], view["eye"], view["center"], view["up"], view["fov_deg"],
                                    view["width"], view["height"])
            for kind in ["gpu", "cpu"]:
                diag = {"name": "direction matrix instead of user matrix", "mapper": kind}
                try:
                    out = run_render(b["path"], view, kind, os.path.join(work, f"diag_dir_{kind}"),
                                     ["--geometry", "direction-matrix"])
                    m = measure_blob(read_png(out[kind]["image"]))
                    diag["centroid_error_px"] = math.hypot(m["centroid"][0] - ei, m["centroid"][1] - ej)
                    diag["honours_direction_matrix"] = bool(diag["centroid_error_px"] <= a.tolerance_px)
                except (RuntimeError, ZeroDivisionError) as e:
                    diag["error"] = str(e)[-500:]
                report["diagnostics"].append(diag)
    except RuntimeError as e:
        report["passed"] = False
        report["error"] = str(e)
        print(json.dumps(report))
        return 2
    report["passed"] = passed
    print(json.dumps(report))
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""The scikit-image peer of `angiofuse analyze` (issue 14; VMTK is not in Debian 12): the
vessel mask at a given threshold, skimage.morphology.skeletonize_3d, and
scipy.ndimage.distance_transform_edt (with the voxel spacing), the diameter at a skeleton voxel
being twice its distance to the nearest background voxel centre. Prints one JSON object.

    /usr/bin/python3 tools/bench/skimage_vessels.py --in VOLUME.nii.gz --threshold T
        [--truth TRUTH.json] [--repeats 3]

Times (min and median over the repeats): thresholding, skeletonize_3d, the distance transform.
With --truth (written by bench_analysis next to its phantoms), the mean diameter over the
skeleton voxels near each true branch axis, selected by the same rule as our measurement
(within the branch's reach of its axis, away from the trunk and the branch's free end).
"""
import argparse
import json
import statistics
import time

import nibabel as nib
import numpy as np
from scipy import ndimage
from skimage.morphology import skeletonize_3d


def timed(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(1000.0 * (time.perf_counter() - t))
    return out, {"min_ms": min(times), "median_ms": statistics.median(times)}


def distance_to_polyline(points, p):
    a, b = points[:-1], points[1:]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0.0, 1.0)
    return np.min(np.linalg.norm(p - (a + t[:, None] * ab), axis=1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--in", dest="path", required=True)
    ap.add_argument("--threshold", type=float, required=True)
    ap.add_argument("--truth")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    img = nib.load(a.path)
    data = np.asarray(img.dataobj, dtype=np.float32)
    slope, inter = img.header.get_slope_inter()
    if slope is not None and slope != 0:
        data = data * slope + (inter or 0.0)
    spacing = tuple(float(s) for s in img.header.get_zooms()[:3])
    mask, t_mask = timed(lambda: data >= a.threshold, a.repeats)
    skeleton, t_skel = timed(lambda: skeletonize_3d(mask) > 0, a.repeats)
    edt, t_edt = timed(lambda: ndimage.distance_transform_edt(mask, sampling=spacing), a.repeats)
    total = t_mask["median_ms"] + t_skel["median_ms"] + t_edt["median_ms"]
    out = {"in": a.path, "threshold": a.threshold, "voxels": int(mask.sum()), "skeleton_voxels": int(skeleton.sum()),
           "threshold_step": t_mask, "skeletonize_3d": t_skel, "distance_transform_edt": t_edt, "total_median_ms": total}
    if a.truth:
        truth = json.load(open(a.truth))
        affine = img.affine
        idx = np.argwhere(skeleton)
        world = (affine[:3, :3] @ idx.T).T + affine[:3, 3]
        diam = 2.0 * edt[skeleton]
        branches = []
        y0, rt = truth["trunk_y"], truth["trunk_radius_mm"]
        for br in truth["branches"]:
            axis = np.array(br["axis_mm"])
            b, r = br["branch"], 0.5 * br["true_diameter_mm"]
            sel = []
            for k, p in enumerate(world):
                if distance_to_polyline(axis, p) > br["reach_mm"]:
                    continue
                if b < 0:
                    if p[0] < 4.0 or p[0] > 60.0:
                        continue
                    if any(abs(p[0] - o["axis_mm"][0][0]) < 0.5 * o["true_diameter_mm"] + 2.0 for o in truth["branches"] if o["branch"] >= 0):
                        continue
                else:
                    if abs(p[1] - y0) <= rt + 3.0 * r + 1.5 or np.linalg.norm(p - axis[-1]) <= 2.0 * r + 2.0:
                        continue
                sel.append(k)
            d = float(np.mean(diam[sel])) if sel else 0.0
            branches.append({"branch": b, "true_diameter_mm": br["true_diameter_mm"], "points": len(sel),
                             "measured_diameter_mm": d})
        out["branches"] = branches
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Times VTK's iso-surface filters (and scikit-image's) on a NIfTI volume at one iso-value, in
physical units (scl_slope/scl_inter applied, as angiofuse does), and prints one JSON object.

    /usr/bin/python3 tools/bench/vtk_flying_edges.py [--in ../shared/data/avm_angio.nii.gz]
        [--iso 150] [--repeats 5] [--threads 2]

Each filter runs `repeats` times on the same in-memory image; the minimum and median wall time
of Update() are reported (input conversion is not timed). vtkFlyingEdges3D and
vtkMarchingCubes use VTK's SMP backend with --threads threads where the build supports it.
"""
import argparse
import json
import statistics
import time

import nibabel as nib
import numpy as np
import vtk
from vtk.util import numpy_support


def to_vtk_image(physical, spacing, vtk_type=vtk.VTK_FLOAT):
    image = vtk.vtkImageData()
    nx, ny, nz = physical.shape
    image.SetDimensions(nx, ny, nz)
    image.SetSpacing(*spacing)
    flat = np.ascontiguousarray(physical.transpose(2, 1, 0)).ravel()  # x fastest
    array = numpy_support.numpy_to_vtk(flat, deep=True, array_type=vtk_type)
    image.GetPointData().SetScalars(array)
    return image


def time_filter(make, image, iso, repeats):
    times, triangles, points = [], 0, 0
    for _ in range(repeats):
        f = make()
        f.SetInputData(image)
        f.SetValue(0, iso)
        f.ComputeNormalsOn()
        t0 = time.perf_counter()
        f.Update()
        times.append((time.perf_counter() - t0) * 1000.0)
        out = f.GetOutput()
        triangles, points = out.GetNumberOfPolys(), out.GetNumberOfPoints()
    return {"min_ms": min(times), "median_ms": statistics.median(times),
            "triangles": triangles, "vertices": points}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--in", dest="path", default="../shared/data/avm_angio.nii.gz")
    p.add_argument("--iso", type=float, default=150.0)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--native", action="store_true",
                   help="also time vtkFlyingEdges3D on the stored (unscaled) voxel type at iso / slope")
    a = p.parse_args()

    img = nib.load(a.path)
    physical = np.asarray(img.dataobj, dtype=np.float32)  # applies scl_slope / scl_inter
    spacing = [float(s) for s in img.header.get_zooms()[:3]]
    image = to_vtk_image(physical, spacing)

    smp = vtk.vtkSMPTools()
    smp.Initialize(a.threads)
    result = {"file": a.path, "iso": a.iso, "dims": list(physical.shape), "voxels": int(physical.size),
              "vtk_version": vtk.vtkVersion.GetVTKVersion(), "threads": a.threads,
              "smp_backend": smp.GetBackend() if hasattr(smp, "GetBackend") else "unknown"}
    result["vtkFlyingEdges3D"] = time_filter(vtk.vtkFlyingEdges3D, image, a.iso, a.repeats)
    result["vtkMarchingCubes"] = time_filter(vtk.vtkMarchingCubes, image, a.iso, a.repeats)
    if a.native:
        stored = np.asarray(img.dataobj.get_unscaled())
        slope = float(img.dataobj.slope) if np.isfinite(img.dataobj.slope) else 1.0
        inter = float(img.dataobj.inter) if np.isfinite(img.dataobj.inter) else 0.0
        native = to_vtk_image(stored, spacing, numpy_support.get_vtk_array_type(stored.dtype))
        result["vtkFlyingEdges3D_native"] = time_filter(vtk.vtkFlyingEdges3D, native, (a.iso - inter) / slope, a.repeats)
        result["vtkFlyingEdges3D_native"]["dtype"] = str(stored.dtype)
    try:
        from skimage import measure
        times = []
        for _ in range(a.repeats):
            t0 = time.perf_counter()
            verts, faces, _, _ = measure.marching_cubes(physical, a.iso, spacing=spacing)
            times.append((time.perf_counter() - t0) * 1000.0)
        result["skimage_marching_cubes"] = {"min_ms": min(times), "median_ms": statistics.median(times),
                                            "triangles": int(len(faces)), "vertices": int(len(verts))}
    except ImportError:
        result["skimage_marching_cubes"] = None
    print(json.dumps(result))


if __name__ == "__main__":
    main()

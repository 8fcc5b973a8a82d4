#!/usr/bin/python3
"""Times VTK's volume renderers on the same view and optical model as `angiofuse vr`, writes
their images and prints one JSON object.

    xvfb-run -a -s "-screen 0 1024x1024x24" /usr/bin/python3 tools/bench/vtk_volume_render.py \\
        --in ../shared/data/avm_angio.nii.gz --mode dvr|mip|minip|iso [--tf TF.json] [--iso V]
        [--window LO HI] [--width 512 --height 512]
        (--eye X Y Z --center X Y Z --up X Y Z --fov-deg F | --orbit-deg A [--fov-deg F])
        [--frames 20] [--sample-mm 0.5] [--mapper gpu|cpu|both] [--out-prefix PATH]
        [--reference-sample-mm 0.05] [--shading | --no-shading] [--extent centres|faces]

Mappers: gpu = vtkGPUVolumeRayCastMapper (OpenGL; under Xvfb this is Mesa llvmpipe, whose
renderer string is reported: a CPU rasteriser, LP_NUM_THREADS threads, default one per core),
cpu = vtkFixedPointVolumeRayCastMapper with 2 threads. Both have their interactive shortcuts off:
AutoAdjustSampleDistances off, LockSampleDistanceToInputSpacing off, ImageSampleDistance 1 (one
ray per pixel), SampleDistance = --sample-mm (default 0.5 mm, the same for both mappers; VTK's
own automatic choice, reported as vtk_auto_sample_mm, would be the smallest voxel spacing).
Rendering is off-screen at exactly --width x --height.

Timing: one warm-up frame (not timed), then --frames frames. With --orbit-deg the warm-up is at
orbit angle A - 1 and frame k at A + k degrees (1 degree per frame, as `vr --frames N`), so every
frame is a new view; with an explicit camera all frames show the same view. Each frame's time is the wall time of renWin.Render()
plus renWin.WaitForCompletion() (a glFinish); the read-back of the first frame's pixels is not
timed. The JSON gives p50_ms / p95_ms / fps = 1000 / p50 of that, and separately the p50 of
Render() alone and of the finish, to show whether Render() already blocks.

Geometry (DESIGN.md "Conventions"): the physical value is stored * scl_slope + scl_inter, world is
RAS mm from the sform (sform_code > 0), else the qform, world = affine @ [i, j, k, 1] with voxel
centres at integer indices. The NIfTI affine M = R diag(spacing) (+ offset t) is split into
vtkImageData spacing (origin 0, identity direction) and a rigid vtkVolume user matrix [R | t],
which both mappers honour (tools/bench/vtk_camera_check.py verifies that against our camera
model, and shows which mappers honour vtkImageData.SetDirectionMatrix: --geometry
direction-matrix). Distances inside VTK (sample distance, opacity unit distance) are taken in
the image's own frame, which is world mm only because [R | t] is rigid; a sheared affine is
refused. An affine with det < 0 (a mirrored grid) is made proper by flipping the array along i.

Camera (DESIGN.md "Cameras"): eye E, centre C, up U, vertical field of view F over the H rows
edge to edge, pixel (0, 0) the centre of the top-left pixel. VTK's perspective camera with
Position E, FocalPoint C, ViewUp U, ViewAngle F (vertical; UseHorizontalViewAngle off) is the
same pinhole: VTK's view-up is orthogonalised as ours is (u = r x f, r = f x U normalised), its
view angle spans the viewport edge to edge, the horizontal extent follows from the aspect W / H
as ours does, and fragments sit at pixel centres. VTK's image is bottom-up: the PNG and all
comparisons flip it so row 0 is the top. The clipping range is VTK's ResetCameraClippingRange()
around the volume's bounds, every frame (the last one is in the JSON); our near plane is 0.5 mm
from the eye, which differs only when the eye is inside the volume (then VTK's near plane is a
small fraction of the far distance). --orbit-deg A: centre C = centre of the world bounding
box of the voxels' extent (outer voxel faces), distance = radius / sin(F / 2) with the radius
of that box's bounding sphere, eye at C + distance * (0, 1, 0) (anterior, radiological: the
patient's right on the image's left) turned by A degrees about +z (right-handed) through C, up
+z; this is `makeOrbitCamera` in engine/geometry/camera.cpp with elevation and roll 0.

Optical model (DESIGN.md "Volume rendering model") and where VTK's differs:
- dvr: our TF file is a JSON array of {"value", "rgb", "extinction_per_mm"}, linear in value
  between points, constant beyond the ends; alpha = 1 - exp(-tau ds), C += T alpha rgb,
  T *= 1 - alpha, black background. VTK composites the same way (post-classification, colour
  not premultiplied in the TF, front to back, C += T a rgb). VTK's scalar opacity is the opacity
  over a unit distance d0 (SetScalarOpacityUnitDistance(1.0) = 1 mm here), corrected per sample
  to 1 - (1 - a)^(ds / d0), so a = 1 - exp(-tau * 1 mm) gives exactly 1 - exp(-tau ds). VTK
  however interpolates that opacity, not tau, linearly between TF points; with a sparse TF that
  is an error of up to a few hundredths in alpha (the JSON reports it for the given TF:
  property.sparse_max_alpha_error, at --sample-mm). So the TF is sampled densely (256 values
  over the data and TF range, plus every TF point), which leaves property.dense_max_alpha_error,
  negligible. VTK then resamples colour and opacity into lookup tables of its own (a 1-D texture
  for the GPU mapper; fixed-point tables on quantised scalars for the CPU mapper): differences
  of VTK's own, not corrected here (gpu_vs_cpu and the references in the JSON show their size).
- VTK's volume ends at the outer voxel centres; ours at the outer voxel faces with the edge
  value beyond the centres. --extent faces reproduces ours (the array padded by one edge-value
  voxel on every side and clipped by six clipping planes at the outer voxel faces); the default
  --extent centres is VTK as it is used (for a volume whose border is background the images are
  the same, and clipping planes cost the mappers extra work). With faces the fixed-point mapper
  clips where the planes are; VTK 9.1's GPU mapper clips up to about half a voxel outside them
  at silhouettes (measured on a 2 mm cube: 4 px of the padding visible at 256 px, 1 px with
  1 mm voxels), so --extent faces is exact only for the CPU mapper.
- mip / minip: VTK's MAXIMUM / MINIMUM_INTENSITY_BLEND of the trilinear value, shown through a
  grey colour ramp (--window LO black, HI white, clamped; default the volume's min and max) at
  opacity 1, black background where a ray misses the volume, as ours.
- iso: vtkGPUVolumeRayCastMapper's ISOSURFACE blend at --iso, shaded with VTK's headlight and
  default material (9.1: ambient 0.1, diffuse 0.7, specular 0.2, power 10; in the JSON) unless
  --no-shading; colour = the TF's rgb at the iso value, or white. The fixed-point mapper has no
  iso mode: "cpu" then says so.
- Shading is off for dvr/mip/minip unless --shading (VTK's gradient-based Phong shading).
- The 8-bit image is VTK's 8-bit RGB framebuffer, read back as it is (ours: round(255 clamp(C))).

--reference-sample-mm S renders one more frame (the first timed view) with the GPU mapper at
sample distance S (VTK's own fine reference) and reports PSNR / RMSE (8-bit RGB, as
tools/bench/image_error.py) of each mapper's first frame against it (999 dB = identical). The
fixed-point mapper is also compared with its own render at S (psnr_db_vs_own_reference), which
separates its step error from its systematic difference to the GPU mapper.
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import nibabel as nib
import numpy as np
import vtk
from vtk.util import numpy_support

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from image_error import compare, write_png  # noqa: E402

DENSE_TF_SAMPLES = 256


# ----------------------------------------------------------------------------------------------
# Volume

def load_volume(path):
    """Physical values (float32, [i, j, k]), world-from-voxel affine (sform, else qform)."""
    try:
        img = nib.load(path)
        physical = np.asarray(img.dataobj, dtype=np.float32)  # applies scl_slope / scl_inter
    except (OSError, ValueError, nib.filebasedimages.ImageFileError) as e:
        raise SystemExit(f"vtk_volume_render: {path}: cannot read the volume: {e}")
    if physical.ndim == 4 and physical.shape[3] == 1:
        physical = physical[:, :, :, 0]
    if physical.ndim != 3:
        raise SystemExit(f"vtk_volume_render: {path}: a 3-D volume is needed, got shape {physical.shape}")
    h = img.header
    if int(h["sform_code"]) > 0:
        affine, source = h.get_sform(), "sform"
    elif int(h["qform_code"]) > 0:
        affine, source = h.get_qform(), "qform"
    else:
        affine, source = h.get_base_affine(), "base (no sform/qform)"
    return physical, np.asarray(affine, dtype=np.float64), source


def world_bounds_faces(affine, shape):
    """Axis-aligned world bounding box of the voxels' extent (outer voxel faces)."""
    corners = np.array([[i, j, k, 1.0] for i in (-0.5, shape[0] - 0.5) for j in (-0.5, shape[1] - 0.5)
                        for k in (-0.5, shape[2] - 0.5)])
    w = (affine @ corners.T).T[:, :3]
    return w.min(axis=0), w.max(axis=0)


def split_affine(affine, data):
    """affine = [R diag(s) | t] with R a proper rotation; flips the array along i if det < 0."""
    m = affine[:3, :3]
    spacing = np.linalg.norm(m, axis=0)
    if np.any(spacing <= 0):
        raise SystemExit("vtk_volume_render: the affine has a zero column")
    r = m / spacing
    if not np.allclose(r.T @ r, np.eye(3), atol=1e-4):
        raise SystemExit("vtk_volume_render: the affine is sheared; VTK's sample and opacity distances would not be mm")
    flipped = False
    if np.linalg.det(r) < 0:
        flip = np.eye(4)
        flip[0, 0], flip[0, 3] = -1.0, data.shape[0] - 1.0  # i = (n0 - 1) - i'
        affine = affine @ flip
        data = data[::-1, :, :]
        r[:, 0] = -r[:, 0]
        flipped = True
    return affine, data, spacing, r, affine[:3, 3].copy(), flipped


def to_vtk_matrix(a):
    m = vtk.vtkMatrix4x4()
    for i in range(4):
        for j in range(4):
            m.SetElement(i, j, float(a[i][j]))
    return m


class VtkVolumeData:
    """The volume as vtkImageData plus the vtkVolume user matrix (or direction matrix) and planes."""

    def __init__(self, physical, affine, geometry="user-matrix", extent="centres"):
        self.shape = physical.shape
        self.world_lo, self.world_hi = world_bounds_faces(affine, physical.shape)
        affine, data, spacing, r, t, self.flipped = split_affine(affine, physical)
        self.spacing = spacing
        faces_affine = affine
        if extent == "faces":
            data = np.pad(data, 1, mode="edge")
            shift = np.eye(4)
            shift[:3, 3] = -1.0  # new index = old index + 1
            affine = affine @ shift
            t = affine[:3, 3].copy()
        self.image = vtk.vtkImageData()
        nx, ny, nz = data.shape
        self.image.SetDimensions(nx, ny, nz)
        self.image.SetSpacing(*[float(s) for s in spacing])
        flat = np.ascontiguousarray(data.transpose(2, 1, 0)).ravel()  # x fastest
        self.image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(flat, deep=True, array_type=vtk.VTK_FLOAT))
        self.geometry = geometry
        rigid = np.eye(4)
        rigid[:3, :3], rigid[:3, 3] = r, t
        if geometry == "user-matrix":
            self.image.SetOrigin(0.0, 0.0, 0.0)
            self.user_matrix = to_vtk_matrix(rigid)
        elif geometry == "direction-matrix":
            self.image.SetOrigin(*[float(v) for v in t])
            d = vtk.vtkMatrix3x3()
            for i in range(3):
                for j in range(3):
                    d.SetElement(i, j, float(r[i, j]))
            self.image.SetDirectionMatrix(d)
            self.user_matrix = None
        else:
            raise SystemExit(f"vtk_volume_render: unknown --geometry {geometry}")
        self.value_range = (float(physical.min()), float(physical.max()))
        self.planes = None
        if extent == "faces":  # six planes at the outer voxel faces, normals into the volume
            self.planes = vtk.vtkPlaneCollection()
            for axis in range(3):
                n = r[:, axis]
                for idx, sign in ((-0.5, 1.0), (self.shape[axis] - 0.5, -1.0)):
                    p = np.zeros(4)
                    p[3] = 1.0
                    p[axis] = idx
                    world = faces_affine @ p
                    plane = vtk.vtkPlane()
                    plane.SetOrigin(*[float(v) for v in world[:3]])
                    plane.SetNormal(*[float(v) for v in sign * n])
                    self.planes.AddItem(plane)
        self.auto_sample_mm = float(spacing.min())  # VTK's AutoAdjustSampleDistances choice

    def make_actor(self, mapper, prop):
        mapper.SetInputData(self.image)
        if self.planes is not None:
            mapper.SetClippingPlanes(self.planes)
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)
        if self.user_matrix is not None:
            volume.SetUserMatrix(self.user_matrix)
        return volume


# ----------------------------------------------------------------------------------------------
# Transfer function and volume property

def read_tf(path):
    with open(path) as f:
        points = json.load(f)
    if not isinstance(points, list) or not points:
        raise SystemExit(f"vtk_volume_render: {path}: the TF must be a non-empty JSON array of points")
    out = []
    for k, p in enumerate(points):
        try:
            v, rgb, tau = float(p["value"]), [float(c) for c in p["rgb"]], float(p["extinction_per_mm"])
        except (KeyError, TypeError, ValueError):
            raise SystemExit(f"vtk_volume_render: {path}: point {k} needs value, rgb[3], extinction_per_mm")
        if len(rgb) != 3 or not all(0.0 <= c <= 1.0 for c in rgb) or not (tau >= 0.0) or not math.isfinite(v):
            raise SystemExit(f"vtk_volume_render: {path}: point {k}: rgb must be 3 values in [0, 1], tau >= 0")
        out.append((v, rgb, tau))
    values = [p[0] for p in out]
    if any(b < a for a, b in zip(values, values[1:])):
        raise SystemExit(f"vtk_volume_render: {path}: TF values must be in ascending order")
    return out


def tf_eval(tf, v):
    """Our TF at values v: rgb (N, 3) and tau (N), linear between points, constant beyond."""
    xs = np.array([p[0] for p in tf])
    rgb = np.stack([np.interp(v, xs, [p[1][c] for p in tf]) for c in range(3)], axis=1)
    tau = np.interp(v, xs, [p[2] for p in tf])
    return rgb, tau


def tf_nodes(tf, value_range):
    """The dense sampling handed to VTK: 256 values over the data and TF range plus the TF points."""
    lo = min(value_range[0], tf[0][0])
    hi = max(value_range[1], tf[-1][0])
    nodes = np.union1d(np.linspace(lo, hi, DENSE_TF_SAMPLES), [p[0] for p in tf])
    return nodes


def alpha_error(node_values, node_opacity, tf, lo, hi, ds):
    """Largest |VTK's alpha - ours| at sample distance ds when VTK linearly interpolates opacity."""
    v = np.linspace(lo, hi, 200001)
    _, tau = tf_eval(tf, v)
    ours = 1.0 - np.exp(-tau * ds)
    a1 = np.clip(np.interp(v, node_values, node_opacity), 0.0, 1.0)  # opacity over d0 = 1 mm
    vtks = 1.0 - np.power(1.0 - a1, ds / 1.0)
    return float(np.max(np.abs(vtks - ours)))


def build_property(args, vol):
    prop = vtk.vtkVolumeProperty()
    prop.SetInterpolationTypeToLinear()
    ctf = vtk.vtkColorTransferFunction()
    ctf.SetColorSpaceToRGB()
    pwf = vtk.vtkPiecewiseFunction()
    info = {}
    lo, hi = vol.value_range
    if args.mode == "dvr":
        tf = read_tf(args.tf)
        nodes = tf_nodes(tf, vol.value_range)
        rgb, tau = tf_eval(tf, nodes)
        opacity = 1.0 - np.exp(-tau * 1.0)  # opacity over the unit distance d0 = 1 mm
        for v, c, a in zip(nodes, rgb, opacity):
            ctf.AddRGBPoint(float(v), float(c[0]), float(c[1]), float(c[2]))
            pwf.AddPoint(float(v), float(a))
        prop.SetScalarOpacityUnitDistance(1.0)
        xs = np.array([p[0] for p in tf])
        sparse_op = 1.0 - np.exp(-np.array([p[2] for p in tf]))
        ds = args.sample_mm
        info = {"tf": args.tf, "tf_points": len(tf), "vtk_points": int(len(nodes)),
                "opacity_unit_distance_mm": 1.0,
                "sparse_max_alpha_error": alpha_error(xs, sparse_op, tf, nodes[0], nodes[-1], ds),
                "dense_max_alpha_error": alpha_error(nodes, opacity, tf, nodes[0], nodes[-1], ds),
                "alpha_error_at_sample_mm": ds}
    elif args.mode in ("mip", "minip"):
        wlo, whi = args.window if args.window else (lo, hi if hi > lo else lo + 1.0)  # constant volume
        if not whi > wlo:
            raise SystemExit("vtk_volume_render: --window needs LO < HI")
        ctf.AddRGBPoint(float(wlo), 0.0, 0.0, 0.0)
        ctf.AddRGBPoint(float(whi), 1.0, 1.0, 1.0)
        pwf.AddPoint(float(min(lo, wlo)), 1.0)
        pwf.AddPoint(float(max(hi, whi)), 1.0)
        info = {"window": [float(wlo), float(whi)]}
    else:  # iso
        if args.iso is None:
            raise SystemExit("vtk_volume_render: --mode iso needs --iso VALUE")
        colour = [1.0, 1.0, 1.0]
        if args.tf:
            colour = [float(c) for c in tf_eval(read_tf(args.tf), np.array([args.iso]))[0][0]]
        ctf.AddRGBPoint(float(lo), *colour)
        ctf.AddRGBPoint(float(hi), *colour)
        pwf.AddPoint(float(lo), 1.0)
        pwf.AddPoint(float(hi), 1.0)
        prop.GetIsoSurfaceValues().SetValue(0, float(args.iso))
        info = {"iso": args.iso, "colour": colour}
    prop.SetColor(ctf)
    prop.SetScalarOpacity(pwf)
    shading = args.shading if args.shading is not None else (args.mode == "iso")
    if shading:
        prop.ShadeOn()
    else:
        prop.ShadeOff()
    info["shading"] = bool(shading)
    if shading:
        info["material"] = {"ambient": prop.GetAmbient(), "diffuse": prop.GetDiffuse(),
                            "specular": prop.GetSpecular(), "specular_power": prop.GetSpecularPower()}
    return prop, info


# ----------------------------------------------------------------------------------------------
# Camera

def camera_for(args, vol, frame):
    """(eye, center, up, fov_deg) of frame `frame` (frame -1 = the warm-up)."""
    if args.orbit_deg is None:
        return np.array(args.eye), np.array(args.center), np.array(args.up), args.fov_deg
    center = 0.5 * (vol.world_lo + vol.world_hi)
    radius = 0.5 * float(np.linalg.norm(vol.world_hi - vol.world_lo))
    dist = radius / math.sin(math.radians(args.fov_deg) / 2.0)
    a = math.radians(args.orbit_deg + frame)
    eye_direction = np.array([-math.sin(a), math.cos(a), 0.0])  # Rz(a) * (0, 1, 0)
    return center + dist * eye_direction, center, np.array([0.0, 0.0, 1.0]), args.fov_deg


def apply_camera(ren, cam_params):
    eye, center, up, fov = cam_params
    cam = ren.GetActiveCamera()
    cam.SetParallelProjection(0)
    cam.SetUseHorizontalViewAngle(0)
    cam.SetPosition(*[float(v) for v in eye])
    cam.SetFocalPoint(*[float(v) for v in center])
    cam.SetViewUp(*[float(v) for v in up])
    cam.SetViewAngle(float(fov))
    cam.OrthogonalizeViewUp()
    ren.ResetCameraClippingRange()


# ----------------------------------------------------------------------------------------------
# Rendering

def renderer_string(ren_win):
    for line in ren_win.ReportCapabilities().splitlines():
        if "OpenGL renderer string" in line:
            return line.split(":", 1)[1].strip()
    return "unknown"


def make_mapper(kind, sample_mm):
    if kind == "gpu":
        m = vtk.vtkGPUVolumeRayCastMapper()
        m.AutoAdjustSampleDistancesOff()
        m.LockSampleDistanceToInputSpacingOff()
        m.SetSampleDistance(float(sample_mm))
        m.SetImageSampleDistance(1.0)
        m.UseJitteringOff()
        settings = {"class": m.GetClassName(), "AutoAdjustSampleDistances": m.GetAutoAdjustSampleDistances(),
                    "LockSampleDistanceToInputSpacing": m.GetLockSampleDistanceToInputSpacing(),
                    "SampleDistance": m.GetSampleDistance(), "ImageSampleDistance": m.GetImageSampleDistance(),
                    "UseJittering": m.GetUseJittering(),
                    "LP_NUM_THREADS": os.environ.get("LP_NUM_THREADS", "unset (llvmpipe: one per core)")}
    else:
        vtk.vtkMultiThreader.SetGlobalMaximumNumberOfThreads(2)
        vtk.vtkMultiThreader.SetGlobalDefaultNumberOfThreads(2)
        m = vtk.vtkFixedPointVolumeRayCastMapper()
        m.SetNumberOfThreads(2)
        m.AutoAdjustSampleDistancesOff()
        m.LockSampleDistanceToInputSpacingOff()
        m.SetSampleDistance(float(sample_mm))
        m.SetInteractiveSampleDistance(float(sample_mm))
        m.SetImageSampleDistance(1.0)
        m.SetMinimumImageSampleDistance(1.0)
        m.SetMaximumImageSampleDistance(1.0)
        m.IntermixIntersectingGeometryOff()
        settings = {"class": m.GetClassName(), "NumberOfThreads": m.GetNumberOfThreads(),
                    "AutoAdjustSampleDistances": m.GetAutoAdjustSampleDistances(),
                    "LockSampleDistanceToInputSpacing": m.GetLockSampleDistanceToInputSpacing(),
                    "SampleDistance": m.GetSampleDistance(),
                    "InteractiveSampleDistance": m.GetInteractiveSampleDistance(),
                    "ImageSampleDistance": m.GetImageSampleDistance(),
                    "MinimumImageSampleDistance": m.GetMinimumImageSampleDistance(),
                    "MaximumImageSampleDistance": m.GetMaximumImageSampleDistance(),
                    "IntermixIntersectingGeometry": m.GetIntermixIntersectingGeometry()}
    return m, settings


def set_blend(mapper, mode):
    if mode == "dvr":
        mapper.SetBlendModeToComposite()
    elif mode == "mip":
        mapper.SetBlendModeToMaximumIntensity()
    elif mode == "minip":
        mapper.SetBlendModeToMinimumIntensity()
    else:
        mapper.SetBlendModeToIsoSurface()


class Scene:
    def __init__(self, args, vol, prop, kind, sample_mm):
        self.args = args
        self.ren_win = vtk.vtkRenderWindow()
        self.ren_win.SetOffScreenRendering(1)
        self.ren_win.SetMultiSamples(0)
        self.ren_win.SetSize(args.width, args.height)
        self.ren = vtk.vtkRenderer()
        self.ren.SetBackground(0.0, 0.0, 0.0)
        self.ren_win.AddRenderer(self.ren)
        self.mapper, self.settings = make_mapper(kind, sample_mm)
        set_blend(self.mapper, args.mode)
        self.volume = vol.make_actor(self.mapper, prop)
        self.ren.AddVolume(self.volume)

    def render(self, cam_params):
        apply_camera(self.ren, cam_params)
        t0 = time.perf_counter()
        self.ren_win.Render()
        t1 = time.perf_counter()
        self.ren_win.WaitForCompletion()
        t2 = time.perf_counter()
        return (t1 - t0) * 1000.0, (t2 - t1) * 1000.0

    def read_rgb(self):
        w2i = vtk.vtkWindowToImageFilter()
        w2i.SetInput(self.ren_win)
        w2i.SetInputBufferTypeToRGB()
        w2i.ReadFrontBufferOff()
        w2i.ShouldRerenderOff()
        w2i.Update()
        out = w2i.GetOutput()
        w, h, _ = out.GetDimensions()
        if (w, h) != (self.args.width, self.args.height):
            raise SystemExit(f"vtk_volume_render: VTK rendered {w}x{h}, not {self.args.width}x{self.args.height}")
        rgb = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3]
        return np.ascontiguousarray(rgb[::-1])  # VTK's row 0 is the bottom row

    def close(self):
        self.ren_win.Finalize()


def percentile(values, q):
    return float(np.percentile(np.array(values), q))


def run_mapper(args, vol, prop, kind):
    scene = Scene(args, vol, prop, kind, args.sample_mm)
    scene.render(camera_for(args, vol, -1))  # warm-up: uploads, shader compile, table builds
    renderer = renderer_string(scene.ren_win)
    totals, renders, finishes, first = [], [], [], None
    for k in range(args.frames):
        r_ms, f_ms = scene.render(camera_for(args, vol, k))
        renders.append(r_ms)
        finishes.append(f_ms)
        totals.append(r_ms + f_ms)
        if k == 0:
            first = scene.read_rgb()  # not timed
    clipping = list(scene.ren.GetActiveCamera().GetClippingRange())
    scene.close()
    p50 = statistics.median(totals)
    result = {"p50_ms": p50, "p95_ms": percentile(totals, 95), "fps": 1000.0 / p50 if p50 > 0 else None,
              "min_ms": min(totals), "render_only_p50_ms": statistics.median(renders),
              "finish_p50_ms": statistics.median(finishes), "frames": args.frames,
              "sample_mm": scene.settings["SampleDistance"], "renderer": renderer,
              "settings": scene.settings, "last_clipping_range_mm": clipping}
    if args.keep_times:
        result["frame_ms"] = totals
    return result, first


def render_reference(args, vol, prop, kind="gpu"):
    scene = Scene(args, vol, prop, kind, args.reference_sample_mm)
    cam = camera_for(args, vol, 0)
    t_ms = sum(scene.render(cam))
    rgb = scene.read_rgb()
    settings = scene.settings
    scene.close()
    return rgb, t_ms, settings


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--in", dest="path", required=True, help="NIfTI volume")
    p.add_argument("--mode", choices=["dvr", "mip", "minip", "iso"], required=True)
    p.add_argument("--tf", help="TF JSON (our format); required for dvr, optional colour for iso")
    p.add_argument("--iso", type=float, help="iso-value (physical units) for --mode iso")
    p.add_argument("--window", type=float, nargs=2, metavar=("LO", "HI"), help="mip/minip grey window")
    p.add_argument("--width", type=int, default=512)
    p.add_argument("--height", type=int, default=512)
    p.add_argument("--eye", type=float, nargs=3)
    p.add_argument("--center", type=float, nargs=3)
    p.add_argument("--up", type=float, nargs=3)
    p.add_argument("--fov-deg", type=float, default=30.0, help="vertical field of view (default 30)")
    p.add_argument("--orbit-deg", type=float, help="orbit camera azimuth A (frame k at A + k degrees)")
    p.add_argument("--frames", type=int, default=20)
    p.add_argument("--sample-mm", type=float, default=0.5, help="sample distance for both mappers (0.5)")
    p.add_argument("--mapper", choices=["gpu", "cpu", "both"], default="both")
    p.add_argument("--out-prefix", help="write PREFIX_gpu.png / PREFIX_cpu.png (/ PREFIX_ref.png)")
    p.add_argument("--reference-sample-mm", type=float, help="also render a GPU reference at this step")
    p.add_argument("--shading", action=argparse.BooleanOptionalAction, default=None,
                   help="gradient shading (default off, on for iso)")
    p.add_argument("--extent", choices=["centres", "faces"], default="centres",
                   help="volume ends at outer voxel centres (VTK) or faces (ours, via clipping planes)")
    p.add_argument("--geometry", choices=["user-matrix", "direction-matrix"], default="user-matrix",
                   help="how the NIfTI orientation reaches VTK (diagnostic; user-matrix is verified)")
    p.add_argument("--keep-times", action="store_true", help="list every frame's time in the JSON")
    a = p.parse_args(argv)
    explicit = [a.eye, a.center, a.up]
    if a.orbit_deg is None and any(v is None for v in explicit):
        p.error("give --eye, --center and --up (with --fov-deg), or --orbit-deg")
    if a.orbit_deg is not None and any(v is not None for v in explicit):
        p.error("--orbit-deg and --eye/--center/--up exclude each other")
    if a.mode == "dvr" and not a.tf:
        p.error("--mode dvr needs --tf TF.json")
    if not (0.1 <= a.fov_deg <= 170.0):
        p.error("--fov-deg must be in [0.1, 170]")
    if a.width < 1 or a.height < 1 or a.frames < 1 or not a.sample_mm > 0:
        p.error("--width, --height, --frames and --sample-mm must be positive")
    return a


def main(argv=None):
    args = parse_args(argv)
    load_before = os.getloadavg()
    physical, affine, affine_source = load_volume(args.path)
    vol = VtkVolumeData(physical, affine, args.geometry, args.extent)
    prop, prop_info = build_property(args, vol)
    cam0 = camera_for(args, vol, 0)
    result = {"volume": args.path, "dims": list(vol.shape), "spacing_mm": [float(s) for s in vol.spacing],
              "affine_source": affine_source, "mirrored_grid_flipped": vol.flipped,
              "value_range": list(vol.value_range), "mode": args.mode,
              "width": args.width, "height": args.height, "extent": args.extent, "geometry": args.geometry,
              "camera": {"eye": cam0[0].tolist(), "center": cam0[1].tolist(), "up": cam0[2].tolist(),
                         "fov_deg": cam0[3], "frames_turn_deg_per_frame": 1.0 if args.orbit_deg is not None else 0.0},
              "property": prop_info, "vtk_version": vtk.vtkVersion.GetVTKVersion(),
              "vtk_auto_sample_mm": vol.auto_sample_mm}
    if args.orbit_deg is not None:
        result["camera"].update({"orbit_deg": args.orbit_deg,
                                 "orbit_center": (0.5 * (vol.world_lo + vol.world_hi)).tolist(),
                                 "orbit_radius_mm": 0.5 * float(np.linalg.norm(vol.world_hi - vol.world_lo)),
                                 "orbit_distance_mm": float(np.linalg.norm(cam0[0] - cam0[1]))})
    kinds = ["gpu", "cpu"] if args.mapper == "both" else [args.mapper]
    images = {}
    for kind in kinds:
        if kind == "cpu" and args.mode == "iso":
            result["cpu"] = {"skipped": "vtkFixedPointVolumeRayCastMapper has no isosurface blend mode"}
            continue
        stats, rgb = run_mapper(args, vol, prop, kind)
        images[kind] = rgb
        if args.out_prefix:
            stats["image"] = f"{args.out_prefix}_{kind}.png"
            write_png(stats["image"], rgb)
        stats["mean_rgb"] = [float(v) for v in rgb.reshape(-1, 3).mean(axis=0)]
        result[kind] = stats
    if args.reference_sample_mm:
        ref, ref_ms, ref_settings = render_reference(args, vol, prop)
        result["reference"] = {"mapper": "gpu", "sample_mm": ref_settings["SampleDistance"], "render_ms": ref_ms}
        if args.out_prefix:
            result["reference"]["image"] = f"{args.out_prefix}_ref.png"
            write_png(result["reference"]["image"], ref)
        for kind, rgb in images.items():
            err = compare(rgb, ref)
            result[kind]["psnr_db_vs_vtk_reference"] = err["psnr_db"]
            result[kind]["rmse"] = err["rmse"]
            result[kind]["max_abs_vs_vtk_reference"] = err["max_abs"]
        if "cpu" in images:  # the fixed-point mapper against its own fine render, for its step error alone
            own, own_ms, own_settings = render_reference(args, vol, prop, "cpu")
            err = compare(images["cpu"], own)
            result["cpu"].update({"psnr_db_vs_own_reference": err["psnr_db"], "rmse_vs_own_reference": err["rmse"],
                                  "own_reference": {"sample_mm": own_settings["SampleDistance"], "render_ms": own_ms}})
            ref_err = compare(own, ref)
            result["reference"]["cpu_reference_vs_gpu_reference"] = {"psnr_db": ref_err["psnr_db"], "rmse": ref_err["rmse"]}
            if args.out_prefix:
                result["cpu"]["own_reference"]["image"] = f"{args.out_prefix}_cpu_ref.png"
                write_png(result["cpu"]["own_reference"]["image"], own)
    if "gpu" in images and "cpu" in images:
        err = compare(images["gpu"], images["cpu"])
        result["gpu_vs_cpu"] = {"psnr_db": err["psnr_db"], "rmse": err["rmse"], "max_abs": err["max_abs"]}
    result["loadavg_before_after"] = [list(load_before), list(os.getloadavg())]
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())

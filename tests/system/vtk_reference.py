#!/usr/bin/env python3
"""Render a dmvr scene UNSHADED with VTK's vtkFixedPointVolumeRayCastMapper.

    python3 tests/system/vtk_reference.py SCENE.json -o OUT.png

An independent renderer for a first outside check of dmvr's float model (docs/vtk_check.md):
same view (DESIGN.md §6 camera conventions), same transfer function, same sample distance and
opacity correction, trilinear interpolation, composite or MIP, black background, one thread.
Shading in the scene is ignored (the check is unshaded).

The PNG is, by default, the mapper's own 15-bit ray-cast image rounded to 8 bits; with
--via-window it is the window as VTK displays it (which adds a resampling, see
write_window_png). Pixel (0, 0) is the top-left in both.

Needs the python `vtk` modules and numpy (Debian: python3-vtk9, python3-numpy) and an X
display (run it under `xvfb-run -a`, see run_vtk_check.sh). Exit codes: 0 written, 77 VTK or
the display missing (ctest skip), 2 a scene this script does not handle (synthetic volumes,
other volume formats), 1 anything else.
"""
import argparse
import ctypes
import json
import math
import os
import sys

SKIP = 77

try:
    # Import only the modules needed. `import vtk` would load every module, and in Debian's
    # MPI build that makes the object factory hand out vtkPNrrdReader (which fails without an
    # MPI controller) instead of vtkNrrdReader.
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkMultiThreader, vtkSMPTools
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
    from vtkmodules.vtkIOImage import vtkMetaImageReader, vtkNrrdReader, vtkPNGWriter
    from vtkmodules.vtkImagingCore import vtkImageChangeInformation
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderWindow,
                                             vtkRenderer, vtkVolume, vtkVolumeProperty,
                                             vtkWindowToImageFilter)
    from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL window)
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (the image display helper)
except ImportError as e:
    print(f"vtk_reference: VTK python modules not available ({e}); skipping", file=sys.stderr)
    sys.exit(SKIP)


def fail(msg, code=2):
    print(f"vtk_reference: {msg}", file=sys.stderr)
    sys.exit(code)


def resolve(name, scene_path):
    """Paths resolve relative to the scene file, then to $DMVR_DATA (DESIGN §6)."""
    if os.path.isabs(name):
        return name
    beside = os.path.join(os.path.dirname(os.path.abspath(scene_path)), name)
    if os.path.exists(beside):
        return beside
    data = os.environ.get("DMVR_DATA", "")
    if data and os.path.exists(os.path.join(data, name)):
        return os.path.join(data, name)
    fail(f"volume '{name}' found neither beside the scene nor in $DMVR_DATA")


def load_volume(vol, scene_path):
    """The volume as vtkImageData with origin 0 (world = voxel index x spacing)."""
    if "synthetic" in vol:
        fail("synthetic volumes are not supported (dmvr generates them; no independent copy)")
    path = resolve(vol["file"], scene_path)
    lower = path.lower()
    if lower.endswith((".nhdr", ".nrrd")):
        reader = vtkNrrdReader()  # handles detached headers ("data file:") and 16-bit
    elif lower.endswith((".mhd", ".mha")):
        reader = vtkMetaImageReader()
    else:
        fail(f"{path}: only NRRD and MetaImage volumes are supported here")
    reader.SetFileName(path)
    # dmvr ignores any origin in the file: the box runs from 0 to (n-1)*spacing.
    origin0 = vtkImageChangeInformation()
    origin0.SetInputConnection(reader.GetOutputPort())
    origin0.SetOutputOrigin(0.0, 0.0, 0.0)
    origin0.Update()
    image = origin0.GetOutput()
    if image.GetNumberOfPoints() == 0:
        fail(f"{path}: VTK could not read the volume")
    if image.GetNumberOfScalarComponents() != 1:
        fail(f"{path}: expected one scalar component")
    return origin0, image


def camera_setup(cam_spec, dims, spacing):
    """Eye, target, up and the bounding-sphere radius r per DESIGN §6."""
    extent = [(n - 1) * s for n, s in zip(dims, spacing)]
    centre = [0.5 * e for e in extent]
    r = 0.5 * math.sqrt(sum(e * e for e in extent))
    r = max(r, 0.5 * min(spacing))  # a flat volume still gets half a spacing
    if "eye" in cam_spec:
        eye = list(cam_spec["eye"])
        target = list(cam_spec["target"])
        up = list(cam_spec.get("up", [0.0, 1.0, 0.0]))
    else:
        orbit = cam_spec.get("orbit", {})
        az = math.radians(orbit.get("azimuth", 30.0))
        el = math.radians(orbit.get("elevation", 20.0))
        dist = orbit.get("distance", 2.5) * r
        direction = [math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)]
        eye = [c + dist * d for c, d in zip(centre, direction)]
        target = centre
        up = [0.0, 1.0, 0.0]
    return eye, target, up, centre, r


def lattice_planes(eye, target, centre, r):
    """Near/far clipping distances. VTK's fixed-point mapper starts every ray on the near
    clipping plane and places samples at k * sample distance from it, so putting the near
    plane on dmvr's origin plane (perpendicular to the view axis, tangent to the bounding
    sphere on the eye side, or at the eye) makes both renderers use the same lattice."""
    f = [t - e for t, e in zip(target, eye)]
    flen = math.sqrt(sum(x * x for x in f))
    f = [x / flen for x in f]
    d_centre = sum((c - e) * x for c, e, x in zip(centre, eye, f))  # eye to centre along f
    near = d_centre - r
    far = d_centre + r
    # VTK needs near > 0; with the eye inside the sphere dmvr starts at the eye itself.
    near = max(near, 1e-4 * r)
    return near, far * 1.001 + 1e-3 * r


def build_transfer_function(points, max_stored):
    """vtkColorTransferFunction + vtkPiecewiseFunction, piecewise linear, clamped outside."""
    if not points:  # dmvr's default "ramp over the stored range" (assumed grey, alpha 0 to 1)
        points = [[0, 0, 0, 0, 0], [max_stored, 1, 1, 1, 1]]
    colour = vtkColorTransferFunction()
    opacity = vtkPiecewiseFunction()
    colour.ClampingOn()
    opacity.ClampingOn()
    for i, (d, red, green, blue, alpha) in enumerate(points):
        d = float(d)
        # VTK keeps one node per x, so a step (two points at the same density) becomes a
        # ramp 1e-6 wide: the same function except exactly at the step.
        if i > 0 and d <= float(points[i - 1][0]):
            d = float(points[i - 1][0]) + 1e-6
        colour.AddRGBPoint(d, red, green, blue)
        opacity.AddPoint(d, alpha)
    return colour, opacity


def write_window_png(window, path):
    """The picture as VTK shows it: the window read back. vtkWindowToImageFilter gives VTK's
    bottom-up rows and vtkPNGWriter writes the highest row first, so the PNG's top row is the
    window's top row (our pixel row 0); checked with an asymmetric scene. Note VTK's display
    helper draws the ray-cast image as a linearly filtered texture whose texture coordinates
    run from the first to the last texel centre over the full quad: the picture is magnified
    by N/(N-1) about the centre of the drawn rectangle (N its size in pixels) and blurred by up
    to half a pixel towards its edges (docs/vtk_check.md)."""
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()


def write_raycast_png(mapper, width, height, path):
    """The mapper's own ray-cast image, before VTK's texture display: 15-bit fixed point
    RGBA (colour premultiplied by alpha, so over black the colour is the pixel), one ray per
    pixel through its centre. Python only gets the buffer's address as a mangled string
    ('_<hex>_p_void'); ctypes reads it. Rows are bottom-up; pixel (i, j) of the in-use
    rectangle is viewport pixel (origin + i, origin + j). Output value = round(255 * v / 32767),
    dmvr's round(255 * C)."""
    image = mapper.GetRayCastImage()
    mem_w, mem_h = image.GetImageMemorySize()
    use_w, use_h = image.GetImageInUseSize()
    org_x, org_y = image.GetImageOrigin()
    vp_w, vp_h = image.GetImageViewportSize()
    if (vp_w, vp_h) != (width, height):
        fail(f"ray-cast viewport {vp_w}x{vp_h} is not the window {width}x{height}", 1)
    mangled = image.GetImage()
    if not (isinstance(mangled, str) and mangled.endswith("_p_void")):
        fail(f"cannot read the ray-cast image (got {mangled!r}); use --via-window", 1)
    address = int(mangled[1:].split("_")[0], 16)
    buf = (ctypes.c_ushort * (mem_w * mem_h * 4)).from_address(address)
    raw = np.ctypeslib.as_array(buf).reshape(mem_h, mem_w, 4)
    rgb = np.zeros((height, width, 3), dtype=np.float64)  # bottom-up, like VTK
    rgb[org_y:org_y + use_h, org_x:org_x + use_w] = raw[:use_h, :use_w, :3]
    out = np.clip(np.floor(255.0 * rgb / 32767.0 + 0.5), 0, 255).astype(np.uint8)
    # vtkImageData rows are bottom-up as well, and vtkPNGWriter writes the highest row first,
    # so the file's first row is the picture's top row (our pixel row 0).
    vimg = vtkImageData()
    vimg.SetDimensions(width, height, 1)
    vimg.GetPointData().SetScalars(numpy_to_vtk(out.reshape(-1, 3), deep=1))
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(vimg)
    writer.Write()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--time", type=int, default=0, metavar="N",
                    help="also render N more frames and print the mapper's median time per "
                         "frame (vtkFixedPointVolumeRayCastMapper's GetTimeToDraw, one thread)")
    ap.add_argument("--shade", action="store_true",
                    help="shade with VTK's lighting (for --time beside a shaded dmvr scene; "
                         "the image check is unshaded)")
    ap.add_argument("--via-window", action="store_true",
                    help="write the window as VTK displays it instead of the mapper's "
                         "ray-cast image (adds VTK's texture-display resampling)")
    args = ap.parse_args()

    with open(args.scene) as fh:
        scene = json.load(fh)
    if not os.environ.get("DISPLAY"):
        # VTK's X window aborts the process without a display.
        fail("no X display: run under `xvfb-run -a` (run_vtk_check.sh does); skipping", SKIP)

    # One thread: the mapper's threads interleave scan lines and VTK warns results may differ.
    vtkMultiThreader.SetGlobalMaximumNumberOfThreads(1)
    vtkMultiThreader.SetGlobalDefaultNumberOfThreads(1)
    vtkSMPTools.Initialize(1)

    source, image = load_volume(scene["volume"], args.scene)
    dims = image.GetDimensions()
    spacing = image.GetSpacing()
    min_spacing = min(spacing)
    max_stored = 255 if image.GetScalarTypeAsString() == "unsigned char" else 65535

    cam_spec = scene.get("camera", {})
    width = int(cam_spec.get("width", 256))
    height = int(cam_spec.get("height", 256))
    step = float(scene.get("sampling", {}).get("step", 0.5))
    mode = scene.get("mode", "composite")

    # Transfer function and volume property. dmvr: alpha is the opacity of one sample at step 1
    # in units of the smallest spacing, corrected to 1-(1-a)^step. VTK corrects each table
    # entry to 1-(1-a)^(SampleDistance/ScalarOpacityUnitDistance), the same with these two.
    colour, opacity = build_transfer_function(
        scene.get("transfer_function", {}).get("points", []), max_stored)
    prop = vtkVolumeProperty()
    prop.SetColor(colour)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(min_spacing)
    prop.SetInterpolationTypeToLinear()
    prop.SetShade(1 if args.shade else 0)

    mapper = vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputConnection(source.GetOutputPort())
    mapper.SetNumberOfThreads(1)
    mapper.AutoAdjustSampleDistancesOff()
    mapper.LockSampleDistanceToInputSpacingOff()
    mapper.SetSampleDistance(step * min_spacing)  # world units along the ray
    mapper.SetImageSampleDistance(1.0)  # one ray per pixel
    mapper.SetMinimumImageSampleDistance(1.0)
    mapper.SetMaximumImageSampleDistance(1.0)
    mapper.IntermixIntersectingGeometryOff()
    if mode == "mip":
        # VTK's MIP keeps the largest (interpolated) scalar, classifies it and writes colour
        # premultiplied by opacity: c*a over black, as dmvr. No opacity correction in MIP.
        mapper.SetBlendModeToMaximumIntensity()
    else:
        mapper.SetBlendModeToComposite()

    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtkRenderer()
    renderer.SetBackground(0.0, 0.0, 0.0)
    renderer.AddVolume(volume)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.AddRenderer(renderer)
    window.SetSize(width, height)

    eye, target, up, centre, r = camera_setup(cam_spec, dims, spacing)
    cam = renderer.GetActiveCamera()
    cam.SetPosition(*eye)
    cam.SetFocalPoint(*target)
    cam.SetViewUp(*up)
    if cam_spec.get("projection", "perspective") == "parallel":
        cam.ParallelProjectionOn()
        cam.SetParallelScale(r)  # half-height of the view is r
    else:
        cam.ParallelProjectionOff()
        cam.SetViewAngle(float(cam_spec.get("fov_deg", 30.0)))  # full vertical angle
    near, far = lattice_planes(eye, target, centre, r)
    cam.SetClippingRange(near, far)

    window.Render()
    if abs(cam.GetClippingRange()[0] - near) > 1e-9 * max(1.0, near):
        fail(f"VTK changed the clipping range to {cam.GetClippingRange()}", 1)

    if args.time > 0:
        times = []
        for _ in range(args.time):
            volume.Modified()  # cast every ray again
            window.Render()
            times.append(mapper.GetTimeToDraw())
        times.sort()
        print(json.dumps({"vtk_seconds_per_frame": times[len(times) // 2],
                          "frames": len(times)}))

    if args.via_window:
        write_window_png(window, args.output)
    else:
        write_raycast_png(mapper, width, height, args.output)
    window.Finalize()
    return 0


if __name__ == "__main__":
    sys.exit(main())

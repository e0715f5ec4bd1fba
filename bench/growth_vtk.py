#!/usr/bin/python3
"""VTK 9.1's GPU ray caster on the growth bench's cases (docs/performance.md, "How cost grows with the data").

`build/tests/growth_bench --export DIR CASES...` writes each dense or corridor case as a raw volume
plus DIR/<case>.json (dims, type, camera, step, transfer functions, threshold). This script draws the
same volume with vtkOpenGLGPUVolumeRayCastMapper (the mapper settings of
../shared/bench/vtk_baseline.py: fixed sample distance, one ray per pixel, no jittering) at the same
size, camera and sample distance, in the same modes (maximum -> MIP, cloud -> composite with the
opacity per unit distance of one voxel, boundary -> isosurface at the threshold), and prints one
Markdown row per case and mode: first frame (upload included), the median of the next frames, the
pixels that differ from the background, and what VTK reported (its errors, e.g. a texture it cannot
make). Each case runs in its own process (VTK aborts on some failures; the memory goes back), under
a private Xvfb (Debian's VTK is built for GLX only).

Usage:
  /usr/bin/python3 bench/growth_vtk.py DIR [--cases a,b] [--modes maximum,cloud,boundary]
        [--frames 3] [--partitions X,Y,Z] [--png DIR]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "shared", "bench"))
import vtk_baseline  # noqa: E402  (re-executes under /usr/bin/python3 where VTK lives)

import numpy as np  # noqa: E402

MODES = ("maximum", "cloud", "boundary")


def volume_property(desc, mode):
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty

    lo, hi = desc["value_range"]
    at = lambda x: lo + x * (hi - lo)
    ctf, otf = vtkColorTransferFunction(), vtkPiecewiseFunction()
    prop = vtkVolumeProperty()
    prop.SetInterpolationTypeToLinear()
    prop.SetScalarOpacityUnitDistance(desc["cloud_reference_step"])
    if mode == "boundary":
        ctf.AddRGBPoint(lo, 0.9, 0.9, 0.9)
        ctf.AddRGBPoint(hi, 0.9, 0.9, 0.9)
        otf.AddPoint(lo, 1.0)
        otf.AddPoint(hi, 1.0)
        prop.GetIsoSurfaceValues().SetValue(0, desc["threshold"])
        prop.ShadeOn()
        prop.SetAmbient(0.3)
        prop.SetDiffuse(0.7)
        prop.SetSpecular(0.3)
        prop.SetSpecularPower(32.0)
    else:
        for x, r, g, b in desc["colour"]:
            ctf.AddRGBPoint(at(x), r, g, b)
        knots = desc["cloud_opacity"] if mode == "cloud" else [[0.0, 0.0], [1.0, 1.0]]
        for x, a in knots:
            otf.AddPoint(at(x), a)
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    return prop


def run_one(args):
    """One case in this process: every mode, one line of JSON per mode on stdout."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume, vtkWindowToImageFilter
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the factory overrides)
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

    desc = json.load(open(os.path.join(args.dir, args.one + ".json")))
    nx, ny, nz = desc["dims"]
    dtype = np.dtype("<u1" if desc["scalar_type"] == "uint8" else "<f4")
    t = time.perf_counter()
    values = np.fromfile(os.path.join(args.dir, desc["raw"]), dtype=dtype)
    if values.size != nx * ny * nz:
        raise SystemExit("%s: %d values, want %d x %d x %d" % (desc["raw"], values.size, nx, ny, nz))
    img = vtkImageData()
    img.SetDimensions(nx, ny, nz)
    img.SetSpacing(*desc["spacing"])
    img.SetOrigin(*desc["origin"])
    array = numpy_support.numpy_to_vtk(values, deep=False)  # `values` stays alive below
    array.SetName("growth")
    img.GetPointData().SetScalars(array)
    read_ms = (time.perf_counter() - t) * 1e3

    rw = vtkRenderWindow()
    rw.SetOffScreenRendering(1)
    rw.SetMultiSamples(0)
    w, h = desc["size"]
    rw.SetSize(w, h)
    errors = []
    for mode in args.modes.split(","):
        mp = vtk_baseline.new_mapper(desc["step"])
        if args.partitions:
            mp.SetPartitions(*[int(v) for v in args.partitions.split(",")])
        mp.SetInputData(img)
        {"maximum": mp.SetBlendModeToMaximumIntensity, "cloud": mp.SetBlendModeToComposite,
         "boundary": mp.SetBlendModeToIsoSurface}[mode]()
        mode_errors = []
        for o in (mp, rw):
            o.AddObserver(vtkCommand.ErrorEvent, lambda obj, ev, *a: mode_errors.append(ev))
        vol = vtkVolume()
        vol.SetMapper(mp)
        vol.SetProperty(volume_property(desc, mode))
        ren = vtkRenderer()
        ren.SetBackground(*desc["background"])
        ren.AddVolume(vol)
        rw.AddRenderer(ren)
        cam = ren.GetActiveCamera()
        c = desc["camera"]
        cam.SetPosition(*c["position"])
        cam.SetFocalPoint(*c["target"])
        cam.SetViewUp(*c["up"])
        cam.SetViewAngle(c["fov_y_deg"])
        cam.SetClippingRange(c["near"], c["far"])
        t = time.perf_counter()
        rw.Render()
        rw.WaitForCompletion()
        first_ms = (time.perf_counter() - t) * 1e3
        times = []
        for _ in range(args.frames):
            t = time.perf_counter()
            rw.Render()
            rw.WaitForCompletion()
            times.append((time.perf_counter() - t) * 1e3)
        w2i = vtkWindowToImageFilter()
        w2i.SetInput(rw)
        w2i.SetInputBufferTypeToRGB()
        w2i.ReadFrontBufferOff()
        w2i.ShouldRerenderOff()
        w2i.Update()
        out = w2i.GetOutput()
        d = out.GetDimensions()
        pix = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars()).reshape(d[1], d[0], -1)
        bg = np.array([round(v * 255) for v in desc["background"]])
        covered = int(np.sum(np.abs(pix[..., :3].astype(int) - bg).max(axis=-1) > 3))
        if args.png:
            os.makedirs(args.png, exist_ok=True)
            wr = vtkPNGWriter()
            wr.SetFileName(os.path.join(args.png, "%s_%s_vtk.png" % (args.one, mode)))
            wr.SetInputConnection(w2i.GetOutputPort())
            wr.Write()
        vol.GetMapper().ReleaseGraphicsResources(rw)
        rw.RemoveRenderer(ren)
        print(json.dumps(dict(case=args.one, mode=mode, read_ms=read_ms, first_ms=first_ms,
                              frame_ms=statistics.median(times), covered=covered, errors=len(mode_errors))))
        sys.stdout.flush()
    rw.Finalize()
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="the folder growth_bench --export wrote")
    ap.add_argument("--cases", default=None, help="comma list (default: every <case>.json in DIR)")
    ap.add_argument("--modes", default=",".join(MODES))
    ap.add_argument("--frames", type=int, default=3, help="timed frames after the first (default 3)")
    ap.add_argument("--partitions", default=None, help="vtkOpenGLGPUVolumeRayCastMapper::SetPartitions X,Y,Z")
    ap.add_argument("--png", default=None, help="write each case's pictures here")
    ap.add_argument("--one", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        return run_one(args)
    cases = args.cases.split(",") if args.cases else sorted(f[:-5] for f in os.listdir(args.dir) if f.endswith(".json"))
    disp, _ = vtk_baseline.start_private_xvfb()
    print("# VTK GPU ray caster, DISPLAY=%s, %s frames after the first%s" % (
        disp, args.frames, ", partitions " + args.partitions if args.partitions else ""))
    print("| case | VTK mode | first frame ms | frame ms | covered pixels | VTK said |")
    print("|---|---|---:|---:|---:|---|")
    sys.stdout.flush()
    failed = 0
    for case in cases:
        cmd = [sys.executable, os.path.abspath(__file__), args.dir, "--one", case, "--modes", args.modes,
               "--frames", str(args.frames)]
        if args.partitions:
            cmd += ["--partitions", args.partitions]
        if args.png:
            cmd += ["--png", args.png]
        p = subprocess.run(cmd, capture_output=True, text=True)
        err = re.sub(r"\x1b\[[0-9;]*m", "", p.stderr)
        said = sorted(set(re.findall(r"ERR\| \S+ \([^)]*\): ([^\n]+)", err) + re.findall(r"^ERROR: ([^\n]+)", err, re.M)))
        said = "; ".join(s.strip() for s in said)[:300]
        rows = [json.loads(line) for line in p.stdout.splitlines() if line.startswith("{")]
        for r in rows:
            vtk_mode = {"maximum": "MIP", "cloud": "composite", "boundary": "isosurface"}[r["mode"]]
            print("| %s | %s | %.0f | %.1f | %d | %s |" % (r["case"], vtk_mode, r["first_ms"], r["frame_ms"], r["covered"],
                                                          said if r["errors"] or r["covered"] == 0 else ""))
        if p.returncode != 0 or not rows:
            failed += 1
            tail = (err.strip().splitlines() or ["(no output)"])[-1][:200]
            print("| %s | (all) | - | - | - | exit %d: %s %s |" % (case, p.returncode, said, tail))
        sys.stdout.flush()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

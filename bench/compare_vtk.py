#!/usr/bin/python3
"""bauvox against VTK 9.1's GPU ray caster on the very same volumes, transfer functions and cameras.

Runs ../shared/bench/vtk_baseline.py (Debian's python3-vtk9, under a private Xvfb) with
--export-raw, turns every exported case into a bauvox scene (raw volumes through JSON sidecars,
the same colour/opacity functions, iso values, shading coefficients, sample distance and camera),
then times VTK and `bauvox bench` alternately for several rounds on the same machine and prints a
Markdown table of medians and ratios (VTK ms / bauvox ms: above 1 means bauvox is faster).

Case mapping (VTK blend mode -> bauvox mode):
  composite -> cloud (unlit; opacity per opacity_unit_distance, corrected for the step by both)
  shaded    -> cloud with gradient lighting
  mip       -> maximum
  iso       -> boundary at the iso value (colour: the colour function at the iso value)
  box       -> cloud plus the same opaque wall as a mesh (rays end at it)
  multi     -> two cloud layers, "interleaved" compositing (what vtkMultiVolume does)

Usage:
  /usr/bin/python3 bench/compare_vtk.py [--size 512x512] [--n 8] [--rounds 3] [--cases a,b]
        [--bauvox build/bin/bauvox] [--out /tmp/bauvox-vs-vtk]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BASELINE = os.path.join(ROOT, "..", "shared", "bench", "vtk_baseline.py")
MODES = {"composite": "cloud", "max_intensity": "maximum", "isosurface": "boundary"}


def colour_at(ctf, x):
    """Piecewise-linear colour of a VTK colour function (nodes x, r, g, b) at x."""
    if x <= ctf[0][0]:
        return ctf[0][1:4]
    for a, b in zip(ctf, ctf[1:]):
        if a[0] <= x <= b[0]:
            f = 0.0 if b[0] == a[0] else (x - a[0]) / (b[0] - a[0])
            return [a[k] + (b[k] - a[k]) * f for k in range(1, 4)]
    return ctf[-1][1:4]


def sidecar(out_dir, raw, name, volume):
    """A bauvox raw sidecar for one exported volume (origin/spacing from the case)."""
    path = os.path.join(out_dir, "%s.raw.json" % name)
    with open(path, "w") as f:
        json.dump({"bauvox_raw": 1, "data_file": raw["file"], "dims": raw["dims"], "scalar_type": raw["dtype"],
                   "endianness": "little", "spacing": volume["spacing"], "origin": volume["origin"], "name": name}, f, indent=1)
    return os.path.basename(path)


def layer_for(name, file, volume, mode, iso_values):
    lo = min(p[0] for p in volume["color_tf"] + volume["opacity_tf"])
    hi = max(p[0] for p in volume["color_tf"] + volume["opacity_tf"])
    norm = lambda x: min(1.0, max(0.0, (x - lo) / (hi - lo)))
    material = {"ambient": volume["ambient"], "diffuse": volume["diffuse"], "specular": volume["specular"],
                "shininess": max(1.0, volume["specular_power"])}
    layer = {"name": name, "file": file, "mode": mode, "value_range": [lo, hi],
             "transfer_function": {"colour": [[norm(p[0])] + p[1:4] for p in volume["color_tf"]],
                                   "opacity": [[norm(p[0]), min(1.0, p[1])] for p in volume["opacity_tf"]]},
             "cloud": {"lighting": bool(volume["shade"]) and mode == "cloud",
                       "reference_step": volume["opacity_unit_distance"]}}
    if mode == "boundary":
        iso = iso_values[0]
        layer["surface"] = dict(threshold=iso, colour=colour_at(volume["color_tf"], iso), **material)
    else:
        layer["surface"] = material
    return layer


def wall_obj(out_dir, bounds):
    x0, x1, y0, y1, z0, z1 = bounds
    v = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    faces = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (2, 4, 8, 6), (1, 5, 7, 3)]
    with open(os.path.join(out_dir, "wall.mtl"), "w") as f:
        f.write("newmtl wall\nKd 0.78 0.74 0.68\n")
    with open(os.path.join(out_dir, "wall.obj"), "w") as f:
        f.write("mtllib wall.mtl\no wall\nusemtl wall\n")
        f.writelines("v %r %r %r\n" % p for p in v)
        f.writelines("f %d %d %d %d\n" % q for q in faces)
    return "wall.obj"


def scene_for(case, desc, export, out_dir):
    raw = export["raw_volumes"]
    blend = desc["blend"]
    vtk_mode = case.split("_", 1)[1] if "_" in case else "composite"
    layers = []
    for k, volume in enumerate(desc["volumes"]):
        name = volume["name"] + ("_multi" if case == "multi" and volume["name"] == "air" else "")
        file = sidecar(out_dir, raw[volume["name"]], name, volume)
        mode = MODES[blend]
        layers.append(layer_for(name, file, volume, mode, volume["iso_values"]))
    cam = desc["camera"]
    scene = {"bauvox_scene": 1, "name": "VTK case " + case, "volumes": layers,
             "camera": {"position": cam["position"], "target": cam["focal_point"], "up": cam["view_up"],
                        "fov_y_deg": cam["view_angle_deg"], "near": cam["clipping_range"][0] * 0.5,
                        "far": cam["clipping_range"][1] * 2.0},
             "light": {"headlight": True, "ambient": 1.0, "diffuse": 1.0},
             "render": {"size": cam["size"], "step": desc["sample_distance"], "background": export["background_rgb"],
                        "compositing": "interleaved" if case == "multi" else "merge"}}
    if "opaque_box_bounds" in desc:
        scene["model"] = {"file": wall_obj(out_dir, desc["opaque_box_bounds"]),
                          "material": {"ambient": 0.2, "diffuse": 0.8, "specular": 0.0, "shininess": 1.0}}
    path = os.path.join(out_dir, "%s.scene.json" % case)
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    return path


def run_vtk(args, export_dir, out_dir):
    cmd = ["/usr/bin/python3", BASELINE, "--xvfb", "--n", str(args.n), "--size", args.size,
           "--cases", args.cases, "--out", out_dir, "--export-raw", export_dir]
    text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    times, header = {}, ""
    for line in text.splitlines():
        if line.startswith("# VTK"):
            header = line
        m = re.match(r"^(\S+)\s+(\d+x\d+)\s+.*?\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)$", line)
        if m:
            times[m.group(1)] = {"mean_ms": float(m.group(3)), "median_ms": float(m.group(9))}
    return times, header


def run_bauvox(args, scene):
    cmd = [args.bauvox, "bench", scene, "--frames", str(args.n), "--warmup", "3", "--azimuth", "1"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", default="512x512")
    ap.add_argument("--n", type=int, default=8, help="timed frames per case and round")
    ap.add_argument("--rounds", type=int, default=3, help="alternating VTK / bauvox rounds")
    ap.add_argument("--cases", default="concrete_composite,concrete_mip,concrete_iso,concrete_shaded,concrete_box,"
                                       "air_composite,air_mip,air_iso,multi")
    ap.add_argument("--bauvox", default=os.path.join(ROOT, "build", "bin", "bauvox"))
    ap.add_argument("--out", default="/tmp/bauvox-vs-vtk")
    args = ap.parse_args()
    export_dir = os.path.join(args.out, "export")
    os.makedirs(export_dir, exist_ok=True)

    vtk_rounds, bv_rounds, header = [], [], ""
    scenes = None
    for r in range(args.rounds):
        vtk, header = run_vtk(args, export_dir, os.path.join(args.out, "vtk"))
        vtk_rounds.append(vtk)
        if scenes is None:
            with open(os.path.join(export_dir, "scene.json")) as f:
                export = json.load(f)
            scenes = {key.split("@")[0]: scene_for(key.split("@")[0], desc, export, export_dir)
                      for key, desc in export["cases"].items()}
        bv_rounds.append({case: run_bauvox(args, path) for case, path in scenes.items()})
        print("# round %d done" % (r + 1), file=sys.stderr)

    print(header)
    print("# bauvox: %s" % bv_rounds[0][next(iter(bv_rounds[0]))]["renderer"])
    print("# %s, %d frames per case per round, %d alternating rounds; medians over rounds of the per-round medians"
          % (args.size, args.n, args.rounds))
    print()
    print("| case | VTK ms | bauvox ms | VTK / bauvox | bauvox Msamples/s |")
    print("|---|---:|---:|---:|---:|")
    for case in scenes:
        v = statistics.median(r[case]["median_ms"] for r in vtk_rounds if case in r)
        b = statistics.median(r[case]["ms_median"] for r in bv_rounds)
        s = statistics.median(r[case]["msamples_per_s"] for r in bv_rounds)
        print("| %s | %.1f | %.1f | %.2f | %.1f |" % (case, v, b, v / b, s))
    for case in scenes:
        os.makedirs(os.path.join(args.out, "bauvox"), exist_ok=True)
        subprocess.run([args.bauvox, "render", scenes[case], "-o",
                        os.path.join(args.out, "bauvox", "%s_%s.png" % (case, args.size))], check=True, capture_output=True)
    print("\n# pictures: %s/vtk and %s/bauvox" % (args.out, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

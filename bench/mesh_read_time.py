#!/usr/bin/env python3
"""Read time of the shared OpenFOAM and VTK mesh cases (docs/performance.md, "Meshes through the
reader process").

Reads each case with `bauvox info CASE --json` (info resamples the mesh to give its value range)
in the reader process (the default) and with --trusted (in-process, but VTK's part still in the
reader process), for each bauvox given, interleaved, ROUNDS times, and prints the median wall
times. Give two executables (before and after a change) to compare them under the same load.

usage: bench/mesh_read_time.py ROUNDS BAUVOX [BAUVOX...]
"""
import os
import statistics
import subprocess
import sys
import time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
rounds = int(sys.argv[1])
executables = sys.argv[2:]
shared = os.path.join(os.path.dirname(root), "shared", "data")
cases = ["cfd/openfoam_hotroom", "cfd/openfoam_hotroom/VTK/hotroom_1000.vtk", "cfd/kitchen.vtk", "cfd/office.binary.vtk"]


def seconds(args):
    start = time.monotonic()
    out = subprocess.run(args, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed: {out.stderr}")
    return time.monotonic() - start


times = {}
for _ in range(rounds):
    for case in cases:
        for mode in ["reader", "trusted"]:
            for exe in executables:
                args = [exe, "info", os.path.join(shared, case), "--json"] + (["--trusted"] if mode == "trusted" else [])
                times.setdefault((case, mode, exe), []).append(seconds(args))

print("| case | mode | " + " | ".join(executables) + " |")
print("|---|---|" + "---:|" * len(executables))
for case in cases:
    for mode in ["reader", "trusted"]:
        cells = [f"{statistics.median(times[(case, mode, exe)]):.2f}" for exe in executables]
        print(f"| {case} | {mode} | " + " | ".join(cells) + " |")

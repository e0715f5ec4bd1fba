#!/usr/bin/env python3
"""Median wall-clock time of `bauvox info FILE.ifc --json` (read, convert, describe) and its peak
memory (GNU time), for every IFC file in ../shared/data/ifc, beside the process's start-up alone
(the median of `bauvox info --help`), so "read" = whole - start-up. Reported in docs/formats.md.

usage: bench/ifc_read_times.py [BAUVOX] [RUNS]   (defaults: build/bin/bauvox, 5)
"""
import json
import pathlib
import tempfile
import statistics
import subprocess
import sys
import time

root = pathlib.Path(__file__).resolve().parent.parent
bauvox = sys.argv[1] if len(sys.argv) > 1 else str(root / "build" / "bin" / "bauvox")
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
data = root.parent / "shared" / "data" / "ifc"

def median_seconds(args):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(args, capture_output=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


startup = median_seconds([bauvox, "info", "--help"])
print(f"start-up (bauvox info --help): {startup:.3f} s (median of {runs})\n")
print(f"| file | schema | parts | triangles | failed products | whole s | read s | peak MiB |")
print("|---|---|---|---|---|---|---|---|")
for f in sorted(data.glob("*.ifc")):
    times, info, peak = [], None, 0
    for _ in range(runs):
        start = time.perf_counter()
        with tempfile.NamedTemporaryFile("r") as rss:
            # GNU time writes the peak resident set size (KiB) of the run.
            r = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", rss.name, bauvox, "info", str(f), "--json"],
                               capture_output=True, text=True)
            times.append(time.perf_counter() - start)
            peak = max(peak, int(rss.read().strip().splitlines()[-1]) / 1024)
        if r.returncode != 0:
            info = {"error": r.stderr.strip().splitlines()[-1]}
            continue
        info = json.loads(r.stdout)
    if "error" in info:
        whole = statistics.median(times)
        print(f"| {f.name} | - | - | - | - | {whole:.3f} | {whole - startup:.3f} | - |  error: {info['error']}")
    else:
        whole = statistics.median(times)
        print(f"| {f.name} | {info['schema']} | {info['parts']} | {info['triangles']} | {info['failed_products']} "
              f"| {whole:.3f} | {whole - startup:.3f} | {peak:.0f} |")

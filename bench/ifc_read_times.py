#!/usr/bin/env python3
"""Median wall-clock time of `bauvox info FILE.ifc --json` (read, convert, describe) and its peak
memory (GNU time), for every IFC file in ../shared/data/ifc, beside the process's start-up alone
(the median of `bauvox info --help`), so "read" = whole - start-up. Reported in docs/formats.md.

Then the table of docs/performance.md ("Loading IFC models"): per file `bauvox info --json` in the
reader process (the default) and in-process (`--trusted`), and the read alone in-process through
IFC++ and through Assimp where it reads the file (build/tests/ifc_read_bench, one process per reader
and file, so its peak memory is that reader's), all medians of RUNS.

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


bench = pathlib.Path(bauvox).resolve().parent.parent / "tests" / "ifc_read_bench"


def timed_run(args):
    """Wall seconds, peak resident MiB of the largest process (GNU time %M) and the completed process."""
    with tempfile.NamedTemporaryFile("r") as rss:
        start = time.perf_counter()
        r = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", rss.name] + args, capture_output=True, text=True)
        seconds = time.perf_counter() - start
        return seconds, int(rss.read().strip().splitlines()[-1]) / 1024, r


def info_row(f, trusted):
    times, peaks, r = [], [], None
    for _ in range(runs):
        seconds, peak, r = timed_run([bauvox, "info", str(f), "--json"] + (["--trusted"] if trusted else []))
        times.append(seconds)
        peaks.append(peak)
    return statistics.median(times), max(peaks), r


def bench_row(reader, f):
    """ifc_read_bench's JSON line, or {"error": its message}."""
    r = subprocess.run([str(bench), reader, str(f), str(runs)], capture_output=True, text=True)
    if r.returncode != 0:
        return {"error": (r.stderr.strip().splitlines() or ["no message"])[-1].removeprefix("ifc_read_bench: error: ")}
    return json.loads(r.stdout)


def bench_cell(row, counts):
    if "error" in row:
        return "fails: " + row["error"].replace("|", "/")[:120]
    prefix = f"{row['parts']}, {row['triangles']:,}, " if counts else ""
    return prefix + f"{row['median_s']:.2f} / {row['peak_mib']:.0f}"


print("\n| file | schema | parts | triangles | info, reader process: s / peak MiB | info --trusted: s / peak MiB "
      "| IFC++ read in-process: s / peak MiB | Assimp read in-process: parts, triangles, s / peak MiB |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for f in sorted(data.glob("*.ifc")):
    reader_s, reader_peak, r = info_row(f, False)
    trusted_s, trusted_peak, _ = info_row(f, True)
    if r.returncode != 0:
        why = r.stderr.strip().splitlines()[-1]
        print(f"| {f.name} | - | - | - | {reader_s:.2f} / {reader_peak:.0f} | {trusted_s:.2f} / {trusted_peak:.0f} | - | - |  {why}")
        continue
    info = json.loads(r.stdout)
    ifcpp_cell = bench_cell(bench_row("ifcpp", f), False)
    assimp_cell = bench_cell(bench_row("assimp", f), True)
    print(f"| {f.name} | {info['schema']} | {info['parts']:,} | {info['triangles']:,} | {reader_s:.2f} / {reader_peak:.0f} "
          f"| {trusted_s:.2f} / {trusted_peak:.0f} | {ifcpp_cell} | {assimp_cell} |")

#!/usr/bin/env python3
"""The reader process's overhead (docs/performance.md, "The reader process").

Reads each file with `bauvox info FILE --json` (the whole volume: info reads it to give its value
range) in bauvox's reader process and in-process (--trusted), alternately, ROUNDS times, and
prints the median wall time and the peak resident memory (GNU time's %M: the largest process of
bauvox's tree, the reader child included) of each, and the overhead. No file in ../shared/data is
over 10 MB, so a 32 MiB volume of noise is written first (raw + JSON sidecar) and converted by
`bauvox import --trusted` to OpenVDB and HDF5, beside the shared CFD files.

usage: bench/reader_overhead.py [BAUVOX] [ROUNDS]   (default build/bin/bauvox, 5)
"""
import os
import statistics
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
bauvox = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build", "bin", "bauvox")
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
shared = os.path.join(os.path.dirname(root), "shared", "data")


def timed(args):
    """(seconds, peak KiB) of one run."""
    out = subprocess.run(["/usr/bin/time", "-f", "%e %M", bauvox] + args, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"bauvox {' '.join(args)} failed: {out.stderr}")
    seconds, kib = out.stderr.strip().splitlines()[-1].split()
    return float(seconds), int(kib)


with tempfile.TemporaryDirectory(prefix="bauvox-reader-bench-") as tmp:
    # 256^3 uint16 of noise (32 MiB, incompressible), as raw + sidecar, then OpenVDB and HDF5.
    with open(os.path.join(tmp, "noise.raw"), "wb") as raw:
        raw.write(os.urandom(256 * 256 * 256 * 2))
    with open(os.path.join(tmp, "noise.json"), "w") as sidecar:
        sidecar.write('{"bauvox_raw": 1, "data_file": "noise.raw", "dims": [256, 256, 256], "scalar_type": "uint16", '
                      '"endianness": "little", "encoding": "raw", "name": "noise"}')
    made = [os.path.join(tmp, "noise.json")]
    for source, name in [(os.path.join(tmp, "noise.json"), "noise.vdb"), (os.path.join(tmp, "noise.json"), "noise.h5"),
                         (os.path.join(shared, "cfd/kitchen.vtk"), "kitchen.vdb")]:
        out = os.path.join(tmp, name)
        subprocess.run([bauvox, "import", source, "-o", out, "--trusted"], check=True, capture_output=True)
        made.append(out)
    files = [os.path.join(shared, f) for f in ["cfd/kitchen.vtk", "cfd/fluent_room/room.dat.h5", "cfd/openfoam_hotroom",
                                               "volume/hdf5/PMA_1x1x1.h5"]] + made
    print(f"{'file':<28} {'MB':>6} {'in-process s':>12} {'reader s':>9} {'overhead':>9} {'peak in-proc MiB':>16} {'peak reader MiB':>15}")
    for f in files:
        if os.path.isdir(f):
            size = sum(os.path.getsize(os.path.join(d, n)) for d, _, ns in os.walk(f) for n in ns)
        else:
            size = os.path.getsize(f) + (os.path.getsize(f[:-5] + ".raw") if f.endswith("noise.json") else 0)
        trusted, isolated = [], []
        for _ in range(rounds):
            trusted.append(timed(["info", f, "--json", "--trusted"]))
            isolated.append(timed(["info", f, "--json"]))
        t = statistics.median(s for s, _ in trusted)
        r = statistics.median(s for s, _ in isolated)
        mt = max(k for _, k in trusted) / 1024
        mr = max(k for _, k in isolated) / 1024
        print(f"{os.path.basename(f):<28} {size / 1e6:6.1f} {t:12.3f} {r:9.3f} {100 * (r - t) / t:8.1f}% {mt:16.0f} {mr:15.0f}")

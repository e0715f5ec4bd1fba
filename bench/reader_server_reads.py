#!/usr/bin/env python3
"""The fixed cost of one read in the reader process, with and without its fork server
(docs/performance.md, "The reader's fork server").

Renders (CPU reference, 32x24) a scene with 1 layer and one with 9 layers, all naming one small
volume (64^3 float32 of noise, raw + sidecar), ROUNDS times each, alternately: in-process
(--trusted), through the fork server (the default) and with fork + exec per read
(BAUVOX_READER_SERVER=0). One layer is shown (a frame shows at most 8), but the scene loads every
layer, one after another, so the slope
(t9 - t1) / 8 is the cost of one more read, without bauvox's own start and the render.

usage: bench/reader_server_reads.py [BAUVOX] [ROUNDS]   (default build/bin/bauvox, 5)
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
bauvox = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "build", "bin", "bauvox")
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
modes = [("in-process", ["--trusted"], {}), ("fork server", [], {}), ("fork + exec", [], {"BAUVOX_READER_SERVER": "0"})]

with tempfile.TemporaryDirectory(prefix="bauvox-server-bench-") as tmp:
    with open(os.path.join(tmp, "noise.raw"), "wb") as raw:
        raw.write(os.urandom(64 * 64 * 64 * 4))
    with open(os.path.join(tmp, "noise.json"), "w") as sidecar:
        json.dump({"bauvox_raw": 1, "data_file": "noise.raw", "dims": [64, 64, 64], "scalar_type": "float32",
                   "endianness": "little", "encoding": "raw", "name": "noise"}, sidecar)
    scenes = {}
    for n in (1, 9):
        scene = {"bauvox_scene": 1, "render": {"size": [32, 24]},
                 "volumes": [{"name": f"layer{i}", "file": "noise.json", "mode": "maximum", "visible": i == 0} for i in range(n)]}
        scenes[n] = os.path.join(tmp, f"scene{n}.json")
        with open(scenes[n], "w") as f:
            json.dump(scene, f)
    times = {(m, n): [] for m, _, _ in modes for n in scenes}
    for _ in range(rounds):
        for n, scene in scenes.items():
            for name, flags, env in modes:
                start = time.monotonic()
                out = subprocess.run([bauvox, "render", scene, "-o", os.path.join(tmp, "out.png"), "--reference"] + flags,
                                     capture_output=True, text=True, env={**os.environ, **env})
                times[(name, n)].append(time.monotonic() - start)
                if out.returncode != 0:
                    raise SystemExit(f"bauvox render {scene} {flags} failed: {out.stderr}")
    print(f"{'reads':<14} {'1 layer s':>10} {'9 layers s':>11} {'per read s':>11} {'over in-process s':>18}")
    base = None
    for name, _, _ in modes:
        t1 = statistics.median(times[(name, 1)])
        t9 = statistics.median(times[(name, 9)])
        slope = (t9 - t1) / 8
        if base is None:
            base = slope
        print(f"{name:<14} {t1:10.3f} {t9:11.3f} {slope:11.4f} {slope - base:18.4f}")

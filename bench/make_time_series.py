#!/usr/bin/env python3
"""Writes a synthetic time series for `bauvox bench --time-series` (docs/performance.md):
DIR/series.raw (STEPS steps of N^3 float32, a Gaussian blob moving across the box), its sidecar
series.raw.json (times 0, 1, ... s) and DIR/scene.json showing it as one maximum layer.
Pure Python (no numpy): the field is separable, so each z slice is an outer product of rows.

usage: make_time_series.py DIR [--size N] [--steps STEPS]
"""
import argparse
import array
import json
import math
import os


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--size", type=int, default=128)
    p.add_argument("--steps", type=int, default=20)
    a = p.parse_args()
    n, steps = a.size, a.steps
    os.makedirs(a.dir, exist_ok=True)
    spacing = 4.0 / (n - 1)
    with open(os.path.join(a.dir, "series.raw"), "wb") as out:
        for s in range(steps):
            cx = 0.8 + 2.4 * s / max(1, steps - 1)
            gx = [math.exp(-((i * spacing - cx) ** 2) / 0.3) for i in range(n)]
            gy = [math.exp(-((j * spacing - 2.0) ** 2) / 0.5) for j in range(n)]
            gz = [math.exp(-((k * spacing - 2.0) ** 2) / 0.4) for k in range(n)]
            for k in range(n):
                slab = array.array("f")
                for j in range(n):
                    w = gy[j] * gz[k]
                    slab.extend(w * x for x in gx)
                slab.tofile(out)
    sidecar = {"bauvox_raw": 1, "dims": [n, n, n], "scalar_type": "float32", "spacing": [spacing] * 3,
               "time_steps": steps, "times": [float(s) for s in range(steps)], "name": "blob", "unit": ""}
    with open(os.path.join(a.dir, "series.raw.json"), "w") as f:
        json.dump(sidecar, f)
    scene = {"bauvox_scene": 1, "name": "time series",
             "volumes": [{"name": "blob", "file": "series.raw", "mode": "maximum", "value_range": [0, 1]}],
             "camera": {"position": [7.5, -5.0, 5.5], "target": [2, 2, 2], "up": [0, 0, 1]},
             "render": {"size": [512, 512]}}
    with open(os.path.join(a.dir, "scene.json"), "w") as f:
        json.dump(scene, f, indent=2)


if __name__ == "__main__":
    main()

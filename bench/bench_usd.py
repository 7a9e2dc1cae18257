# SPDX-License-Identifier: Apache-2.0
"""USD export of a groom: the C++ usd plugin (.usda) and hairmesh.usd (.usda, .usdc) against
usd-core writing the same arrays from numpy directly (the peer), alternating in one process.

    build/python-venv/bin/python bench/bench_usd.py [--strands 100000] [--points 32] [--runs 5]

Every writer writes the same prim: one BasisCurves with curveVertexCounts, points, widths
(per vertex), extent and the per-curve bundle primvar. Prints a Markdown table (median and
range of the runs, file size, ratio to the peer of the same encoding).
"""

import argparse
import os
import statistics
import tempfile
import time

import numpy as np

import hairmesh
import hairmesh.usd as hu
from pxr import Sdf, Usd, UsdGeom, Vt


def peer(path, strands):
    """usd-core from numpy, nothing else: the reference a hand-written exporter would be."""
    off = np.asarray(strands.offsets)
    pts = np.asarray(strands.points)
    w = np.asarray(strands.widths)
    stage = Usd.Stage.CreateNew(path)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    c = UsdGeom.BasisCurves.Define(stage, "/Groom/Hair/hair")
    c.CreateTypeAttr(UsdGeom.Tokens.linear)
    c.CreateCurveVertexCountsAttr(Vt.IntArray.FromNumpy(np.diff(off).astype(np.int32)))
    p = Vt.Vec3fArray.FromNumpy(pts)
    wv = Vt.FloatArray.FromNumpy(w)
    c.CreatePointsAttr(p)
    c.CreateWidthsAttr(wv)
    c.SetWidthsInterpolation(UsdGeom.Tokens.vertex)
    c.CreateExtentAttr(UsdGeom.Curves.ComputeExtent(p, wv))
    UsdGeom.PrimvarsAPI(c.GetPrim()).CreatePrimvar(
        "hairmesh:bundle", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.uniform).Set(
        Vt.IntArray.FromNumpy(np.asarray(strands.bundle_ids, np.int32)))
    stage.GetRootLayer().Save()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--strands", type=int, default=100_000)
    ap.add_argument("--points", type=int, default=32)
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    data = os.path.join(os.path.dirname(__file__), "..", "examples", "data", "short_cut.hmesh")
    mesh = hairmesh.HairMesh.load(data)
    strands = mesh.grow(count=a.strands, seed=1, points_per_strand=a.points)
    assert strands.point_count == a.strands * a.points
    folder = tempfile.mkdtemp(prefix="bench_usd_")
    writers = {
        "plugin .usda (C++)": (".usda", lambda p: strands.export(p, "usd", options={"cage": "0"})),
        "peer .usda (usd-core)": (".usda", lambda p: peer(p, strands)),
        "hairmesh.usd .usda": (".usda", lambda p: hu.write_groom(p, strands, cage=False)),
        "peer .usdc (usd-core)": (".usdc", lambda p: peer(p, strands)),
        "hairmesh.usd .usdc": (".usdc", lambda p: hu.write_groom(p, strands, cage=False)),
    }
    times = {k: [] for k in writers}
    sizes = {}
    for r in range(a.runs):
        for name, (ext, write) in writers.items():
            path = os.path.join(folder, f"{r}_{len(times[name])}{ext}")
            t0 = time.perf_counter()
            write(path)
            times[name].append(time.perf_counter() - t0)
            sizes[name] = os.path.getsize(path)
            os.remove(path)
    print(f"{a.strands} strands x {a.points} points, {a.runs} runs each, alternating; "
          f"usd-core {'.'.join(map(str, Usd.GetVersion()))}")
    print()
    print("| writer | median s | range s | MB | ratio to peer (median) |")
    print("|---|---|---|---|---|")
    for name in writers:
        ext = writers[name][0]
        peer_name = f"peer {ext} (usd-core)"
        med = statistics.median(times[name])
        ratio = med / statistics.median(times[peer_name])
        print(f"| {name} | {med:.3f} | {min(times[name]):.3f} - {max(times[name]):.3f} | "
              f"{sizes[name] / 1e6:.1f} | {ratio:.2f}x |")
    # Per-run ratios of the plugin to the peer (.usda), to say in how many runs it holds.
    print()
    for ours, ref in (("plugin .usda (C++)", "peer .usda (usd-core)"),
                      ("hairmesh.usd .usda", "peer .usda (usd-core)"),
                      ("hairmesh.usd .usdc", "peer .usdc (usd-core)")):
        per_run = [p / q for p, q in zip(times[ours], times[ref])]
        print(f"{ours} / peer per run: " + ", ".join(f"{x:.2f}" for x in per_run))


if __name__ == "__main__":
    main()

# SPDX-License-Identifier: Apache-2.0
"""hairmesh.batch throughput: frames per second of a shot with a 100k-strand groom, serial in
this process and on LocalClusters of 1 and 2 worker processes (one library thread each).

    build/python-venv/bin/python bench/bench_batch.py [--strands 100000] [--frames 8] [--runs 2]

Cluster start-up is excluded (the cluster is made once per worker count, warmed by one frame).
"""

import argparse
import json
import os
import statistics
import tempfile
import time

import hairmesh.batch as hb


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--strands", type=int, default=100_000)
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--runs", type=int, default=2)
    a = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "data")
    folder = tempfile.mkdtemp(prefix="bench_batch_")

    def shot(tag):
        s = {"mesh": os.path.join(data, "short_cut.hmesh"),
             "frames": {"start": 1, "count": a.frames},
             "deformation": {"type": "wave", "amplitude": 0.3, "wavelength": 8, "period": 24},
             "roots": "frame",
             "grow": {"count": a.strands, "seed": 1, "points_per_strand": 8},
             "style": {"seed": 2, "operations": [{"type": "frizz", "amplitude": 0.05}]},
             "exporter": {"plugin": "hair"},
             "outputs": os.path.join(folder, tag, "f_%04d.hair")}
        path = os.path.join(folder, tag + ".json")
        with open(path, "w") as f:
            json.dump(s, f)
        return hb.load_shot(path)

    rates = {}
    t0 = time.perf_counter()
    hb.run_shot(shot("warm"))
    rates["serial (this process)"] = []
    for r in range(a.runs):
        t0 = time.perf_counter()
        hb.run_shot(shot(f"serial{r}"))
        rates["serial (this process)"].append(a.frames / (time.perf_counter() - t0))
    for workers in (1, 2):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0")
        client = Client(cluster)
        warm = shot("warm%d" % workers)
        warm["frames"] = warm["frames"][:workers]
        hb.run_shot(warm, client=client)
        key = f"LocalCluster, {workers} worker{'s' if workers > 1 else ''}"
        rates[key] = []
        for r in range(a.runs):
            t0 = time.perf_counter()
            hb.run_shot(shot(f"w{workers}_{r}"), client=client)
            rates[key].append(a.frames / (time.perf_counter() - t0))
        client.close()
        cluster.close()
    print(f"{a.strands} strands x 8 points a frame, {a.frames} frames a run, {a.runs} runs")
    print()
    print("| runner | frames/s (median) | runs |")
    print("|---|---|---|")
    for k, v in rates.items():
        print(f"| {k} | {statistics.median(v):.2f} | {', '.join(f'{x:.2f}' for x in v)} |")
    one = statistics.median(rates["LocalCluster, 1 worker"])
    two = statistics.median(rates["LocalCluster, 2 workers"])
    print()
    print(f"scaling 1 -> 2 workers: {two / one:.2f}x")


if __name__ == "__main__":
    main()

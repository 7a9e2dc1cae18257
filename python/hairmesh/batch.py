# SPDX-License-Identifier: Apache-2.0
"""Per-frame hair pipelines over a shot, serially or on a Dask cluster (docs/exchange.md).

A shot file (JSON) names a hair mesh, how its vertices move per frame, how strands are grown
and styled, the exporter and the output paths. Every frame is independent and computed from
the shot alone (same seed every frame, the library is deterministic for any thread count), so
a frame gives the same bytes wherever it runs and however often it is retried:

    python -m hairmesh.batch shot.json --scheduler local        # a LocalCluster on this machine
    python -m hairmesh.batch shot.json --scheduler tcp://farm:8786
    python -m hairmesh.batch shot.json                           # serial, in this process

Shot format (version 1); relative paths are relative to the shot file:

    {
      "version": 1,
      "mesh": "cut.hmesh",                       # the rest pose (.hmesh, or a layered .obj)
      "frames": {"start": 1, "count": 24},       # or "frames": [1, 2, 5]
      "positions": "pose/frame_%04d.npy",        # optional: per frame (V, 3) float64 vertex
                                                 #   positions; or instead
      "deformation": {"type": "wave", "amplitude": 0.2, "wavelength": 10.0,
                      "period": 24, "axis": [1, 0, 0]},  # optional analytic motion
      "roots": "rest",                           # "rest": grow on the rest pose, re-trace the
                                                 #   strands through each frame's pose (roots
                                                 #   stay put); "frame": grow on each pose
      "grow": {"count": 10000, "seed": 1, "points_per_strand": 8},   # HairMesh.grow keywords
      "style": "wavy.json" | {...} | null,       # a style file, an inline style, or none
      "exporter": {"plugin": "hair", "options": {}},   # plugin id (null: by extension)
      "outputs": "out/frame_%04d.hair",          # %d-style pattern of the frame number
      "threads": 1                               # library threads per frame (default 1)
    }

The wave moves vertex v at frame f by amplitude * sin(2 pi (f / period + d_v / wavelength))
along axis, where d_v is the rest position's distance from the mesh's first root vertex along
the axis: a travelling wave, identical for the same frame number everywhere.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
import uuid
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from . import HairMesh, Style, set_max_threads

__all__ = ["Shot", "load_shot", "run_shot", "render_frame", "main"]

_KEYS = {"version", "mesh", "frames", "positions", "deformation", "roots", "grow", "style",
         "exporter", "outputs", "threads"}
_GROW_KEYS = {"count", "density", "seed", "samples_per_segment", "points_per_strand", "spline",
              "root_width", "tip_width", "poisson", "poisson_radius"}


class Shot(dict):
    """A validated shot: the JSON's fields with paths made absolute."""


def _path(base: str, p: str) -> str:
    return p if os.path.isabs(p) else os.path.normpath(os.path.join(base, p))


def load_shot(source) -> Shot:
    """Read and validate a shot file (or a dict, paths relative to the current folder)."""
    if isinstance(source, dict):
        data, base, name = dict(source), os.getcwd(), "<shot>"
    else:
        name = os.fspath(source)
        with open(name, encoding="utf-8") as f:
            try:
                data = json.load(f)
            except json.JSONDecodeError as e:
                raise ValueError(f"{name}:{e.lineno}: {e.msg}") from None
        base = os.path.dirname(os.path.abspath(name))

    def bad(what: str):
        raise ValueError(f"{name}: {what}")

    if not isinstance(data, dict):
        bad("a shot is a JSON object")
    unknown = set(data) - _KEYS
    if unknown:
        bad(f"unknown key(s) {sorted(unknown)} (known: {sorted(_KEYS)})")
    if data.get("version", 1) != 1:
        bad(f"version {data.get('version')} is not supported (1 is)")
    for key in ("mesh", "frames", "grow", "exporter", "outputs"):
        if key not in data:
            bad(f"'{key}' is missing")
    shot = Shot(data)
    shot["name"] = name
    shot["mesh"] = _path(base, str(data["mesh"]))
    frames = data["frames"]
    if isinstance(frames, dict):
        start, count = frames.get("start", 1), frames.get("count")
        if not (isinstance(start, int) and isinstance(count, int) and count >= 1):
            bad("frames needs an integer start and a positive integer count")
        shot["frames"] = list(range(start, start + count))
    elif isinstance(frames, list) and frames and all(isinstance(f, int) for f in frames):
        if len(set(frames)) != len(frames):
            bad("frames are repeated")
        shot["frames"] = list(frames)
    else:
        bad("frames must be {start, count} or a non-empty list of integers")
    if "positions" in data and "deformation" in data:
        bad("give either positions or deformation, not both")
    if "positions" in data:
        shot["positions"] = _path(base, str(data["positions"]))
        _frame_path(shot["positions"], shot["frames"][0], name)
    if "deformation" in data:
        d = data["deformation"]
        if not isinstance(d, dict) or d.get("type") != "wave":
            bad("deformation must be {\"type\": \"wave\", ...}")
        extra = set(d) - {"type", "amplitude", "wavelength", "period", "axis"}
        if extra:
            bad(f"unknown deformation key(s) {sorted(extra)}")
        axis = np.asarray(d.get("axis", [1, 0, 0]), float)
        for key, lo in (("amplitude", 0.0), ("wavelength", 1e-12), ("period", 1e-12)):
            v = d.get(key, {"amplitude": 0.1, "wavelength": 10.0, "period": 24.0}[key])
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v < lo:
                bad(f"deformation {key} must be a number >= {lo}")
        if axis.shape != (3,) or not np.isfinite(axis).all() or np.linalg.norm(axis) == 0:
            bad("deformation axis must be three finite numbers, not all zero")
    if data.get("roots", "rest") not in ("rest", "frame"):
        bad("roots must be 'rest' or 'frame'")
    grow = data["grow"]
    if not isinstance(grow, dict) or set(grow) - _GROW_KEYS:
        bad(f"grow must be an object with keys among {sorted(_GROW_KEYS)}")
    style = data.get("style")
    if isinstance(style, str):
        shot["style"] = _path(base, style)
    elif style is not None and not isinstance(style, dict):
        bad("style must be a file name, an object or null")
    ex = data["exporter"]
    if not isinstance(ex, dict) or set(ex) - {"plugin", "options"}:
        bad("exporter must be {\"plugin\": ID or null, \"options\": {...}}")
    if not isinstance(ex.get("options", {}), dict):
        bad("exporter options must be an object")
    shot["outputs"] = _path(base, str(data["outputs"]))
    outs = {_frame_path(shot["outputs"], f, name) for f in shot["frames"]}
    if len(outs) != len(shot["frames"]):
        bad("outputs must name each frame differently (a %d pattern)")
    threads = data.get("threads", 1)
    if not isinstance(threads, int) or threads < 0:
        bad("threads must be a non-negative integer (0: all cores)")
    return shot


def _frame_path(pattern: str, frame: int, name: str) -> str:
    try:
        return pattern % frame
    except (TypeError, ValueError):
        if "%" not in pattern:
            return pattern
        raise ValueError(f"{name}: '{pattern}' is not a %d pattern") from None


def _wave(rest: np.ndarray, frame: int, d: Dict[str, Any]) -> np.ndarray:
    axis = np.asarray(d.get("axis", [1, 0, 0]), float)
    axis = axis / np.linalg.norm(axis)
    amplitude = float(d.get("amplitude", 0.1))
    wavelength = float(d.get("wavelength", 10.0))
    period = float(d.get("period", 24.0))
    along = (rest - rest[0]) @ axis
    phase = 2 * np.pi * (frame / period + along / wavelength)
    return rest + amplitude * np.sin(phase)[:, None] * axis[None, :]


def _maybe_fault(frame: int) -> None:
    spec = os.environ.get("HAIRMESH_BATCH_FAULT")
    if not spec:
        return
    f, _, marker = spec.partition(":")
    if int(f) == frame and marker and not os.path.exists(marker):
        with open(marker, "w") as m:
            m.write(str(os.getpid()))
        os._exit(137)  # as if the worker were killed: no cleanup, no reply


def render_frame(shot: Shot, frame: int) -> Dict[str, Any]:
    """One frame: pose the mesh, grow and style the strands, export. Returns the output path,
    its size and the seconds taken. Deterministic: the same bytes for the same shot and frame."""
    _maybe_fault(frame)
    t0 = time.perf_counter()
    set_max_threads(int(shot.get("threads", 1)))
    path = shot["mesh"]
    mesh = HairMesh.from_obj(path, layers=True) if path.lower().endswith(".obj") \
        else HairMesh.load(path)
    rest = mesh.copy()
    if "positions" in shot:
        pos = np.load(_frame_path(shot["positions"], frame, shot["name"]))
        if pos.shape != (mesh.vertex_count, 3):
            raise ValueError(f"frame {frame}: positions have shape {pos.shape}, the mesh "
                             f"{(mesh.vertex_count, 3)}")
        mesh.positions = pos
    elif "deformation" in shot:
        mesh.positions = _wave(np.array(mesh.positions), frame, shot["deformation"])
    style = shot.get("style")
    if isinstance(style, str):
        style = Style.load(style)
    elif isinstance(style, dict):
        style = Style(style)
    if shot.get("roots", "rest") == "rest":
        # Roots sampled once on the rest pose, re-traced through this frame's (the same roots
        # every frame), then styled in this pose.
        strands = rest.grow(**shot["grow"])
        strands.resynthesize(mesh, in_place=True)  # the per-frame mode (docs/strands.md)
        if style is not None:
            strands.apply_style(mesh, style)
    else:
        strands = mesh.grow(style=style, **shot["grow"])
    out = _frame_path(shot["outputs"], frame, shot["name"])
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    ex = shot["exporter"]
    options = {str(k): str(v) for k, v in (ex.get("options") or {}).items()}
    strands.export(out, ex.get("plugin"), mesh=mesh, options=options or None)
    return {"frame": frame, "output": out, "bytes": os.path.getsize(out),
            "seconds": time.perf_counter() - t0}


def run_shot(shot, scheduler: Optional[str] = None, *, workers: int = 2,
             retries: int = 3, client=None) -> List[Dict[str, Any]]:
    """Every frame of the shot: serially in this process (scheduler None), on a new
    LocalCluster of `workers` processes ('local'), on the scheduler at an address, or on an
    existing dask.distributed Client. A task whose worker dies is rescheduled by Dask (up to
    its allowed failures); `retries` more attempts cover exceptions. Results in frame order."""
    shot = shot if isinstance(shot, Shot) else load_shot(shot)
    frames = shot["frames"]
    if scheduler is None and client is None:
        return [render_frame(shot, f) for f in frames]
    from dask.distributed import Client, LocalCluster

    own = []
    try:
        if client is None:
            if scheduler == "local":
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=":0")
                own.append(cluster)
                client = Client(cluster)
            else:
                client = Client(scheduler)
            own.insert(0, client)
        # Keys unique to this run: a scheduler still holding an earlier run's key would hand
        # back that result instead of computing this one.
        run = uuid.uuid4().hex[:12]
        futures = client.map(render_frame, [shot] * len(frames), frames, pure=False,
                             retries=retries, key=[f"hairmesh-frame-{f}-{run}" for f in frames])
        return client.gather(futures)
    finally:
        for o in own:
            o.close()


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m hairmesh.batch",
                                description="Run a shot's frames (docs/exchange.md).")
    p.add_argument("shot", help="the shot file (JSON)")
    p.add_argument("--scheduler", default=None,
                   help="'local' (a LocalCluster), a scheduler address, or omit for serial")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    a = p.parse_args(argv)
    try:
        shot = load_shot(a.shot)
    except (OSError, ValueError) as e:
        print(f"hairmesh.batch: {e}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    results = run_shot(shot, a.scheduler, workers=a.workers)
    dt = time.perf_counter() - t0
    for r in results:
        print(f"frame {r['frame']}: {r['output']} ({r['bytes']} bytes, {r['seconds']:.2f} s)")
    print(f"{len(results)} frames in {dt:.2f} s ({len(results) / dt:.2f} frames/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

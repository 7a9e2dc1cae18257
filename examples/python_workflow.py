#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""A whole hair-mesh workflow from Python, as a technical director would script it.

    pip install ./python                  # once, from the repository root (see docs/python.md)
    python3 examples/python_workflow.py   # writes into ./hairmesh-out (or the folder given)

Steps: read the scalp from examples/data/head.obj, extrude five layers, let the outer
(external) vertices fall a little under "gravity" by writing straight into the mesh's memory,
place the internal vertices with the solver, grow 10,000 strands, optionally curl them, and
export Cem Yuksel's .hair and a POV-Ray scene. Units are those of the OBJ (centimetres, y up).
"""

import sys
import time
from pathlib import Path

import numpy as np

import hairmesh

HERE = Path(__file__).resolve().parent
SCALP = HERE / "data" / "head.obj"


def main(out: Path) -> int:
    out.mkdir(parents=True, exist_ok=True)
    print(f"hairmesh {hairmesh.version}, modules: {', '.join(hairmesh.features) or 'core only'}")

    # 1. The scalp: the faces of the OBJ's 'scalp' group become the root layer.
    mesh = hairmesh.HairMesh.from_obj(SCALP, group="scalp")
    print("scalp:", mesh)

    # 2. Five layers, each 1 cm along the vertex normals.
    for _ in range(5):
        mesh.extrude_all(distance=1.0)
    problems = mesh.validate()
    assert not problems, problems
    print("extruded:", mesh)

    # 3. Artists move external vertices; here they sag with the layer (a quick "gravity").
    #    `positions` is a numpy view on the mesh's own memory: no copy, writes go through.
    positions = mesh.positions
    layer = mesh.vertex_layer
    external = mesh.external_mask & (layer > 0)
    positions[external, 1] -= 0.4 * layer[external] ** 1.5
    print(f"moved {external.sum()} external vertices through the view")

    # 4. Internal vertices follow (paper section 3.3), when this build has the solver.
    if "solve" in hairmesh.features:
        result = mesh.solve()
        print(f"solve: {result.state}, {result.free_vertices} internal vertices placed")
    else:
        print("solve: this build has no solver module; internal vertices stay where extrude put them")
    mesh.save(out / "groom.hmesh")

    # 5. Strands: 10,000 of them, deterministic for the seed; progress can cancel (return False).
    def progress(fraction: float) -> bool:
        print(f"\r  growing {fraction:4.0%}", end="", flush=True)
        return True

    start = time.perf_counter()
    style = None
    if "style" in hairmesh.features:
        style = hairmesh.Style({"seed": 1, "operations": [
            {"type": "clump", "tightness": 0.3, "clumps": 4},
            {"type": "curl", "radius": 0.15, "frequency": 0.8, "variation": 0.2},
        ]})
    strands = mesh.grow(count=10_000, seed=1, samples_per_segment=4, style=style, progress=progress)
    print(f"\rgrew {strands} in {time.perf_counter() - start:.2f} s" + (" (styled)" if style else ""))
    points = strands.points  # (P, 3) float32 view, no copy
    tips = points[strands.offsets[1:] - 1]
    print(f"lowest tip at y = {tips[:, 1].min():.2f} cm, highest root at y = "
          f"{points[strands.offsets[:-1], 1].max():.2f} cm")

    # 6. Export: .hair always; .pov through the exporter registry when the plugin is installed.
    strands.export(out / "groom.hair")
    back = hairmesh.Strands.load(out / "groom.hair")
    assert np.array_equal(back.points, strands.points)
    print("wrote", out / "groom.hair", "(read back: identical)")
    exporters = hairmesh.plugins() if "plugin" in hairmesh.features else []
    if any(".pov" in p["extensions"] for p in exporters):
        strands.export(out / "groom.pov", mesh=mesh, options={"max-strands": 3000})
        print("wrote", out / "groom.pov", f"(render: cd {out} && povray +Igroom.pov +W640 +H480)")
    else:
        print("no .pov exporter installed; skipped the POV-Ray scene")
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("hairmesh-out")))

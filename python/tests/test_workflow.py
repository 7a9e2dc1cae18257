# SPDX-License-Identifier: Apache-2.0
"""The whole scripted workflow: scalp OBJ -> extrude five layers -> move external vertices
through the zero-copy positions -> solve -> grow 10,000 strands -> export .hair and .pov ->
read the .hair back. Each step is checked against an independent reference computed here."""

import shutil
import struct
import subprocess

import numpy as np
import pytest

import hairmesh

from conftest import DATA


def direction_energy_gradient(mesh):
    """Gradient of the paper's section 3.3 energy, computed from the bundles' faces alone:
    sum over bundles, layers and corners of ||(V_i^{k+1} - V_i^k) - (V_{i+1}^{k+1} - V_{i+1}^k)||^2."""
    pos = np.array(mesh.positions)
    grad = np.zeros_like(pos)
    for bundle in mesh.bundles:
        f = bundle.faces
        for k in range(bundle.tip):
            lo, hi = f[k], f[k + 1]
            lo2, hi2 = np.roll(lo, -1), np.roll(hi, -1)
            e = (pos[hi] - pos[lo]) - (pos[hi2] - pos[lo2])
            np.add.at(grad, hi, 2 * e)
            np.add.at(grad, lo, -2 * e)
            np.add.at(grad, hi2, -2 * e)
            np.add.at(grad, lo2, 2 * e)
    return grad


def read_hair_file(path):
    """An independent .hair reader (shared/notes/formats.md): header, segments, points, thickness."""
    data = path.read_bytes()
    assert data[:4] == b"HAIR"
    count, points, flags, dseg = struct.unpack_from("<IIII", data, 4)
    at = 128
    if flags & 1:
        segments = np.frombuffer(data, "<u2", count, at).astype(np.int64)
        at += 2 * count
    else:
        segments = np.full(count, dseg, np.int64)
    assert flags & 2
    pts = np.frombuffer(data, "<f4", 3 * points, at).reshape(points, 3)
    at += 12 * points
    thickness = np.frombuffer(data, "<f4", points, at) if flags & 4 else None
    at += 4 * points if flags & 4 else 0
    assert at == len(data)
    offsets = np.concatenate([[0], np.cumsum(segments + 1)])
    return offsets, pts, thickness


def test_scripted_workflow(tmp_path):
    # 1. Scalp from the OBJ's 'scalp' group.
    mesh = hairmesh.HairMesh.from_obj(DATA / "head.obj", group="scalp")
    roots = mesh.vertex_count
    assert mesh.layer_count == 1 and mesh.validate() == []

    # 2. Five layers along the normals.
    for _ in range(5):
        mesh.extrude_all(distance=1.0)
    assert mesh.layer_count == 6 and mesh.vertex_count == 6 * roots
    assert mesh.validate() == []

    # 3. Move the external vertices through the view: the hair falls under "gravity".
    pos = mesh.positions
    layer = mesh.vertex_layer
    external = mesh.external_mask & (layer > 0)
    internal = ~mesh.external_mask
    assert external.any() and internal.any()
    drop = 0.4 * layer.astype(float) ** 1.5
    pos[external, 1] -= drop[external]
    np.testing.assert_array_equal(mesh.positions[external, 1], pos[external, 1])

    # 4. Place the internal vertices.
    grad_before = direction_energy_gradient(mesh)
    before_internal = pos[internal].copy()
    result = mesh.solve(tolerance=1e-10)
    assert result.success and result.state.relative_error <= 1e-10
    assert result.free_vertices == int(internal.sum())
    assert pos.base.attached  # the view shows the solved positions
    assert not np.array_equal(pos[internal], before_internal)
    # Optimality, from the energy's own formula: the gradient at the free vertices vanishes.
    grad_after = direction_energy_gradient(mesh)
    assert np.abs(grad_after[internal]).max() <= 1e-6 * np.abs(grad_before[internal]).max()
    # And against a direct dense solve of the system the library reports.
    system = mesh.internal_system()
    n = len(system["free_vertices"])
    dense = np.zeros((n, n))
    rows = np.repeat(np.arange(n), np.diff(system["row_offsets"]))
    dense[rows, system["columns"]] = system["values"]
    direct = np.linalg.solve(dense, system["rhs"]) + np.array(system["origin"])
    diagonal = np.linalg.norm(pos.max(axis=0) - pos.min(axis=0))
    assert np.abs(pos[system["free_vertices"]] - direct).max() <= 1e-6 * diagonal
    assert mesh.validate() == []

    # 5. Grow 10,000 strands.
    strands = mesh.grow(count=10_000, seed=7, samples_per_segment=4)
    assert strands.strand_count == 10_000 and strands.has_embedding
    assert strands.point_count == 10_000 * (5 * 4 + 1)
    # Every strand passes through its layer points sum_i w_i V_i^k of the moved mesh.
    bundles = mesh.bundles
    wo, w = strands.weight_offsets, strands.weights
    for i in range(0, 10_000, 97):
        b = bundles[strands.bundle_ids[i]]
        weights = w[wo[i]:wo[i + 1]]
        layer_points = np.einsum("j,kjc->kc", weights, pos[b.faces])
        samples = strands.strand(i)[:: 4]
        np.testing.assert_allclose(samples, layer_points, rtol=0, atol=1e-4 * diagonal)

    # 6. Export .hair and .pov.
    hair = tmp_path / "groom.hair"
    strands.export(hair)
    back = hairmesh.Strands.load(hair)
    assert back.strand_count == strands.strand_count and not back.has_embedding
    np.testing.assert_array_equal(back.offsets, strands.offsets)
    np.testing.assert_array_equal(back.points, strands.points)
    np.testing.assert_array_equal(back.widths, strands.widths)
    offsets, points, thickness = read_hair_file(hair)
    np.testing.assert_array_equal(offsets, strands.offsets)
    np.testing.assert_array_equal(points, strands.points)
    np.testing.assert_array_equal(thickness, strands.widths)

    if not any(".pov" in p["extensions"] for p in hairmesh.plugins()):
        pytest.skip("the POV-Ray plugin was not found: " + "; ".join(hairmesh.plugin_rejections()))
    pov = tmp_path / "groom.pov"
    strands.export(pov, mesh=mesh, options={"max-strands": 500, "aspect": 4 / 3})
    text = pov.read_text()
    assert "#version 3.7;" in text and "500 of 10000 strands" in text
    if shutil.which("povray"):
        # A tiny render with the real POV-Ray: the scene parses and is not blank.
        image = tmp_path / "groom.ppm"
        run = subprocess.run(
            ["povray", f"+I{pov.name}", f"+O{image.name}", "+FP", "+W64", "+H48", "-D", "+WT2", "-V"],
            cwd=tmp_path, capture_output=True, text=True, timeout=120)
        assert run.returncode == 0, run.stderr[-2000:]
        raw = image.read_bytes()
        assert raw[:2] == b"P6"
        size = 64 * 48 * 3  # 8-bit binary PPM: the pixels are the last bytes after the header
        pixels = np.frombuffer(raw[-size:], np.uint8).reshape(48, 64, 3)
        assert pixels.std() > 1.0  # hair and background differ

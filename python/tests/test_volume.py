# SPDX-License-Identifier: Apache-2.0
"""hairmesh.Volume and hairmesh.SignedDistance: numpy values, files, shadows, distances."""

import math

import numpy as np
import pytest

import hairmesh


def column():
    m = hairmesh.HairMesh.from_polygons([[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]], [4], [0, 1, 2, 3])
    m.extrude_all(distance=1.0)
    m.extrude_all(distance=1.0)
    return m


def test_density_values_conserve_the_hair_volume(tmp_path):
    strands = hairmesh.Strands.from_arrays(
        np.array([[0.1, 0.2, 0.3], [0.9, 0.5, 0.4], [1.2, 1.1, 0.2]], dtype=np.float32),
        np.array([0, 3]), np.full(3, 0.02, dtype=np.float32))
    v = hairmesh.Volume.from_strands(strands, voxel_size=0.05)
    vals = v.values()
    assert vals.dtype == np.float32 and vals.ndim == 3
    p = strands.points.astype(np.float64)
    length = np.linalg.norm(p[1] - p[0]) + np.linalg.norm(p[2] - p[1])
    want = math.pi * 0.01 ** 2 * length
    assert abs(vals.sum() * 0.05 ** 3 - want) <= 0.005 * want
    assert v.name == "density" and v.background == 0.0
    path = tmp_path / "d.vdb"
    v.write(str(path))
    back = hairmesh.Volume.read(str(path))
    assert np.array_equal(back.values(), vals)
    s = v.sample(np.array([[0.5, 0.35, 0.35], [9.0, 9.0, 9.0]]))
    assert s[0] > 0 and s[1] == 0


def test_mesh_density_and_shadow():
    m = column()
    v = hairmesh.Volume.from_mesh(m, count=500, voxel_size=0.1)
    grown = hairmesh.Volume.from_strands(m.grow(count=500), voxel_size=0.1)
    assert abs(v.sum() - grown.sum()) <= 0.03 * grown.sum()
    t = grown.transmittance(direction=(0, -1, 0), extinction_scale=20.0)
    tv = t.values()
    assert t.name == "transmittance" and tv.min() < 1.0 and tv.max() <= 1.0
    with pytest.raises(ValueError):
        grown.transmittance()
    with pytest.raises(hairmesh.InvalidArgumentError):
        hairmesh.Volume.from_strands(m.grow(count=10), voxel_size=float("nan"))


def test_signed_distance_of_a_cube():
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float)
    quads = [0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 2, 3, 7, 6, 1, 2, 6, 5, 0, 4, 7, 3]
    sdf = hairmesh.SignedDistance.from_mesh(pos, [4] * 6, quads, voxel_size=0.05)
    d = sdf.distance(np.array([[0.5, 0.5, 0.5], [1.05, 0.5, 0.5]]))
    assert d[0] == pytest.approx(-0.5, abs=0.03) and d[1] == pytest.approx(0.05, abs=0.02)
    cp = sdf.closest_point(np.array([[1.05, 0.5, 0.5]]))
    assert cp[0, 0] == pytest.approx(1.0, abs=0.02)
    verts, sizes, idx = sdf.to_mesh()
    assert verts.shape[1] == 3 and len(sizes) > 0 and idx.max() < len(verts)

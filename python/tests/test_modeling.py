# SPDX-License-Identifier: Apache-2.0
"""The modeler's tools through Python (docs/modeling.md): selections against numpy filters,
soft weights against the falloff formula, a mirrored move checked for symmetry, keep-out from a
Python signed distance, a path extrusion against the curve, and the scalp checks."""

import numpy as np
import pytest

import hairmesh


def grid(nx=4, ny=3, layers=3):
    """An nx x ny grid of unit quads on z = 0, extruded `layers` times by +1 in z."""
    pos = np.array([(i, j, 0.0) for j in range(ny + 1) for i in range(nx + 1)], dtype=float)
    faces = []
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            faces += [a, a + 1, a + nx + 2, a + nx + 1]
    mesh = hairmesh.HairMesh.from_polygons(pos, [4] * (nx * ny), faces)
    for _ in range(layers):
        mesh.extrude_all(translation=(0.0, 0.0, 1.0))
    return mesh


def test_selections_match_numpy_filters():
    mesh = grid()
    p = mesh.positions.copy()
    centre, r = np.array([2.0, 1.0, 2.5]), 1.2
    want = np.flatnonzero(np.linalg.norm(p - centre, axis=1) <= r)
    np.testing.assert_array_equal(mesh.select_vertices(sphere=(centre, r)), want)
    lo, hi = np.array([0.5, -1, 1]), np.array([3, 1.5, 2])
    inbox = np.all((p >= lo) & (p <= hi), axis=1)
    np.testing.assert_array_equal(mesh.select_vertices(box=(lo, hi), layers=[1, 2]),
                                  np.flatnonzero(inbox & np.isin(mesh.vertex_layer, [1, 2])))
    internal = mesh.select_vertices(classes="internal")
    assert len(internal) == 2 * 3 * 2
    assert np.all(~mesh.external_mask[internal])
    tips = mesh.select_faces(classes="tip")
    np.testing.assert_array_equal(tips, np.sort(mesh.tip_faces()))
    grown = mesh.grow_vertex_selection([0], 1)
    assert len(grown) == 4
    assert list(mesh.grow_vertex_selection(grown, -1)) == [0]
    with pytest.raises(hairmesh.InvalidArgumentError):
        mesh.select_faces(classes="internal")


def test_soft_weights_follow_the_formula():
    mesh = grid()
    top = mesh.select_vertices(layers=[3], sphere=((1.0, 1.0, 3.0), 0.1))
    assert len(top) == 1
    w = mesh.soft_weights(top, 2.0, "smooth")
    d = np.linalg.norm(mesh.positions - mesh.positions[top[0]], axis=1)
    x = np.minimum(d / 2.0, 1.0)
    want = (1 - x * x) ** 2
    want[mesh.vertex_layer == 0] = 0.0  # the falloff leaves the scalp alone
    np.testing.assert_allclose(w, want, atol=1e-14)
    assert hairmesh.falloff_weight("blender", 0.5, 1.0) == pytest.approx(0.5)
    # Along the edges of the unit grid the distance is the Manhattan distance.
    wc = mesh.soft_weights(top, 2.0, "linear", connected=True)
    manhattan = np.abs(mesh.positions - mesh.positions[top[0]]).sum(axis=1)
    want = np.maximum(0.0, 1 - manhattan / 2.0)
    want[(mesh.vertex_layer == 0) & (manhattan > 0)] = 0.0
    np.testing.assert_allclose(wc, want, atol=1e-14)


def test_mirrored_move_is_symmetric_and_views_follow():
    mesh = grid()
    view = mesh.positions
    sel = mesh.select_vertices(layers=[3], sphere=((0.0, 1.0, 3.0), 0.1))
    image = mesh.mirror_vertices((2.0, 0, 0), (1.0, 0, 0))
    assert np.all(image >= 0)
    r = mesh.move_vertices(sel, (-0.3, 0.2, 0.4), radius=1.5, mirror=((2.0, 0, 0), (1.0, 0, 0)))
    assert len(r["moved"]) > 4
    p = mesh.positions
    reflected = p[image] * np.array([-1, 1, 1]) + np.array([4.0, 0, 0])
    external = mesh.external_mask
    np.testing.assert_allclose(p[external], reflected[external], atol=1e-12, rtol=0)
    np.testing.assert_allclose(p[~external], reflected[~external], atol=1e-6, rtol=0)
    np.testing.assert_array_equal(view, p)  # the view saw the edit
    # A plane the mesh is not symmetric about: refused, nothing changed.
    before = p.copy()
    with pytest.raises(hairmesh.InvalidOperationError):
        mesh.move_vertices(sel, (1, 0, 0), mirror=((1.3, 0, 0), (1, 0, 0)))
    np.testing.assert_array_equal(mesh.positions, before)


def test_keep_out_with_a_python_signed_distance():
    mesh = grid(6, 6, 4)
    c, r = np.array([3.0, 3.0, 1.6]), 1.5

    def sdf(x, y, z):
        return float(np.linalg.norm(np.array([x, y, z]) - c) - r)

    pushed = mesh.keep_out(sdf)
    assert len(pushed) > 0
    d = np.linalg.norm(mesh.positions - c, axis=1) - r
    assert np.all(d[mesh.vertex_layer > 0] >= -1e-6)
    assert mesh.validate() == []


def test_extrude_along_path_follows_the_curve():
    mesh = grid(2, 2, 0)
    n, R = 6, 3.0
    th = 0.5 * np.pi * np.arange(n + 1) / n
    path = np.stack([1 + R - R * np.cos(th), np.ones_like(th), R * np.sin(th)], axis=1)
    mesh.extrude_along_path(mesh.tip_faces(), path, smooth=False, relax=False)
    assert mesh.layer_count == n + 1
    p, layer = mesh.positions, mesh.vertex_layer
    for k in range(1, n + 1):
        np.testing.assert_allclose(p[layer == k].mean(axis=0), path[k], atol=1e-12)
    assert mesh.validate() == []
    # With keep-out the extrusion ends outside a sphere it runs through.
    sphere = grid(2, 2, 0)
    c = np.array([1.3, 1.0, 3.0])
    straight = np.array([[1, 1, 0], [1, 1, 2], [1, 1, 4], [1, 1, 6]], dtype=float)
    sphere.extrude_along_path(sphere.tip_faces(), straight, smooth=False,
                              keep_out=lambda x, y, z: float(np.linalg.norm((x, y, z) - c) - 1.2))
    d = np.linalg.norm(sphere.positions - c, axis=1) - 1.2
    assert np.all(d[sphere.vertex_layer > 0] >= -1e-6)


def test_orient_scalp_and_units():
    pos = np.array([(i - 2.0, j - 2.0, 2 - 0.05 * ((i - 2.0) ** 2 + (j - 2.0) ** 2))
                    for j in range(5) for i in range(5)])
    faces = []
    for j in range(4):
        for i in range(4):
            a = j * 5 + i
            quad = [a, a + 1, a + 6, a + 5]
            faces += quad[::-1] if (i, j) in [(1, 1), (3, 0)] else quad
    mesh = hairmesh.HairMesh.from_polygons(pos, [4] * 16, faces)
    report = mesh.orient_scalp()
    assert list(report["flipped_winding"]) == [3, 5]  # cells (3, 0) and (1, 1)
    assert report["warnings"]
    assert len(mesh.orient_scalp(fix=False)["flipped_winding"]) == 0
    mesh.units = "m"
    assert "cm?" not in mesh.scalp_size_warning()  # 5.7 m: nothing fits
    assert mesh.scalp_size_warning() != ""
    assert hairmesh.default_length("mm", 1.0) == pytest.approx(10.0)

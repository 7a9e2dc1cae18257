# SPDX-License-Identifier: Apache-2.0
"""Topology operations and subdivision through Python: results checked against the paper's
definitions computed here from the arrays before the edit; refusals change nothing."""

import numpy as np
import pytest

import hairmesh


def grid(n=3, layers=2):
    """An n x n grid of unit quads in the xz plane, extruded `layers` times along +y."""
    xs = np.arange(n + 1, dtype=float)
    pos = np.array([(x, 0.0, z) for z in xs for x in xs])
    faces = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            faces += [a, a + n + 1, a + n + 2, a + 1]
    mesh = hairmesh.HairMesh.from_polygons(pos, [4] * (n * n), faces)
    for _ in range(layers):
        mesh.extrude_all(translation=(0.0, 1.0, 0.0))
    return mesh


def assert_positions_follow_map(before, after, vertex_map):
    kept = vertex_map >= 0
    np.testing.assert_array_equal(after[vertex_map[kept]], before[kept])


def test_face_delete_removes_the_tip_prism():
    mesh = grid()
    before = mesh.positions.copy()
    tip = mesh.tip_faces()[4]
    bundle, layer = mesh.face(tip)
    r = mesh.face_delete([tip])
    assert mesh.validate() == []
    assert mesh.bundle_tip(bundle) == layer - 1
    assert_positions_follow_map(before, mesh.positions, r.vertex_map)
    assert r.face_map[tip] == -1 and r.topology_revision == mesh.topology_revision


def test_layer_insert_places_vertices_between_layers():
    mesh = grid(layers=2)
    old = mesh.to_arrays()
    faces = mesh.connected_layer_faces([mesh.face_id(0, 1)])
    assert len(faces) == 9  # the grid's layer-1 faces are all connected
    r = mesh.layer_insert([mesh.face_id(0, 1)], t=0.25)
    assert mesh.validate() == [] and mesh.layer_count == 4
    pos, parent = mesh.positions, mesh.vertex_parent
    # Each new vertex w sits at lerp(old parent of u, u, t) for the layer-1 vertex u above it.
    for w in r.new_vertices:
        children = np.flatnonzero(parent == w)
        assert len(children) == 1
        u_old = np.flatnonzero(r.vertex_map == children[0])[0]
        p_old = old["parents"][u_old]
        expected = old["positions"][p_old] + 0.25 * (old["positions"][u_old] - old["positions"][p_old])
        np.testing.assert_allclose(pos[w], expected, atol=1e-12)


def test_separate_then_weld_restores_the_sharing():
    mesh = grid(layers=2)
    count = mesh.vertex_count
    corners = [mesh.positions[mesh.face_corners(f)].copy() for f in range(mesh.face_count)]
    centre = 5  # an interior root vertex shared by four faces; its child on layer 1:
    child = int(np.flatnonzero(mesh.vertex_parent == centre)[0])
    grandchild = int(np.flatnonzero(mesh.vertex_parent == child)[0])
    before = mesh.positions.copy()
    r = mesh.vertex_separate(child)
    assert mesh.validate() == []
    # One copy per face on layer 1 and, propagated, on layer 2: 3 new vertices on each.
    assert len(r.new_vertices) == 6 and mesh.vertex_count == count + 6
    np.testing.assert_array_equal(mesh.positions[r.new_vertices], before[r.vertex_origin[r.new_vertices]])
    # Welding the top copies merges their ancestors below too (paper 3.2).
    top = [int(v) for v in np.flatnonzero(mesh.vertex_layer == 2)
           if mesh.positions[v].tolist() == before[grandchild].tolist()]
    assert len(top) == 4
    twin = mesh.copy()
    mesh.vertex_weld(top)
    assert mesh.validate() == [] and mesh.vertex_count == count
    twin.vertex_weld_sets([top])  # the same weld as one set of a batch
    assert twin == mesh
    for f in range(mesh.face_count):
        np.testing.assert_array_equal(mesh.positions[mesh.face_corners(f)], corners[f])


def test_edge_divide_puts_the_vertex_on_the_edge():
    mesh = grid(layers=1)
    a, b = 0, 1
    pa, pb = mesh.positions[a].copy(), mesh.positions[b].copy()
    r = mesh.edge_divide((a, b), t=0.3)
    assert mesh.validate() == []
    root_new = [v for v in r.new_vertices if mesh.vertex_layer[v] == 0]
    assert len(root_new) == 1
    np.testing.assert_allclose(mesh.positions[root_new[0]], pa + 0.3 * (pb - pa), atol=1e-12)


def test_face_divide_splits_a_bundle():
    mesh = grid(layers=1)
    bundles = mesh.bundle_count
    mesh.face_divide(mesh.face_id(0, 0), 0, 2)
    assert mesh.bundle_count == bundles + 1 and mesh.validate() == []
    assert mesh.bundle_arity(0) == 3 and mesh.bundle_arity(bundles) == 3


def test_refused_operations_change_nothing():
    mesh = grid(layers=2)
    view = mesh.positions
    digest, data = mesh.hash(), mesh.encode()
    refusals = [
        (lambda: mesh.layer_remove([0]), hairmesh.InvalidOperationError, "root layer"),
        (lambda: mesh.face_delete([0]), hairmesh.InvalidOperationError, "tip face"),
        (lambda: mesh.vertex_weld([0, 1]), hairmesh.InvalidOperationError, "different root"),
        (lambda: mesh.face_divide(0, 0, 1), hairmesh.InvalidOperationError, "neighbours"),
        (lambda: mesh.edge_divide((0, 10**6)), hairmesh.InvalidArgumentError, None),
        (lambda: mesh.vertex_separate(0), hairmesh.Error, None),
        (lambda: mesh.edge_separate([[0, 1, 2]]), ValueError, "pairs"),
    ]
    for call, kind, text in refusals:
        with pytest.raises(kind, match=text):
            call()
        assert mesh.hash() == digest
    assert mesh.encode() == data
    assert view.base.attached and view.flags.writeable


def test_remap_and_compose():
    mesh = grid(layers=2)
    first = mesh.face_delete([mesh.tip_faces()[0]])
    second = mesh.face_delete([mesh.tip_faces()[1]])
    both = hairmesh.compose_edits(first, second)
    np.testing.assert_array_equal(both.vertex_map[first.vertex_map < 0], -1)
    ids = hairmesh.remap_ids([0, 1, 2], first.vertex_map)
    np.testing.assert_array_equal(ids, first.vertex_map[[0, 1, 2]])


def test_catmull_clark_face_points_are_face_centroids():
    mesh = grid(n=3, layers=1)
    corners = [mesh.bundle_face(b, 0) for b in range(mesh.bundle_count)]
    centroids = np.array([mesh.positions[c].mean(axis=0) for c in corners])
    old_bundles = mesh.bundle_count
    view = mesh.positions
    r = mesh.subdivide(scheme="catmull-clark")
    assert mesh.validate() == []
    assert mesh.bundle_count == 4 * old_bundles
    assert not view.flags.writeable  # the topology changed: old views are detached
    np.testing.assert_array_equal(np.diff(r.bundle_offsets), 4)
    roots = mesh.positions[mesh.vertex_layer == 0]
    # Catmull-Clark's face point is the average of the face's corners.
    for c in centroids:
        assert np.min(np.linalg.norm(roots - c, axis=1)) < 1e-12


def test_subdivide_refusals():
    mesh = grid(layers=1)
    digest = mesh.hash()
    with pytest.raises(hairmesh.InvalidOperationError, match="triangles"):
        mesh.subdivide([0], scheme="loop")
    with pytest.raises(hairmesh.InvalidArgumentError, match="levels"):
        mesh.subdivide([0], levels=9)
    with pytest.raises(ValueError):
        mesh.subdivide([0], scheme="doo-sabin")
    assert mesh.hash() == digest


def test_units_and_groups_survive_edits_files_and_pickles(tmp_path, data_dir):
    head = hairmesh.HairMesh.from_obj(data_dir / "head.obj", units="cm")
    assert head.units == "cm"
    assert head.metres_per_unit == 0.01
    assert head.group_names == ["face", "scalp"]
    groups = head.bundle_groups
    assert groups.dtype == np.int32 and len(groups) == head.bundle_count
    np.testing.assert_array_equal(head.group_bundles("scalp"), np.flatnonzero(groups == 1))
    # Through an extrusion, a subdivision, a save and a pickle.
    head.extrude_all(distance=0.5)
    sub = head.copy()
    result = sub.subdivide(scheme="catmull-clark")
    offsets = result.bundle_offsets
    for b in range(head.bundle_count):
        assert (sub.bundle_groups[offsets[b]:offsets[b + 1]] == groups[b]).all()
    head.save(tmp_path / "head.hmesh")
    back = hairmesh.HairMesh.load(tmp_path / "head.hmesh")
    assert back.units == "cm" and back.group_names == head.group_names
    np.testing.assert_array_equal(back.bundle_groups, groups)
    import pickle
    again = pickle.loads(pickle.dumps(head))
    assert again.units == "cm"
    np.testing.assert_array_equal(again.bundle_groups, groups)
    # Setting, refusing (nothing changes), removing.
    m = grid(2, 1)
    m.units = "in"
    assert m.units == "in" and m.metres_per_unit == 0.0254
    with pytest.raises(ValueError, match="unknown units"):
        m.units = "parsec"
    assert m.units == "in"
    m.set_groups(["a", "b"], [0, 1, -1, 1])
    with pytest.raises(hairmesh.InvalidArgumentError, match="repeated"):
        m.set_groups(["a", "a"], [0, 0, 0, 0])
    np.testing.assert_array_equal(m.bundle_groups, [0, 1, -1, 1])
    m.set_groups([], [])
    assert m.group_names == [] and len(m.bundle_groups) == 0


def test_positions_revision_follows_writes():
    m = grid(2, 1)
    r0 = m.positions_revision
    assert m.positions_revision == r0
    view = m.positions  # a writable view: counts as a change
    r1 = m.positions_revision
    assert r1 != r0
    view[0, 0] += 1.0
    m.tag_positions_changed()
    assert m.positions_revision != r1

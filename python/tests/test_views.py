# SPDX-License-Identifier: Apache-2.0
"""Zero copy: positions and strand arrays are numpy views on the library's memory."""

import gc
import weakref

import numpy as np
import pytest

import hairmesh


def test_positions_is_a_view_not_a_copy(short_cut):
    p = short_cut.positions
    q = short_cut.positions
    assert p.shape == (short_cut.vertex_count, 3)
    assert p.dtype == np.float64
    assert not p.flags.owndata
    assert p.flags.writeable and p.flags.c_contiguous
    # Two views share one buffer (the mesh's own): same address, not merely equal values.
    assert np.shares_memory(p, q)
    assert p.__array_interface__["data"][0] == q.__array_interface__["data"][0]
    assert isinstance(p.base, hairmesh._hairmesh._Buffer) and p.base.owner is short_cut


def test_positions_writes_go_through_to_the_mesh(short_cut):
    before = short_cut.hash()
    p = short_cut.positions
    old = p[5].copy()
    p[5] += (0.25, -0.5, 1.0)
    # A fresh view, and the library's own hash and serialisation, see the write.
    np.testing.assert_array_equal(short_cut.positions[5], old + (0.25, -0.5, 1.0))
    assert short_cut.hash() != before
    arrays = short_cut.to_arrays()
    np.testing.assert_array_equal(arrays["positions"][5], old + (0.25, -0.5, 1.0))
    p[5] = old
    assert short_cut.hash() == before


def test_positions_view_outlives_the_mesh_variable(data_dir):
    mesh = hairmesh.HairMesh.load(data_dir / "short_cut.hmesh")
    expected = mesh.to_arrays()["positions"]
    ref = weakref.ref(mesh)
    view = mesh.positions
    column = view[:, 1]  # a slice of the view: its base is the same buffer owner
    del mesh
    gc.collect()
    # The view keeps the mesh alive and its memory valid.
    assert ref() is not None
    np.testing.assert_array_equal(view, expected)
    view[0, 0] = 123.0
    assert ref().positions[0, 0] == 123.0
    del view
    gc.collect()
    assert ref() is not None  # the slice still holds it
    np.testing.assert_array_equal(column, expected[:, 1])
    del column
    gc.collect()
    assert ref() is None  # no view left: the mesh is freed


def test_topology_edit_detaches_old_views_read_only(short_cut):
    old = short_cut.positions
    snapshot = old.copy()
    n = short_cut.vertex_count
    short_cut.extrude_all(distance=0.5)
    assert short_cut.vertex_count > n
    # The old view keeps the old values in memory the edit did not free, and refuses writes.
    assert not old.flags.writeable
    assert not old.base.attached and old.base.owner is None
    np.testing.assert_array_equal(old, snapshot)
    with pytest.raises(ValueError, match="read-only"):
        old[0, 0] = 1.0
    new = short_cut.positions
    assert new.shape == (short_cut.vertex_count, 3) and new.flags.writeable
    np.testing.assert_array_equal(new[:n], snapshot)  # extrude appends vertices
    assert not np.shares_memory(old, new)


def test_refused_edit_keeps_views_attached(short_cut):
    view = short_cut.positions
    with pytest.raises(hairmesh.InvalidOperationError):
        short_cut.extrude([0])  # face 0 is a root face below a tip: not a tip face
    assert view.flags.writeable and view.base.attached
    view[0, 2] = 7.5
    assert short_cut.positions[0, 2] == 7.5


def test_restore_same_topology_keeps_views_attached(short_cut):
    snap = short_cut.snapshot()
    view = short_cut.positions
    original = view.copy()
    view += 1.0
    short_cut.restore(snap)
    # Same topology revision: the view still follows the mesh and shows the restored values.
    assert view.base.attached
    np.testing.assert_array_equal(view, original)
    view[1, 1] = -3.0
    assert short_cut.positions[1, 1] == -3.0


def test_assigning_positions_copies_values_in(short_cut):
    view = short_cut.positions
    target = view + np.array([1.0, 2.0, 3.0])
    short_cut.positions = target
    np.testing.assert_array_equal(view, target)  # in place: the old view sees it
    with pytest.raises(ValueError, match="shape"):
        short_cut.positions = np.zeros((2, 3))
    with pytest.raises(ValueError, match="non-finite"):
        short_cut.positions = np.full_like(target, np.nan)
    np.testing.assert_array_equal(view, target)


def test_strand_arrays_are_views(short_cut):
    strands = short_cut.grow(count=500, seed=3)
    pts = strands.points
    assert pts.shape == (strands.point_count, 3) and pts.dtype == np.float32
    assert not pts.flags.owndata
    assert np.shares_memory(pts, strands.points)
    assert np.shares_memory(strands.strand(7), pts)
    off = strands.offsets
    assert off.shape == (strands.strand_count + 1,) and off.dtype == np.int64
    assert off[0] == 0 and off[-1] == strands.point_count and np.all(np.diff(off) > 0)
    assert not off.flags.writeable  # CSR structure is not user-editable
    assert strands.widths.shape == (strands.point_count,) and strands.widths.dtype == np.float32
    assert strands.bundle_ids.shape == (strands.strand_count,)
    np.testing.assert_array_equal(strands.strand(7), pts[off[7]:off[8]])
    pts[0] = (1.0, 2.0, 3.0)
    np.testing.assert_array_equal(strands.points[0], (1.0, 2.0, 3.0))


def test_strand_points_outlive_the_strands_variable(short_cut):
    strands = short_cut.grow(count=200, seed=1)
    expected = np.array(strands.points, copy=True)
    ref = weakref.ref(strands)
    pts = strands.points
    del strands
    gc.collect()
    assert ref() is not None
    np.testing.assert_array_equal(pts, expected)
    del pts
    gc.collect()
    assert ref() is None


def test_resynthesize_keeps_point_views_attached(short_cut):
    strands = short_cut.grow(count=300, seed=2)
    pts = strands.points
    before = pts.copy()
    short_cut.positions[:] *= 1.5  # scale the whole mesh about the origin
    strands.resynthesize(short_cut)
    assert pts.base.attached and np.shares_memory(pts, strands.points)
    # Every point is an affine combination of mesh vertices, so scaling the mesh scales it.
    np.testing.assert_allclose(pts, before * 1.5, rtol=1e-5, atol=1e-4)


def test_strands_revision_follows_changes(short_cut):
    strands = short_cut.grow(count=50, seed=3)
    first = strands.revision
    strands.resynthesize(short_cut)
    assert strands.revision != first
    second = strands.revision
    strands.points[0, 0] += 1.0  # a write through a view: the caller tags it
    assert strands.revision == second
    strands.tag_changed()
    assert strands.revision not in (first, second)


def test_strands_from_arrays_round_trip(tmp_path):
    pts = np.random.default_rng(1).normal(size=(10, 3)).astype(np.float32)
    strands = hairmesh.Strands.from_arrays(pts, [0, 4, 10], widths=np.linspace(0.1, 0.2, 10))
    assert strands.strand_count == 2 and not strands.has_embedding
    np.testing.assert_array_equal(strands.points, pts)
    assert not np.shares_memory(strands.points, pts)  # the input is copied in
    strands.save(tmp_path / "s.hair")
    back = hairmesh.Strands.load(tmp_path / "s.hair")
    np.testing.assert_array_equal(back.points, pts)
    np.testing.assert_array_equal(back.widths, np.linspace(0.1, 0.2, 10).astype(np.float32))
    with pytest.raises(ValueError, match="increase"):
        hairmesh.Strands.from_arrays(pts, [0, 4, 4, 10])
    with pytest.raises(ValueError, match="end at"):
        hairmesh.Strands.from_arrays(pts, [0, 4, 9])


def test_in_place_resynthesis_keeps_views_across_frames_and_marks_a_cancel(short_cut):
    strands = short_cut.grow(count=20000, seed=4, points_per_strand=16)
    pts = strands.points
    for frame in range(3):
        short_cut.positions[:] *= 1.01
        strands.resynthesize(short_cut, progress=lambda f: True, in_place=True)
        assert pts.base.attached and np.shares_memory(pts, strands.points)
        fresh = short_cut.grow(count=20000, seed=4, points_per_strand=16)
        # Uniform scaling moves the root layer too; compare against the traced values.
        np.testing.assert_allclose(pts, fresh.points, rtol=1e-5, atol=1e-5)
    with pytest.raises(hairmesh.CancelledError):  # after the first of several waves
        strands.resynthesize(short_cut, progress=lambda f: False, in_place=True)
    assert not strands.valid
    with pytest.raises(hairmesh.InvalidOperationError, match="invalid"):
        strands.points
    strands.resynthesize(short_cut)
    assert strands.valid and np.shares_memory(pts, strands.points)


def test_levels_of_detail_nest(short_cut):
    strands = short_cut.grow(count=2000, seed=5)
    order = strands.lod_order
    assert sorted(order.tolist()) == list(range(2000))
    level1 = strands.lod_level(short_cut, 1)
    level2 = strands.lod_level(short_cut, 2)
    assert (level1.strand_count, level2.strand_count) == (1000, 500)
    roots = {tuple(r) for r in strands.root_points[order[:1000]]}
    assert {tuple(r) for r in level1.root_points} == roots
    assert {tuple(r) for r in level2.root_points} <= roots
    np.testing.assert_allclose(level1.widths[0], 2 * strands.widths[0], rtol=1e-6)


def test_grow_into_reuses_memory(short_cut):
    strands = short_cut.grow(count=1500, seed=1)
    pts = strands.points
    short_cut.grow_into(strands, count=1500, seed=2)
    assert np.shares_memory(pts, strands.points) and pts.base.attached
    np.testing.assert_array_equal(pts, short_cut.grow(count=1500, seed=2).points)

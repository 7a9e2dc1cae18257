# SPDX-License-Identifier: Apache-2.0
"""Library errors become Python exceptions with the library's message, and a refused
operation leaves the mesh exactly as it was (compared by hash and by bytes)."""

import numpy as np
import pytest

import hairmesh


def test_exception_hierarchy():
    assert issubclass(hairmesh.IoError, OSError) and issubclass(hairmesh.IoError, hairmesh.Error)
    assert issubclass(hairmesh.ParseError, ValueError)
    assert issubclass(hairmesh.InvalidArgumentError, ValueError)
    assert issubclass(hairmesh.InvalidMeshError, ValueError)
    assert issubclass(hairmesh.InvalidOperationError, RuntimeError)
    assert issubclass(hairmesh.CancelledError, RuntimeError)
    assert issubclass(hairmesh.OutOfMemoryError, MemoryError)
    assert issubclass(hairmesh.InternalError, RuntimeError)


def test_missing_file_is_oserror(tmp_path):
    missing = tmp_path / "nope.hmesh"
    with pytest.raises(OSError) as info:
        hairmesh.HairMesh.load(missing)
    assert isinstance(info.value, hairmesh.IoError)
    assert info.value.code == hairmesh.ErrorCode.IO
    assert str(missing) in str(info.value) and "cannot open" in str(info.value)
    with pytest.raises(hairmesh.IoError):
        hairmesh.HairMesh.from_obj(tmp_path / "nope.obj")
    with pytest.raises(hairmesh.IoError):
        hairmesh.Strands.load(tmp_path / "nope.hair")


def test_malformed_obj_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 banana\n")
    with pytest.raises(ValueError) as info:
        hairmesh.HairMesh.from_obj(bad)
    assert isinstance(info.value, hairmesh.ParseError)
    assert info.value.code == hairmesh.ErrorCode.PARSE
    assert f"{bad}:4:" in str(info.value)
    with pytest.raises(hairmesh.ParseError, match="out of range|does not exist|index"):
        hairmesh.HairMesh.parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "inline.obj")


def test_missing_group_is_refused(data_dir):
    with pytest.raises(hairmesh.ParseError, match="no faces"):
        hairmesh.HairMesh.from_obj(data_dir / "head.obj", group="no-such-group")


def test_truncated_native_file(tmp_path, short_cut):
    path = tmp_path / "cut.hmesh"
    short_cut.save(path)
    data = path.read_bytes()
    assert hairmesh.HairMesh.load(path) == short_cut
    (tmp_path / "short.hmesh").write_bytes(data[: len(data) // 2])
    with pytest.raises(hairmesh.ParseError) as info:
        hairmesh.HairMesh.load(tmp_path / "short.hmesh")
    assert "short.hmesh" in str(info.value)
    with pytest.raises(hairmesh.ParseError):
        hairmesh.HairMesh.decode(b"not a mesh at all", "garbage")


def test_truncated_and_foreign_hair_files(tmp_path, short_cut):
    path = tmp_path / "a.hair"
    short_cut.grow(count=50, seed=1).save(path)
    data = path.read_bytes()
    (tmp_path / "cut.hair").write_bytes(data[:-10])
    with pytest.raises(hairmesh.ParseError):
        hairmesh.Strands.load(tmp_path / "cut.hair")
    (tmp_path / "sig.hair").write_bytes(b"HAIX" + data[4:])
    with pytest.raises(hairmesh.ParseError):
        hairmesh.Strands.load(tmp_path / "sig.hair")


def test_save_into_missing_folder_is_oserror(tmp_path, short_cut):
    with pytest.raises(OSError):
        short_cut.save(tmp_path / "no" / "such" / "dir" / "m.hmesh")
    with pytest.raises(OSError):
        short_cut.grow(count=10, seed=1).save(tmp_path / "no" / "x.hair")


def test_refused_extrude_changes_nothing(short_cut):
    before_hash = short_cut.hash()
    before_bytes = short_cut.encode()
    revision = short_cut.topology_revision
    with pytest.raises(hairmesh.InvalidOperationError, match="not a tip face") as info:
        short_cut.extrude([0, short_cut.tip_faces()[1]])
    assert isinstance(info.value, RuntimeError)
    assert info.value.code == hairmesh.ErrorCode.INVALID_OPERATION
    with pytest.raises(hairmesh.InvalidArgumentError, match="does not exist"):
        short_cut.extrude([10**6])
    with pytest.raises(ValueError, match="not finite"):
        short_cut.extrude_all(distance=float("nan"))
    with pytest.raises(ValueError, match="selected twice"):
        tip = int(short_cut.tip_faces()[0])
        short_cut.extrude([tip, tip])
    with pytest.raises(ValueError, match="at most one"):
        short_cut.extrude_all(distance=1.0, translation=(0, 1, 0))
    assert short_cut.hash() == before_hash
    assert short_cut.encode() == before_bytes
    assert short_cut.topology_revision == revision
    assert short_cut.validate() == []


def test_invalid_arrays_are_refused_with_the_violations():
    # Two triangles, the second claims a parent cycle.
    pos = np.zeros((4, 3))
    with pytest.raises(hairmesh.InvalidMeshError) as info:
        hairmesh.HairMesh.from_arrays(pos, [1, 0, -1, -1], [3], [0], [0, 1, 2])
    assert info.value.code == hairmesh.ErrorCode.INVALID_MESH
    with pytest.raises(hairmesh.InvalidMeshError, match="corners"):
        hairmesh.HairMesh.from_arrays(pos, [-1] * 4, [3], [0], [0, 1])
    with pytest.raises(ValueError, match="shape"):
        hairmesh.HairMesh.from_polygons(np.zeros((4, 2)), [3], [0, 1, 2])
    with pytest.raises(TypeError):
        hairmesh.HairMesh.from_polygons(np.zeros((4, 3)), [3], [0.5, 1, 2])


def test_bad_grow_options(short_cut):
    with pytest.raises(ValueError, match="negative"):
        short_cut.grow(count=-1)
    with pytest.raises(ValueError, match="density"):
        short_cut.grow(density=float("nan"))
    with pytest.raises(ValueError, match="spline"):
        short_cut.grow(count=10, spline="bezier")
    with pytest.raises(ValueError):
        short_cut.grow(count=10, samples_per_segment=0)
    # NaN written through the zero-copy view is caught by the library, not traced.
    short_cut.positions[3, 1] = np.nan
    with pytest.raises(hairmesh.InvalidArgumentError, match="non-finite"):
        short_cut.grow(count=10)


def test_resynthesize_on_another_topology_is_refused(short_cut, data_dir):
    strands = short_cut.grow(count=100, seed=4)
    before = strands.points.copy()
    other = hairmesh.HairMesh.load(data_dir / "two_locks.hmesh")
    with pytest.raises(hairmesh.InvalidArgumentError):
        strands.resynthesize(other)
    np.testing.assert_array_equal(strands.points, before)


def test_progress_cancel_and_callback_errors(short_cut):
    seen = []

    def stop_at_once(fraction):
        seen.append(fraction)
        return False

    with pytest.raises(hairmesh.CancelledError) as info:
        short_cut.grow(count=20000, seed=1, progress=stop_at_once)
    assert info.value.code == hairmesh.ErrorCode.CANCELLED and len(seen) == 1

    def explode(fraction):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        short_cut.grow(count=20000, seed=1, progress=explode)

    fractions = []
    strands = short_cut.grow(count=20000, seed=1, progress=lambda f: fractions.append(f) is None)
    assert fractions and fractions == sorted(fractions) and 0.0 <= fractions[0] and fractions[-1] <= 1.0
    assert strands.strand_count == 20000

    # A cancelled re-synthesis leaves the strands exactly as they were.
    before = strands.points.copy()
    short_cut.positions[:] += 1.0
    with pytest.raises(hairmesh.CancelledError):
        strands.resynthesize(short_cut, progress=lambda f: False)
    np.testing.assert_array_equal(strands.points, before)
    with pytest.raises(TypeError, match="bool"):
        short_cut.grow(count=20000, seed=1, progress=lambda f: "yes")


def test_cancelled_solve_moves_nothing(short_cut):
    ext = short_cut.external_mask & (short_cut.vertex_layer > 0)
    short_cut.positions[ext, 1] -= 1.0
    digest = short_cut.hash()
    with pytest.raises(hairmesh.CancelledError):
        short_cut.solve(progress=lambda f: False)
    assert short_cut.hash() == digest
    with pytest.raises(ValueError, match="preconditioner"):
        short_cut.solve(preconditioner="ilu")
    short_cut.positions[0, 0] = np.nan
    with pytest.raises(hairmesh.InvalidArgumentError):
        short_cut.solve()

# SPDX-License-Identifier: Apache-2.0
"""USD: the C++ plugin's .usda and hairmesh.usd's .usda/.usdc, read back by usd-core."""

import os

import numpy as np
import pytest

import hairmesh

pxr = pytest.importorskip("pxr", reason="usd-core (pip install usd-core) reads the files back")
from pxr import Usd, UsdGeom, Vt  # noqa: E402

import hairmesh.usd as hu  # noqa: E402


@pytest.fixture
def groom(short_cut):
    """The example cut in centimetres with two hair groups (and bundles in none), grown."""
    mesh = short_cut.copy()
    mesh.units = "cm"
    b = mesh.bundle_count
    groups = np.where(np.arange(b) % 5 == 0, -1, np.arange(b) % 2).astype(np.int32)
    mesh.set_groups(["left part", "right"], groups)
    strands = mesh.grow(count=600, seed=3, points_per_strand=8)
    return mesh, strands


def expected_groups(mesh, strands):
    """Per group name, the strands in it: an independent reading of the mesh's groups."""
    names = list(mesh.group_names) + ["ungrouped"]
    per = np.asarray(mesh.bundle_groups)[np.asarray(strands.bundle_ids)]
    per = np.where(per < 0, len(names) - 1, per)
    return {names[g]: np.nonzero(per == g)[0] for g in range(len(names)) if (per == g).any()}


def curves_prims(stage):
    return {p.GetAttribute("primvars:groom_group_name").Get(): UsdGeom.BasisCurves(p)
            for p in stage.Traverse() if p.IsA(UsdGeom.BasisCurves)}


def strand_points(strands, members):
    off = np.asarray(strands.offsets)
    pts = np.asarray(strands.points)
    return np.concatenate([pts[off[s]:off[s + 1]] for s in members])


def strand_widths(strands, members):
    off = np.asarray(strands.offsets)
    w = np.asarray(strands.widths)
    return np.concatenate([w[off[s]:off[s + 1]] for s in members])


def check_groom(stage, mesh, strands, frames=()):
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y
    assert UsdGeom.GetStageMetersPerUnit(stage) == pytest.approx(0.01)
    assert stage.GetDefaultPrim().GetPath() == "/Groom"
    hair = stage.GetPrimAtPath("/Groom/Hair")
    # GroomAPI is Unreal's schema, unknown to usd-core: read the authored list itself.
    assert "GroomAPI" in hair.GetMetadata("apiSchemas").GetAddedOrExplicitItems()
    want = expected_groups(mesh, strands)
    prims = curves_prims(stage)
    assert set(prims) == set(want)
    off = np.asarray(strands.offsets)
    for name, members in want.items():
        c = prims[name]
        counts = np.asarray(c.GetCurveVertexCountsAttr().Get())
        np.testing.assert_array_equal(counts, off[members + 1] - off[members])
        pts = np.asarray(c.GetPointsAttr().Get())
        # float32 exactly.
        assert np.array_equal(pts, strand_points(strands, members))
        w = np.asarray(c.GetWidthsAttr().Get())
        assert c.GetWidthsInterpolation() == UsdGeom.Tokens.vertex
        assert np.array_equal(w, strand_widths(strands, members))
        assert c.GetTypeAttr().Get() == UsdGeom.Tokens.linear
        pv = UsdGeom.PrimvarsAPI(c.GetPrim())
        assert pv.GetPrimvar("groom_guide").Get() == 0
        gid = pv.GetPrimvar("groom_group_id").Get()
        assert gid == (list(mesh.group_names).index(name) if name in mesh.group_names
                       else len(mesh.group_names))
        np.testing.assert_array_equal(pv.GetPrimvar("hairmesh:bundle").Get(),
                                      np.asarray(strands.bundle_ids)[members])
        # The extent holds the points swept by half their widths (usd-core's own computation).
        ext = np.asarray(c.GetExtentAttr().Get())
        ref = np.asarray(UsdGeom.Curves.ComputeExtent(c.GetPointsAttr().Get(),
                                                      c.GetWidthsAttr().Get()))
        np.testing.assert_allclose(ext, ref, rtol=0, atol=1e-5)
        times = c.GetPointsAttr().GetTimeSamples()
        assert len(times) == len(frames)
        for i, f in enumerate(frames):
            got = np.asarray(c.GetPointsAttr().Get(times[i]))
            assert np.array_equal(got, np.asarray(f, np.float32)[
                np.concatenate([np.arange(off[s], off[s + 1]) for s in members])])
            e = np.asarray(c.GetExtentAttr().Get(times[i]))
            np.testing.assert_allclose(
                e, np.asarray(UsdGeom.Curves.ComputeExtent(Vt.Vec3fArray.FromNumpy(got),
                                                           c.GetWidthsAttr().Get())), atol=1e-5)
    # The cage: a GeomSubset per layer partitioning the faces, read back equal.
    cage = UsdGeom.Mesh(stage.GetPrimAtPath("/Groom/Cage"))
    subsets = UsdGeom.Subset.GetGeomSubsets(cage, UsdGeom.Tokens.face, "hairmesh_layer")
    assert len(subsets) == mesh.layer_count
    assert sum(len(s.GetIndicesAttr().Get()) for s in subsets) == mesh.face_count
    back = hu.read_cage(stage)
    assert back == mesh
    assert back.units == "cm"
    assert list(back.group_names) == list(mesh.group_names)
    np.testing.assert_array_equal(back.bundle_groups, mesh.bundle_groups)


def test_cpp_plugin_usda_reads_back_in_usd_core(groom, tmp_path):
    mesh, strands = groom
    path = tmp_path / "groom.usda"
    strands.export(path, mesh=mesh)
    stage = Usd.Stage.Open(str(path))
    assert stage is not None
    check_groom(stage, mesh, strands)


def test_cpp_plugin_options_guides_and_cancel(groom, tmp_path):
    mesh, strands = groom
    path = tmp_path / "g.usda"
    strands.export(path, mesh=mesh, options={"up": "z", "curves": "catmull-rom", "guides": "1",
                                             "cage": "0"})
    stage = Usd.Stage.Open(str(path))
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    assert not stage.GetPrimAtPath("/Groom/Cage")
    prims = [UsdGeom.BasisCurves(p) for p in stage.Traverse() if p.IsA(UsdGeom.BasisCurves)]
    guides = [c for c in prims
              if UsdGeom.PrimvarsAPI(c.GetPrim()).GetPrimvar("groom_guide").Get() == 1]
    assert guides
    hair = [c for c in prims if c not in guides]
    assert all(c.GetBasisAttr().Get() == UsdGeom.Tokens.catmullRom for c in hair)
    assert all(c.GetWrapAttr().Get() == UsdGeom.Tokens.pinned for c in hair)
    # One guide per bundle that has strands in the group and at least two layers.
    n_guides = sum(len(c.GetCurveVertexCountsAttr().Get()) for c in guides)
    assert n_guides == len(np.unique(np.asarray(strands.bundle_ids)))
    with pytest.raises(hairmesh.InvalidArgumentError, match="unknown option 'colour'"):
        strands.export(tmp_path / "bad.usda", mesh=mesh, options={"colour": "red"})
    with pytest.raises(hairmesh.InvalidArgumentError, match="up must be y or z"):
        strands.export(tmp_path / "bad.usda", mesh=mesh, options={"up": "x"})
    assert not (tmp_path / "bad.usda").exists()
    path.write_text("before")
    with pytest.raises(hairmesh.CancelledError):
        strands.export(path, mesh=mesh, progress=lambda f: False)
    assert path.read_text() == "before"
    assert [p for p in os.listdir(tmp_path) if ".tmp." in p] == []


@pytest.mark.parametrize("ext", [".usda", ".usdc"])
def test_python_groom_with_24_frames(groom, tmp_path, ext):
    mesh, strands = groom
    pts = np.asarray(strands.points)
    frames = [pts + np.float32(0.01 * i) * np.sin(pts[:, [1, 2, 0]]) for i in range(24)]
    path = tmp_path / ("anim" + ext)
    hu.write_groom(path, strands, mesh, frames=frames, fps=24)
    stage = Usd.Stage.Open(str(path))
    assert stage.GetRootLayer().GetFileFormat().formatId == ext[1:]
    assert stage.GetStartTimeCode() == 1 and stage.GetEndTimeCode() == 24
    assert stage.GetTimeCodesPerSecond() == 24
    check_groom(stage, mesh, strands, frames)


def test_python_options_atomic_and_cancel(groom, tmp_path):
    mesh, strands = groom
    with pytest.raises(ValueError, match="up must be"):
        hu.write_groom(tmp_path / "x.usda", strands, mesh, up="x")
    with pytest.raises(ValueError, match="extension"):
        hu.write_groom(tmp_path / "x.abc", strands, mesh)
    with pytest.raises(ValueError, match="frames\\[0\\] has shape"):
        hu.write_groom(tmp_path / "x.usda", strands, mesh, frames=[np.zeros((3, 3))])
    target = tmp_path / "keep.usdc"
    target.write_bytes(b"before")
    with pytest.raises(hairmesh.CancelledError):
        hu.write_groom(target, strands, mesh, progress=lambda f: f < 0.3)
    assert target.read_bytes() == b"before"
    assert [p for p in os.listdir(tmp_path) if ".tmp." in p] == []


def test_cage_reads_back_exactly_from_every_example(data_dir, tmp_path):
    for name in ("short_cut.hmesh", "ponytail.hmesh", "two_locks.hmesh"):
        mesh = hairmesh.HairMesh.load(data_dir / name)
        for ext in (".usda", ".usdc"):
            stage = Usd.Stage.CreateNew(str(tmp_path / (name + ext)))
            hu.write_cage(stage, mesh)
            stage.GetRootLayer().Save()
            assert hu.read_cage(tmp_path / (name + ext)) == mesh
        # The C++ plugin's cage too (strands are required by the plugin: a few).
        strands = mesh.grow(count=20, seed=1)
        strands.export(tmp_path / (name + ".plugin.usda"), mesh=mesh)
        assert hu.read_cage(tmp_path / (name + ".plugin.usda")) == mesh


@pytest.mark.parametrize("ext", [".usda", ".usdc"])
def test_read_groom_gives_back_the_strands(groom, tmp_path, ext):
    mesh, strands = groom
    pts = np.asarray(strands.points)
    frames = [pts + np.float32(0.5 * i) for i in range(3)]
    path = tmp_path / ("g" + ext)
    hu.write_groom(path, strands, mesh, frames=frames)
    got = hu.read_groom(path)
    want = expected_groups(mesh, strands)
    assert {g["name"] for g in got} == set(want)
    for g in got:
        members = want[g["name"]]
        assert np.array_equal(g["points"], strand_points(strands, members))
        assert np.array_equal(g["widths"], strand_widths(strands, members))
        assert np.array_equal(g["bundles"], np.asarray(strands.bundle_ids)[members])
        assert g["type"] == "linear" and g["guide"] == 0
    # A time sample reads back as written.
    at2 = {g["name"]: g for g in hu.read_groom(path, time=3)}
    off = np.asarray(strands.offsets)
    for name, members in want.items():
        idx = np.concatenate([np.arange(off[s], off[s + 1]) for s in members])
        assert np.array_equal(at2[name]["points"], frames[2][idx])


def test_command_line_cage_both_ways(data_dir, tmp_path):
    import subprocess
    import sys
    src = data_dir / "two_locks.hmesh"
    for ext in (".usda", ".usdc"):
        usd, back = tmp_path / ("c" + ext), tmp_path / ("back" + ext + ".hmesh")
        for args in ((src, usd), (usd, back)):
            r = subprocess.run([sys.executable, "-m", "hairmesh.usd", *map(str, args)],
                               capture_output=True, text=True, timeout=120)
            assert r.returncode == 0, r.stderr
        assert hairmesh.HairMesh.load(back) == hairmesh.HairMesh.load(src)
    (tmp_path / "empty.usda").write_text("#usda 1.0\n")
    r = subprocess.run([sys.executable, "-m", "hairmesh.usd", str(tmp_path / "empty.usda"),
                        str(tmp_path / "x.hmesh")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "no hair-mesh cage" in r.stderr

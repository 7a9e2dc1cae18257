# SPDX-License-Identifier: Apache-2.0
"""USD in and out through usd-core (PyPI ``usd-core``, imported as ``pxr``).

The layout is the one the C++ ``usd`` plugin writes as ``.usda`` text (docs/exchange.md):

    /Groom                 Xform, the default prim; upAxis and metersPerUnit on the stage
      /Hair                Xform with Unreal's applied schema GroomAPI
        /<group>           BasisCurves per hair group: points, widths (diameters, per vertex),
                           extent, primvars groom_group_id, groom_group_name, groom_guide,
                           hairmesh:bundle (per curve)
      /Cage                Mesh: every face of the hair mesh in face-id order, a GeomSubset per
                           layer, primvars hairmesh:positions (double3, exact), hairmesh:parent
                           (per vertex), hairmesh:bundle and hairmesh:layer (per face)

This module adds what needs a USD library: the binary ``.usdc`` encoding (chosen by the path's
extension), animation frames as time samples, and reading the cage back to an equal HairMesh.
"""

from __future__ import annotations

import os
import re
import secrets
from typing import Callable, Dict, List, Optional, Sequence

import numpy as np

from . import CancelledError, HairMesh, Strands

__all__ = ["write_groom", "read_groom", "write_cage", "read_cage", "groom_groups"]

_UNITS = ("none", "mm", "cm", "m", "in")


def _pxr():
    try:
        from pxr import Gf, Sdf, Usd, UsdGeom, Vt  # noqa: F401
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("hairmesh.usd needs usd-core: pip install usd-core") from e
    return Gf, Sdf, Usd, UsdGeom, Vt


def _prim_name(name: str, used: Dict[str, int]) -> str:
    s = re.sub(r"[^A-Za-z0-9]", "_", name)
    if not s or s[0].isdigit():
        s = "_" + s
    unique, n = s, 1
    while unique in used:
        unique = f"{s}_{n}"
        n += 1
    used[unique] = 1
    return unique


def groom_groups(strands: Strands, mesh: Optional[HairMesh] = None) -> List[dict]:
    """The hair groups as the exporters write them: per group its name, prim name, id and
    the indices of its strands (all strands in one group 'hair' when the mesh has none)."""
    used: Dict[str, int] = {}
    ids = np.asarray(strands.bundle_ids)
    if mesh is None or not mesh.group_names or len(ids) != strands.strand_count:
        return [{"name": "hair", "prim": _prim_name("hair", used), "id": 0,
                 "strands": np.arange(strands.strand_count)}]
    names = list(mesh.group_names)
    bundle_groups = np.asarray(mesh.bundle_groups)
    if len(ids) and (ids.min() < 0 or ids.max() >= mesh.bundle_count):
        raise ValueError("strands: a bundle id is not a bundle of the mesh")
    per_strand = bundle_groups[ids] if len(ids) else np.zeros(0, np.int32)
    per_strand = np.where(per_strand < 0, len(names), per_strand)
    out = []
    for g in range(len(names) + 1):
        members = np.nonzero(per_strand == g)[0]
        if len(members) == 0:
            continue
        name = names[g] if g < len(names) else "ungrouped"
        out.append({"name": name, "prim": _prim_name(name, used), "id": g, "strands": members})
    return out


def _check_options(up: str, curves: str, width_scale: float, fps: float) -> None:
    if up not in ("y", "z"):
        raise ValueError(f"up must be 'y' or 'z', not {up!r}")
    if curves not in ("linear", "catmull-rom"):
        raise ValueError(f"curves must be 'linear' or 'catmull-rom', not {curves!r}")
    if not (np.isfinite(width_scale) and width_scale > 0):
        raise ValueError("width_scale must be a positive number")
    if not (np.isfinite(fps) and fps > 0):
        raise ValueError("fps must be a positive number")


def _temporary(path: str) -> str:
    # Beside the target, keeping the extension: USD picks the encoding by it.
    folder, name = os.path.split(os.path.abspath(path))
    stem, ext = os.path.splitext(name)
    if ext.lower() not in (".usda", ".usdc", ".usd"):
        raise ValueError(f"{path}: the extension must be .usda, .usdc or .usd")
    return os.path.join(folder, f".{stem}.tmp.{os.getpid()}.{secrets.token_hex(4)}{ext}")


def _segments(offsets: np.ndarray, members: np.ndarray) -> np.ndarray:
    """Point indices of the given strands, in order."""
    counts = offsets[members + 1] - offsets[members]
    starts = np.repeat(offsets[members] - np.cumsum(counts) + counts, counts)
    return starts + np.arange(int(counts.sum()))


def write_cage(stage, mesh: HairMesh, path: str = "/Groom/Cage"):
    """Define the hair mesh as a UsdGeomMesh at ``path`` of an open stage (the layout of the
    C++ plugin); returns the prim. Every face in face-id order, a GeomSubset per layer."""
    Gf, Sdf, Usd, UsdGeom, Vt = _pxr()
    a = mesh.to_arrays()
    arity = np.asarray(a["bundle_arity"], np.int32)
    tips = np.asarray(a["bundle_tip"], np.int32)
    faces_per_bundle = tips + 1
    face_bundle = np.repeat(np.arange(len(arity), dtype=np.int32), faces_per_bundle)
    face_layer = (np.arange(int(faces_per_bundle.sum()), dtype=np.int32)
                  - np.repeat(np.cumsum(faces_per_bundle) - faces_per_bundle, faces_per_bundle))
    positions = np.ascontiguousarray(a["positions"], np.float64)
    m = UsdGeom.Mesh.Define(stage, path)
    m.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    m.CreateOrientationAttr(UsdGeom.Tokens.rightHanded)
    m.CreatePurposeAttr(UsdGeom.Tokens.guide)
    m.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(arity[face_bundle].astype(np.int32)))
    m.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.asarray(a["corners"], np.int32)))
    points = positions.astype(np.float32)
    m.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points))
    if len(points):
        m.CreateExtentAttr(Vt.Vec3fArray.FromNumpy(np.stack([points.min(0), points.max(0)])))
    pv = UsdGeom.PrimvarsAPI(m.GetPrim())
    pv.CreatePrimvar("hairmesh:positions", Sdf.ValueTypeNames.Double3Array,
                     UsdGeom.Tokens.vertex).Set(Vt.Vec3dArray.FromNumpy(positions))
    pv.CreatePrimvar("hairmesh:parent", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.vertex).Set(
        Vt.IntArray.FromNumpy(np.asarray(a["parents"], np.int32)))
    pv.CreatePrimvar("hairmesh:bundle", Sdf.ValueTypeNames.IntArray,
                     UsdGeom.Tokens.uniform).Set(Vt.IntArray.FromNumpy(face_bundle))
    pv.CreatePrimvar("hairmesh:layer", Sdf.ValueTypeNames.IntArray,
                     UsdGeom.Tokens.uniform).Set(Vt.IntArray.FromNumpy(face_layer))
    prim = m.GetPrim()
    prim.CreateAttribute("hairmesh:units", Sdf.ValueTypeNames.Token, custom=True).Set(mesh.units)
    if mesh.group_names:
        prim.CreateAttribute("hairmesh:groupNames", Sdf.ValueTypeNames.StringArray,
                             custom=True).Set(list(mesh.group_names))
        prim.CreateAttribute("hairmesh:bundleGroups", Sdf.ValueTypeNames.IntArray,
                             custom=True).Set(
            Vt.IntArray.FromNumpy(np.asarray(mesh.bundle_groups, np.int32)))
    for k in range(int(tips.max()) + 1 if len(tips) else 0):
        UsdGeom.Subset.CreateGeomSubset(
            m, f"layer_{k}", UsdGeom.Tokens.face,
            Vt.IntArray.FromNumpy(np.nonzero(face_layer == k)[0].astype(np.int32)),
            "hairmesh_layer", UsdGeom.Tokens.partition)
    return prim


def read_cage(source, path: Optional[str] = None) -> HairMesh:
    """The hair mesh of a cage prim (written by write_cage, write_groom or the C++ plugin),
    equal to the one written: positions from the double primvar, the bundles from the per-face
    primvars, units and groups from the custom attributes; validated by from_arrays.
    ``source``: a file path or an open Usd.Stage; ``path``: the prim (default: the first Mesh
    carrying primvars:hairmesh:positions)."""
    Gf, Sdf, Usd, UsdGeom, Vt = _pxr()
    stage = source if isinstance(source, Usd.Stage) else Usd.Stage.Open(os.fspath(source))
    if stage is None:
        raise OSError(f"{source}: usd-core cannot open it")
    if path is None:
        prims = [p for p in stage.Traverse()
                 if p.IsA(UsdGeom.Mesh) and p.HasAttribute("primvars:hairmesh:positions")]
        if not prims:
            raise ValueError(f"{source}: no hair-mesh cage (a Mesh with "
                             "primvars:hairmesh:positions)")
        prim = prims[0]
    else:
        prim = stage.GetPrimAtPath(path)
        if not prim or not prim.HasAttribute("primvars:hairmesh:positions"):
            raise ValueError(f"{source}: {path} is not a hair-mesh cage")

    def get(name, dtype):
        value = prim.GetAttribute(name).Get()
        return np.asarray(value if value is not None else [], dtype)

    positions = get("primvars:hairmesh:positions", np.float64).reshape(-1, 3)
    parents = get("primvars:hairmesh:parent", np.int32)
    counts = get("faceVertexCounts", np.int32)
    corners = get("faceVertexIndices", np.int32)
    face_bundle = get("primvars:hairmesh:bundle", np.int32)
    face_layer = get("primvars:hairmesh:layer", np.int32)
    if not (len(counts) == len(face_bundle) == len(face_layer)):
        raise ValueError(f"{source}: the per-face primvars do not match the faces")
    bundles = int(face_bundle.max()) + 1 if len(face_bundle) else 0
    arity = np.zeros(bundles, np.int32)
    tip = np.full(bundles, -1, np.int32)
    arity[face_bundle] = counts
    np.maximum.at(tip, face_bundle, face_layer)
    # The faces must be in face-id order: bundle-major, layers 0..tip.
    expected = np.repeat(np.arange(bundles), tip + 1)
    if not np.array_equal(expected, face_bundle):
        raise ValueError(f"{source}: the faces are not in bundle order")
    mesh = HairMesh.from_arrays(positions, parents, arity, tip, corners)
    units = prim.GetAttribute("hairmesh:units").Get() if prim.HasAttribute(
        "hairmesh:units") else None
    if units:
        mesh.units = str(units)
    if prim.HasAttribute("hairmesh:groupNames"):
        mesh.set_groups(list(prim.GetAttribute("hairmesh:groupNames").Get()),
                        np.asarray(prim.GetAttribute("hairmesh:bundleGroups").Get(), np.int32))
    return mesh


def write_groom(path, strands: Strands, mesh: Optional[HairMesh] = None, *,
                frames: Optional[Sequence[np.ndarray]] = None, fps: float = 24.0,
                start_frame: int = 1, up: str = "y", curves: str = "linear",
                cage: bool = True, width_scale: float = 1.0,
                meters_per_unit: Optional[float] = None,
                progress: Optional[Callable[[float], bool]] = None) -> None:
    """Write strands (and the cage) to USD: ``.usda`` text or ``.usdc`` binary, by extension.

    frames: optional per-frame point arrays (each (point_count, 3)) written as time samples of
    the curves' points and extents at start_frame, start_frame + 1, ... (timeCodesPerSecond =
    fps); the strands' own points are the default (untimed) value. Widths are diameters per
    vertex. metersPerUnit comes from the mesh's units unless given. The write is atomic (a
    temporary beside the target, renamed over it); progress(f) cancels by returning False,
    which raises CancelledError and leaves the target as it was.
    """
    Gf, Sdf, Usd, UsdGeom, Vt = _pxr()
    _check_options(up, curves, width_scale, fps)
    path = os.fspath(path)
    offsets = np.asarray(strands.offsets, np.int64)
    points = np.asarray(strands.points, np.float32).reshape(-1, 3)
    widths = np.asarray(strands.widths, np.float32)
    if width_scale != 1.0:
        widths = widths * np.float32(width_scale)
    counts = np.diff(offsets)
    if curves == "catmull-rom" and len(counts) and counts.min() < 4:
        raise ValueError("curves='catmull-rom' needs at least 4 points a strand")
    if not np.isfinite(points).all():
        raise ValueError("strands: a point is not finite")
    frames = [] if frames is None else list(frames)
    for i, f in enumerate(frames):
        if np.shape(f) != points.shape:
            raise ValueError(f"frames[{i}] has shape {np.shape(f)}, the strands {points.shape}")
        if not np.isfinite(f).all():
            raise ValueError(f"frames[{i}]: a point is not finite")
    if meters_per_unit is None and mesh is not None and mesh.metres_per_unit > 0:
        meters_per_unit = mesh.metres_per_unit
    if meters_per_unit is not None and not (np.isfinite(meters_per_unit) and meters_per_unit > 0):
        raise ValueError("meters_per_unit must be a positive number")

    groups = groom_groups(strands, mesh)
    temporary = _temporary(path)
    try:
        stage = Usd.Stage.CreateNew(temporary)
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if up == "z" else UsdGeom.Tokens.y)
        if meters_per_unit is not None:
            UsdGeom.SetStageMetersPerUnit(stage, float(meters_per_unit))
        root = UsdGeom.Xform.Define(stage, "/Groom")
        stage.SetDefaultPrim(root.GetPrim())
        if frames:
            stage.SetTimeCodesPerSecond(fps)
            stage.SetStartTimeCode(start_frame)
            stage.SetEndTimeCode(start_frame + len(frames) - 1)
        hair = UsdGeom.Xform.Define(stage, "/Groom/Hair")
        hair.GetPrim().AddAppliedSchema("GroomAPI")
        steps = len(groups) * (1 + len(frames)) + 1
        done = 0

        def tick():
            nonlocal done
            done += 1
            if progress is not None and not progress(min(done / steps, 1.0)):
                raise CancelledError("USD export cancelled")

        for g in groups:
            whole = len(g["strands"]) == len(counts)  # one group: no gather, no copy
            idx = slice(None) if whole else _segments(offsets, g["strands"])
            c = UsdGeom.BasisCurves.Define(stage, f"/Groom/Hair/{g['prim']}")
            if curves == "linear":
                c.CreateTypeAttr(UsdGeom.Tokens.linear)
                c.CreateWrapAttr(UsdGeom.Tokens.nonperiodic)
            else:
                c.CreateTypeAttr(UsdGeom.Tokens.cubic)
                c.CreateBasisAttr(UsdGeom.Tokens.catmullRom)
                c.CreateWrapAttr(UsdGeom.Tokens.pinned)
            c.CreateCurveVertexCountsAttr(
                Vt.IntArray.FromNumpy(counts[g["strands"]].astype(np.int32)))
            w = Vt.FloatArray.FromNumpy(np.ascontiguousarray(widths[idx]))
            p = Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(points[idx]))
            c.CreatePointsAttr(p)
            c.CreateWidthsAttr(w)
            c.SetWidthsInterpolation(UsdGeom.Tokens.vertex)
            c.CreateExtentAttr(UsdGeom.Curves.ComputeExtent(p, w))
            pv = UsdGeom.PrimvarsAPI(c.GetPrim())
            pv.CreatePrimvar("groom_group_id", Sdf.ValueTypeNames.Int,
                             UsdGeom.Tokens.constant).Set(int(g["id"]))
            pv.CreatePrimvar("groom_group_name", Sdf.ValueTypeNames.String,
                             UsdGeom.Tokens.constant).Set(g["name"])
            pv.CreatePrimvar("groom_guide", Sdf.ValueTypeNames.Int,
                             UsdGeom.Tokens.constant).Set(0)
            if len(np.asarray(strands.bundle_ids)) == strands.strand_count:
                pv.CreatePrimvar("hairmesh:bundle", Sdf.ValueTypeNames.IntArray,
                                 UsdGeom.Tokens.uniform).Set(Vt.IntArray.FromNumpy(
                                     np.asarray(strands.bundle_ids, np.int32)[g["strands"]]))
            tick()
            for i, f in enumerate(frames):
                t = Usd.TimeCode(start_frame + i)
                fp = Vt.Vec3fArray.FromNumpy(
                    np.ascontiguousarray(np.asarray(f, np.float32).reshape(-1, 3)[idx]))
                c.GetPointsAttr().Set(fp, t)
                c.GetExtentAttr().Set(UsdGeom.Curves.ComputeExtent(fp, w), t)
                tick()
        if cage and mesh is not None:
            write_cage(stage, mesh, "/Groom/Cage")
        stage.GetRootLayer().Save()
        del stage
        tick()
        os.replace(temporary, path)
    except BaseException:
        try:
            os.remove(temporary)
        except OSError:
            pass
        raise


def read_groom(source, time: Optional[float] = None) -> List[dict]:
    """The BasisCurves prims of a groom (any writer's), in stage order: per prim its path,
    group name and id and guide flag (the groom_* primvars, None when absent), type and basis,
    and numpy arrays counts, points (float32, at `time` when given, else the default value),
    widths and, when written, the per-curve bundle ids. ``source``: a path or a Usd.Stage."""
    Gf, Sdf, Usd, UsdGeom, Vt = _pxr()
    stage = source if isinstance(source, Usd.Stage) else Usd.Stage.Open(os.fspath(source))
    if stage is None:
        raise OSError(f"{source}: usd-core cannot open it")
    t = Usd.TimeCode.Default() if time is None else Usd.TimeCode(time)
    out = []
    for prim in stage.Traverse():
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        c = UsdGeom.BasisCurves(prim)
        pv = UsdGeom.PrimvarsAPI(prim)

        def primvar(name):
            p = pv.GetPrimvar(name)
            return p.Get() if p and p.HasValue() else None

        bundles = primvar("hairmesh:bundle")
        widths = c.GetWidthsAttr().Get(t)
        out.append({
            "path": str(prim.GetPath()),
            "name": primvar("groom_group_name"),
            "id": primvar("groom_group_id"),
            "guide": primvar("groom_guide"),
            "type": str(c.GetTypeAttr().Get()),
            "basis": str(c.GetBasisAttr().Get()),
            "counts": np.asarray(c.GetCurveVertexCountsAttr().Get(t), np.int32),
            "points": np.asarray(c.GetPointsAttr().Get(t), np.float32).reshape(-1, 3),
            "widths": np.asarray(widths if widths is not None else [], np.float32),
            "bundles": None if bundles is None else np.asarray(bundles, np.int32),
        })
    return out


def main(argv=None) -> int:
    """python -m hairmesh.usd CAGE.usd[a|c] OUT.hmesh: the cage of a USD file back to .hmesh;
    python -m hairmesh.usd MESH.hmesh OUT.usd[a|c]: a mesh's cage out to USD."""
    import argparse
    import sys

    p = argparse.ArgumentParser(prog="python -m hairmesh.usd",
                                description="Hair-mesh cages between .hmesh and USD.")
    p.add_argument("source")
    p.add_argument("target")
    p.add_argument("--prim", default=None, help="the cage prim to read (default: the first)")
    a = p.parse_args(argv)
    try:
        if a.source.lower().endswith(".hmesh"):
            mesh = HairMesh.load(a.source)
            temporary = _temporary(a.target)
            try:
                Gf, Sdf, Usd, UsdGeom, Vt = _pxr()
                stage = Usd.Stage.CreateNew(temporary)
                UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
                if mesh.metres_per_unit > 0:
                    UsdGeom.SetStageMetersPerUnit(stage, mesh.metres_per_unit)
                stage.SetDefaultPrim(UsdGeom.Xform.Define(stage, "/Groom").GetPrim())
                write_cage(stage, mesh)
                stage.GetRootLayer().Save()
                del stage
                os.replace(temporary, a.target)
            except BaseException:
                if os.path.exists(temporary):
                    os.remove(temporary)
                raise
        else:
            read_cage(a.source, a.prim).save(a.target)
    except (OSError, ValueError, RuntimeError) as e:
        print(f"hairmesh.usd: {e}", file=sys.stderr)
        return 1
    print(f"wrote {a.target}")
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(main())

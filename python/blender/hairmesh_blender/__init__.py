# SPDX-License-Identifier: Apache-2.0
"""Blender add-on for libhairmesh (docs/exchange.md): import a .hmesh as a cage mesh with its
layers, grow strands into a hair Curves object on the scalp with a libhairmesh style, and
write the edited cage back to .hmesh.

The cage is one Blender mesh holding every face of the hair mesh; its integer face attributes
``hm_bundle`` and ``hm_layer`` and vertex attributes ``hm_layer`` and ``hm_parent`` keep the
bundle structure, and a vertex group ``layer_K`` per layer lets an artist select a layer.
Blender stores positions as float32, so a cage written back equals the source within float32
rounding. Moving vertices is the supported edit; a topology edit in Blender is refused on
write-back with the mesh's own validation message. Needs the ``hairmesh`` Python package in
Blender's Python.
"""

bl_info = {
    "name": "libhairmesh",
    "author": "libhairmesh",
    "version": (0, 1, 0),
    "blender": (4, 2, 0),
    "location": "File > Import/Export > Hair mesh (.hmesh); Object > Grow libhairmesh strands",
    "description": "Hair-mesh cages (Yuksel et al. 2009) in and out, strands as hair curves",
    "category": "Import-Export",
}

import numpy as np

try:  # Blender's side; the module still imports without it for documentation tools.
    import bpy
    from bpy.props import FloatProperty, IntProperty, StringProperty
    from bpy_extras.io_utils import ExportHelper, ImportHelper
except ImportError:  # pragma: no cover
    bpy = None


def _hairmesh():
    import hairmesh
    return hairmesh


# --- the cage ------------------------------------------------------------------------------

def cage_from_mesh(mesh, name="HairMeshCage"):
    """A Blender mesh object of the whole hair mesh, linked into the scene's collection."""
    a = mesh.to_arrays()
    pos = np.asarray(a["positions"], np.float64)
    arity = np.asarray(a["bundle_arity"])
    tips = np.asarray(a["bundle_tip"])
    corners = np.asarray(a["corners"])
    faces, face_bundle, face_layer = [], [], []
    c = 0
    for b in range(len(arity)):
        for k in range(int(tips[b]) + 1):
            faces.append(corners[c:c + arity[b]].tolist())
            c += int(arity[b])
            face_bundle.append(b)
            face_layer.append(k)
    me = bpy.data.meshes.new(name)
    me.from_pydata(pos.tolist(), [], faces)
    me.update()
    layers = np.asarray(mesh.vertex_layer, np.int32)
    for attr, domain, values in (("hm_bundle", "FACE", face_bundle),
                                 ("hm_layer", "FACE", face_layer)):
        me.attributes.new(name=attr, type="INT", domain=domain).data.foreach_set(
            "value", np.asarray(values, np.int32))
    me.attributes.new(name="hm_vertex_layer", type="INT", domain="POINT").data.foreach_set(
        "value", layers)
    me.attributes.new(name="hm_parent", type="INT", domain="POINT").data.foreach_set(
        "value", np.asarray(mesh.vertex_parent, np.int32))
    obj = bpy.data.objects.new(name, me)
    obj["hm_units"] = mesh.units
    if mesh.group_names:
        obj["hm_group_names"] = list(mesh.group_names)
        obj["hm_bundle_groups"] = [int(g) for g in mesh.bundle_groups]
    for k in range(mesh.layer_count):
        vg = obj.vertex_groups.new(name=f"layer_{k}")
        vg.add(np.nonzero(layers == k)[0].tolist(), 1.0, "REPLACE")
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _attribute(me, name, domain, count):
    attr = me.attributes.get(name)
    if attr is None or attr.domain != domain or attr.data_type != "INT":
        raise ValueError(f"{me.name}: the cage attribute {name} ({domain}) is missing: was "
                         "this mesh imported as a libhairmesh cage?")
    out = np.zeros(count, np.int32)
    attr.data.foreach_get("value", out)
    return out


def mesh_from_cage(obj):
    """The HairMesh of a cage object (positions as Blender holds them, float32), validated."""
    hm = _hairmesh()
    me = obj.data
    nv, nf = len(me.vertices), len(me.polygons)
    co = np.zeros(nv * 3, np.float32)
    me.vertices.foreach_get("co", co)
    bundle = _attribute(me, "hm_bundle", "FACE", nf)
    layer = _attribute(me, "hm_layer", "FACE", nf)
    parents = _attribute(me, "hm_parent", "POINT", nv)
    order = np.lexsort((layer, bundle))  # faces bundle by bundle, layer by layer
    bundles = int(bundle.max()) + 1 if nf else 0
    arity = np.zeros(bundles, np.int32)
    tip = np.full(bundles, -1, np.int32)
    corners = []
    for f in order:
        p = me.polygons[int(f)]
        b, k = int(bundle[f]), int(layer[f])
        if k != tip[b] + 1:
            raise ValueError(f"{obj.name}: bundle {b} has no face on layer {tip[b] + 1}")
        tip[b] = k
        if k == 0:
            arity[b] = p.loop_total
        elif p.loop_total != arity[b]:
            raise ValueError(f"{obj.name}: a face of bundle {b} has {p.loop_total} corners, "
                             f"its root face {arity[b]}")
        corners.extend(p.vertices)
    mesh = hm.HairMesh.from_arrays(co.reshape(-1, 3).astype(np.float64), parents, arity, tip,
                                   np.asarray(corners, np.int32))
    if "hm_units" in obj:
        mesh.units = str(obj["hm_units"])
    if "hm_group_names" in obj:
        mesh.set_groups([str(n) for n in obj["hm_group_names"]],
                        np.asarray(list(obj["hm_bundle_groups"]), np.int32))
    return mesh


# --- strands -------------------------------------------------------------------------------

def scalp_object(mesh, name="HairMeshScalp"):
    """The root layer as its own mesh object: the surface the hair curves sit on."""
    a = mesh.to_arrays()
    arity = np.asarray(a["bundle_arity"])
    tips = np.asarray(a["bundle_tip"])
    corners = np.asarray(a["corners"])
    faces, c = [], 0
    for b in range(len(arity)):
        faces.append(corners[c:c + arity[b]].tolist())
        c += int(arity[b]) * (int(tips[b]) + 1)
    me = bpy.data.meshes.new(name)
    me.from_pydata(np.asarray(a["positions"]).tolist(), [], faces)
    me.update()
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def curves_from_strands(strands, name="HairMeshStrands", surface=None):
    """A hair Curves object (Blender's CSR curves) with positions and radii (widths / 2)."""
    offsets = np.asarray(strands.offsets)
    curves = bpy.data.hair_curves.new(name)
    curves.add_curves(np.diff(offsets).tolist())
    curves.position_data.foreach_set("vector", np.asarray(strands.points, np.float32).ravel())
    radius = curves.attributes.get("radius") or curves.attributes.new("radius", "FLOAT", "POINT")
    radius.data.foreach_set("value", 0.5 * np.asarray(strands.widths, np.float32))
    obj = bpy.data.objects.new(name, curves)
    if surface is not None:
        curves.surface = surface
    bpy.context.scene.collection.objects.link(obj)
    return obj


def grow_on_cage(obj, count=1000, seed=1, points_per_strand=8, style=None):
    """Grow strands through the cage object's current shape (with a libhairmesh style: a
    file name or a dict), into a Curves object on a scalp object."""
    hm = _hairmesh()
    mesh = mesh_from_cage(obj)
    if isinstance(style, str) and style:
        style = hm.Style.load(style)
    elif isinstance(style, dict):
        style = hm.Style(style)
    else:
        style = None
    strands = mesh.grow(count=count, seed=seed, points_per_strand=points_per_strand, style=style)
    scalp = scalp_object(mesh, obj.name + "_scalp")
    return curves_from_strands(strands, obj.name + "_hair", surface=scalp), strands


# --- operators -----------------------------------------------------------------------------

if bpy is not None:
    class HAIRMESH_OT_import_cage(bpy.types.Operator, ImportHelper):
        """Import a libhairmesh .hmesh as a cage mesh with its layers"""
        bl_idname = "hairmesh.import_cage"
        bl_label = "Import hair mesh (.hmesh)"
        filename_ext = ".hmesh"
        filter_glob: StringProperty(default="*.hmesh", options={"HIDDEN"})

        def execute(self, context):
            try:
                obj = cage_from_mesh(_hairmesh().HairMesh.load(self.filepath))
            except Exception as e:  # the library's message, in Blender's report
                self.report({"ERROR"}, str(e))
                return {"CANCELLED"}
            context.view_layer.objects.active = obj
            return {"FINISHED"}

    class HAIRMESH_OT_export_cage(bpy.types.Operator, ExportHelper):
        """Write the active cage mesh back to a .hmesh file"""
        bl_idname = "hairmesh.export_cage"
        bl_label = "Export hair mesh (.hmesh)"
        filename_ext = ".hmesh"
        filter_glob: StringProperty(default="*.hmesh", options={"HIDDEN"})

        def execute(self, context):
            try:
                mesh_from_cage(context.active_object).save(self.filepath)
            except Exception as e:
                self.report({"ERROR"}, str(e))
                return {"CANCELLED"}
            return {"FINISHED"}

    class HAIRMESH_OT_grow(bpy.types.Operator):
        """Grow libhairmesh strands through the active cage into a hair Curves object"""
        bl_idname = "hairmesh.grow"
        bl_label = "Grow libhairmesh strands"
        bl_options = {"REGISTER", "UNDO"}
        count: IntProperty(name="Strands", default=1000, min=1, max=10_000_000)
        seed: IntProperty(name="Seed", default=1, min=0)
        points_per_strand: IntProperty(name="Points a strand", default=8, min=2, max=65536)
        style: StringProperty(name="Style file", default="", subtype="FILE_PATH")
        width_scale: FloatProperty(name="Unused", default=1.0, options={"HIDDEN"})

        def execute(self, context):
            try:
                grow_on_cage(context.active_object, self.count, self.seed,
                             self.points_per_strand, self.style or None)
            except Exception as e:
                self.report({"ERROR"}, str(e))
                return {"CANCELLED"}
            return {"FINISHED"}

    def _menu_import(self, context):
        self.layout.operator(HAIRMESH_OT_import_cage.bl_idname, text="Hair mesh (.hmesh)")

    def _menu_export(self, context):
        self.layout.operator(HAIRMESH_OT_export_cage.bl_idname, text="Hair mesh (.hmesh)")

    def _menu_object(self, context):
        self.layout.operator(HAIRMESH_OT_grow.bl_idname)

    _CLASSES = (HAIRMESH_OT_import_cage, HAIRMESH_OT_export_cage, HAIRMESH_OT_grow)
    _MENUS = (("TOPBAR_MT_file_import", _menu_import), ("TOPBAR_MT_file_export", _menu_export),
              ("VIEW3D_MT_object", _menu_object))


def register():
    for cls in _CLASSES:
        bpy.utils.register_class(cls)
    for menu, fn in _MENUS:
        getattr(bpy.types, menu).append(fn)


def unregister():
    for menu, fn in reversed(_MENUS):
        getattr(bpy.types, menu).remove(fn)
    for cls in reversed(_CLASSES):
        bpy.utils.unregister_class(cls)

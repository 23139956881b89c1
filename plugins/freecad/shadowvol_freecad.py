# shadowvol FreeCAD plugin: the commands as plain functions (FreeCAD's Python console, macros,
# freecadcmd) and their GUI wrappers (InitGui.py). The work is the `shadowvol` Python module
# (python/shadowvol_module.cpp: the command's own code in-process); shapes travel as BREP text
# (Part.Shape.exportBrepToString / importBrepFromString), so nothing of FreeCAD's OpenCASCADE
# objects is shared with the module.
#
#   import shadowvol_freecad as sv
#   vol = sv.shadow_volume(obj, "dir:-1,-0.3,-0.5")       # Part::Feature, one face per shadow surface
#   acc = sv.accessibility(obj, (0.05, 0.03, -1))         # split part, faces coloured by class
#   img = sv.render_with_shadows(obj, "dir:-1,-0.3,-0.5", path="/tmp/r.png", size=(500, 350))
#
# `obj` is a document object with a Shape, a Part.Shape, an object's Name or Label in the active
# document, or None for the GUI selection. Failures raise: SelectionError for a bad selection,
# shadowvol.Error with the command's own message otherwise; each is also printed with
# FreeCAD.Console.PrintError. The GUI commands catch everything and show it in a message box.
import json
import os
import tempfile

import FreeCAD
import Part

import shadowvol

# Default light of the GUI command: from above, slanted (as the benchmarks' real parts).
DEFAULT_LIGHT = "dir:-0.3,-0.5,-0.8"
# Default image size of the GUI render (pixels).
DEFAULT_RENDER_SIZE = (800, 600)
# Camera distance of the GUI render from the model's centre, in bounding-box diagonals.
RENDER_EYE_DISTANCE = 2.2


class SelectionError(ValueError):
    """The selection (or the object given) is not one object with a shape that has faces."""


def _report(error):
    text = str(error)
    if not text.startswith("shadowvol:"):
        text = "shadowvol: " + text
    FreeCAD.Console.PrintError(text + "\n")


def _selected_object():
    try:
        import FreeCADGui
        sel = FreeCADGui.Selection.getSelection()
    except Exception:  # headless: no GUI selection
        sel = []
    if len(sel) != 1:
        raise SelectionError("select exactly one object with a shape (%d selected)" % len(sel))
    return sel[0]


def _resolve(obj):
    """(document object or None, Part.Shape, label) for obj (see the file comment)."""
    if obj is None:
        obj = _selected_object()
    if isinstance(obj, str):
        doc = FreeCAD.ActiveDocument
        found = None
        if doc is not None:
            found = doc.getObject(obj) or next(iter(doc.getObjectsByLabel(obj)), None)
        if found is None:
            raise SelectionError("no object named '%s' in the active document" % obj)
        obj = found
    if isinstance(obj, Part.Shape):
        shape, label, source = obj, "shape", None
    else:
        shape = getattr(obj, "Shape", None)
        label, source = getattr(obj, "Label", "object"), obj
        if not isinstance(shape, Part.Shape):
            raise SelectionError("'%s' has no shape" % label)
    if shape.isNull() or len(shape.Faces) == 0:
        raise SelectionError("'%s' has no face" % label)
    return source, shape, label


def _file_stem(label):
    stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in label)
    return stem or "model"


def _guarded(function):
    """Print a failure to the report view, then raise it again (console and macros see it)."""
    def run(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except Exception as e:
            _report(e)
            raise
    run.__name__, run.__doc__ = function.__name__, function.__doc__
    return run


def _shape_from_brep(text):
    shape = Part.Shape()
    shape.importBrepFromString(text)
    return shape


def _add_string_property(obj, name, value, doc):
    if name not in obj.PropertiesList:
        obj.addProperty("App::PropertyString", name, "shadowvol", doc)
    setattr(obj, name, value)


def _add_list_property(obj, name, values, doc):
    if name not in obj.PropertiesList:
        obj.addProperty("App::PropertyStringList", name, "shadowvol", doc)
    setattr(obj, name, list(values))


def _add_float_property(obj, name, value, doc):
    if name not in obj.PropertiesList:
        obj.addProperty("App::PropertyFloat", name, "shadowvol", doc)
    setattr(obj, name, float(value))


def _document(source):
    doc = source.Document if source is not None else FreeCAD.ActiveDocument
    return doc if doc is not None else FreeCAD.newDocument("shadowvol")


@_guarded
def shadow_volume(obj=None, light=DEFAULT_LIGHT, **options):
    """Shadow volume from a light: a Part::Feature holding one face per shadow surface (the
    `shadowvol volume` output; names in its FaceNames property, in Shape.Faces order).
    light: 'dir:X,Y,Z' (the direction the light travels), 'point:X,Y,Z', or a direction.
    options: tol, threads, face_timeout, clip_box (as shadowvol.volume)."""
    source, shape, label = _resolve(obj)
    result = shadowvol.volume(shape, light, name=_file_stem(label), **options)
    faces, names = [], []
    for entry in result["lights"]:
        faces.extend(_shape_from_brep(entry["brep"]).Faces)
        names.extend(entry["faces"])
    doc = _document(source)
    out = doc.addObject("Part::Feature", "ShadowVolume")
    out.Label = "Shadow volume of " + label
    out.Shape = Part.makeCompound(faces)
    _add_list_property(out, "FaceNames", names, "Shadow surface names (shadowvol volume), per face")
    _add_string_property(out, "Light", ";".join(l["spec"] for l in result["report"]["lights"]), "Light specs")
    _add_string_property(out, "Report", json.dumps(result["report"]), "The shadowvol volume report (JSON)")
    if FreeCAD.GuiUp:
        out.ViewObject.Transparency = 60
        out.ViewObject.ShapeColor = (0.25, 0.45, 0.9)
    doc.recompute()
    for w in result["warnings"]:
        FreeCAD.Console.PrintWarning(w + "\n")
    return out


@_guarded
def accessibility(obj=None, direction=(0, 0, -1), mould=False, **options):
    """Accessibility from a direction (the direction the tool travels): the part split along the
    exact region boundaries, each face classified like `shadowvol access` (FaceClasses,
    FaceColors; accessible green, shadowed red, back-facing grey; with mould=True the mould
    classes), coloured in the GUI through ViewObject.DiffuseColor; the parting lines as a second
    object. options: tol, threads, face_timeout, search."""
    source, shape, label = _resolve(obj)
    result = shadowvol.access(shape, direction, mould=mould, name=_file_stem(label), **options)
    part = result["part"]
    split = _shape_from_brep(part["brep"])
    if len(split.Faces) != len(part["classes"]):
        raise shadowvol.Error("shadowvol: %s: the split part has %d faces, the command named %d"
                              % (label, len(split.Faces), len(part["classes"])))
    doc = _document(source)
    out = doc.addObject("Part::Feature", "Accessibility")
    out.Label = "Accessibility of " + label
    out.Shape = split
    colors = [tuple(c) if c is not None else (0.8, 0.8, 0.8) for c in part["face_colors"]]
    report = result["report"]
    _add_list_property(out, "FaceClasses", part["classes"], "Class of each face (shadowvol access)")
    _add_list_property(out, "FaceColors", ["%g,%g,%g" % c for c in colors], "RGB of each face's class")
    _add_string_property(out, "Direction", ",".join("%.17g" % x for x in report["direction"]), "Direction of access")
    _add_float_property(out, "AccessibleArea", report["accessible_area"], "Accessible area")
    _add_float_property(out, "TotalArea", report["total_area"], "Total area")
    _add_string_property(out, "Report", json.dumps(report), "The shadowvol access report (JSON)")
    if FreeCAD.GuiUp:
        out.ViewObject.DiffuseColor = colors
        if source is not None and hasattr(source, "ViewObject"):
            source.ViewObject.Visibility = False
    lines = [e for pl in result["parting_lines"] for e in _shape_from_brep(pl["brep"]).Edges]
    if lines:
        pl = doc.addObject("Part::Feature", "PartingLines")
        pl.Label = "Parting lines of " + label
        pl.Shape = Part.makeCompound(lines)
        if FreeCAD.GuiUp:
            pl.ViewObject.LineColor = (0.1, 0.1, 0.1)
            pl.ViewObject.LineWidth = 3
    doc.recompute()
    for w in result["warnings"]:
        FreeCAD.Console.PrintWarning(w + "\n")
    return out


@_guarded
def render_with_shadows(obj=None, light=DEFAULT_LIGHT, path=None, **options):
    """Render with shadows (`shadowvol render`): writes the PNG to path (default: a temporary
    file) and returns shadowvol.render's dict with 'path' added. options: size, eye, target, up,
    fov, scene, shadow_mask, no_shadows, pixel_tol, tol, threads, face_timeout. With shadow_mask
    the result's 'shadow_mask' is a PNG whose pixels are 0 (no surface), 255 (surface lit by every
    light) or 100 (surface in the shadow of at least one light)."""
    source, shape, label = _resolve(obj)
    if options.get("scene") and light == DEFAULT_LIGHT:
        light = None  # the scene's lights
    result = shadowvol.render(shape, light, name=_file_stem(label), **options)
    if path is None:
        fd, path = tempfile.mkstemp(prefix="shadowvol-", suffix=".png")
        os.close(fd)
    with open(path, "wb") as f:
        f.write(result["png"])
    result["path"] = path
    for w in result["warnings"]:
        FreeCAD.Console.PrintWarning(w + "\n")
    FreeCAD.Console.PrintMessage("shadowvol: %s rendered to %s (%dx%d)\n" % (label, path, result["width"], result["height"]))
    return result


def view_camera(shape):
    """eye, target, up of the active 3D view looking at shape (GUI), or None."""
    try:
        import FreeCADGui
        view = FreeCADGui.ActiveDocument.ActiveView
        d = view.getViewDirection()
        box = shape.BoundBox
        c = box.Center
        dist = RENDER_EYE_DISTANCE * box.DiagonalLength
        eye = (c.x - d.x * dist, c.y - d.y * dist, c.z - d.z * dist)
        up = view.getCameraOrientation().multVec(FreeCAD.Vector(0, 1, 0))
        return eye, (c.x, c.y, c.z), (up.x, up.y, up.z)
    except Exception:
        return None

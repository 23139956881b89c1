# shadowvol FreeCAD plugin, GUI part: the three commands on the selected object (registered
# when the ShadowVol workbench is first activated; InitGui.py imports this module then, as
# FreeCAD runs InitGui.py itself in a namespace its later callbacks do not see). Every command
# catches everything it raises and shows it in a message box (and the report view): a bad
# selection or a failed computation never ends FreeCAD.
import FreeCAD
import FreeCADGui


def _message(title, text, error=True):
    from PySide import QtGui
    box = QtGui.QMessageBox.critical if error else QtGui.QMessageBox.information
    box(FreeCADGui.getMainWindow(), title, text)


def _ask(title, label, default):
    from PySide import QtGui
    text, ok = QtGui.QInputDialog.getText(FreeCADGui.getMainWindow(), title, label, text=default)
    return text.strip() if ok else None


class _Cancelled(Exception):
    """Raised by the progress callback when Cancel is pressed: the module then stops the call at
    its next check and raises it again (nothing is added to the document)."""


def _progress(title):
    """A progress dialog with a Cancel button and the `progress=` callback that drives it (called
    by the shadowvol module on this thread, in order, while the work runs on its own)."""
    from PySide import QtGui
    dialog = QtGui.QProgressDialog(title, "Cancel", 0, 0, FreeCADGui.getMainWindow())
    dialog.setWindowTitle("shadowvol")
    dialog.setMinimumDuration(300)

    def progress(stage, done, total):
        dialog.setLabelText("%s: %s %d/%d" % (title, stage, done, total))
        dialog.setMaximum(total)
        dialog.setValue(done)
        QtGui.QApplication.processEvents()
        if dialog.wasCanceled():
            raise _Cancelled(title + ": cancelled")
    return dialog, progress


def _run(title, action):
    dialog = None
    try:
        import shadowvol_freecad  # noqa: F401 (import errors are shown like any other)
        dialog, progress = _progress(title)
        action(progress)
    except _Cancelled:
        FreeCAD.Console.PrintMessage("shadowvol: %s: cancelled\n" % title)
    except Exception as e:  # shown, never propagated into FreeCAD's event loop
        FreeCAD.Console.PrintError("shadowvol: %s: %s\n" % (title, e))
        _message("shadowvol: " + title, str(e))
    finally:
        if dialog is not None:
            dialog.close()


def _view_direction():
    try:
        d = FreeCADGui.ActiveDocument.ActiveView.getViewDirection()
        return "%.6g,%.6g,%.6g" % (d.x, d.y, d.z)
    except Exception:
        return "0,0,-1"


class _ShadowVolumeCommand:
    def GetResources(self):
        return {"MenuText": "Shadow volume from light",
                "ToolTip": "Shadow surfaces of the selected shape for a light (shadowvol volume)"}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None

    def Activated(self):
        def action(progress):
            import shadowvol_freecad as sv
            sv._resolve(None)  # selection first: no question for a bad selection
            light = _ask("Shadow volume from light", "Light (dir:X,Y,Z travels along X,Y,Z; point:X,Y,Z):", sv.DEFAULT_LIGHT)
            if light:
                sv.shadow_volume(None, light, progress=progress)
        _run("Shadow volume from light", action)


class _AccessibilityCommand:
    def GetResources(self):
        return {"MenuText": "Accessibility from direction",
                "ToolTip": "Split the selected shape into accessible (green) and inaccessible (red) regions "
                           "for a tool travelling along a direction (shadowvol access)"}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None

    def Activated(self):
        def action(progress):
            import shadowvol_freecad as sv
            sv._resolve(None)
            d = _ask("Accessibility from direction", "Direction the tool travels X,Y,Z (default: the view's):",
                     _view_direction())
            if d:
                sv.accessibility(None, d, progress=progress)
        _run("Accessibility from direction", action)


class _RenderCommand:
    def GetResources(self):
        return {"MenuText": "Render with shadows",
                "ToolTip": "Render the selected shape from the current view with exact hard shadows (shadowvol render)"}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None

    def Activated(self):
        def action(progress):
            import shadowvol_freecad as sv
            _, shape, _ = sv._resolve(None)
            light = _ask("Render with shadows", "Light (dir:X,Y,Z or point:X,Y,Z):", sv.DEFAULT_LIGHT)
            if not light:
                return
            camera = sv.view_camera(shape)
            options = {"size": sv.DEFAULT_RENDER_SIZE, "progress": progress}
            if camera is not None:
                options.update(eye=camera[0], target=camera[1], up=camera[2])
            result = sv.render_with_shadows(None, light, **options)
            _show_image(result["path"])
        _run("Render with shadows", action)


def _show_image(path):
    from PySide import QtGui
    dialog = QtGui.QDialog(FreeCADGui.getMainWindow())
    dialog.setWindowTitle("shadowvol render: " + path)
    layout = QtGui.QVBoxLayout(dialog)
    label = QtGui.QLabel()
    label.setPixmap(QtGui.QPixmap(path))
    layout.addWidget(label)
    dialog.show()



COMMANDS = ["ShadowVol_ShadowVolume", "ShadowVol_Accessibility", "ShadowVol_Render"]
FreeCADGui.addCommand("ShadowVol_ShadowVolume", _ShadowVolumeCommand())
FreeCADGui.addCommand("ShadowVol_Accessibility", _AccessibilityCommand())
FreeCADGui.addCommand("ShadowVol_Render", _RenderCommand())

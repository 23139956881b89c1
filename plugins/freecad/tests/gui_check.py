# The plugin's GUI commands in a real FreeCAD window (run by scripts/freecad_picture.sh under
# Xvfb; not a ctest: CI has no X server). A timer answers the commands' dialogs: each command
# once with the part selected (the default light, the direction asked), once with nothing
# selected and once with a zero direction (a message box each, FreeCAD goes on). Then the
# coloured part is saved as a picture. Ends with exit code 1 on any failure.
# Environment: SV_PART (STEP file), SV_DIR (the access direction, X,Y,Z), SV_OUT (PNG), SV_LOG.
import os
import traceback

import FreeCAD
import FreeCADGui
import Part

# Picture size (pixels) and how often the timer looks for dialogs (ms).
PICTURE_SIZE = (640, 440)
DIALOG_POLL_MS = 200

log = open(os.environ["SV_LOG"], "w")


def say(text):
    log.write("gui_check: " + text + "\n")
    log.flush()


def expect(condition, what):
    if not condition:
        raise AssertionError(what)
    say("ok: " + what)


def main():
    from PySide import QtCore, QtGui
    FreeCADGui.activateWorkbench("ShadowVolWorkbench")
    expect(FreeCADGui.activeWorkbench().name() == "ShadowVolWorkbench", "the ShadowVol workbench activates")
    doc = FreeCAD.newDocument("gui_check")
    part = doc.addObject("Part::Feature", os.path.splitext(os.path.basename(os.environ["SV_PART"]))[0])
    part.Shape = Part.read(os.environ["SV_PART"])
    doc.recompute()

    answer = {"text": None}
    boxes, images = [], []

    def close_dialogs():
        for w in QtGui.QApplication.topLevelWidgets():
            if not w.isVisible():
                continue
            if isinstance(w, QtGui.QMessageBox):
                boxes.append(w.text())
                w.done(0)
            elif isinstance(w, QtGui.QInputDialog):
                if answer["text"] is not None:
                    w.setTextValue(answer["text"])
                w.done(1)
            elif isinstance(w, QtGui.QDialog) and w.windowTitle().startswith("shadowvol render"):
                images.append(w.windowTitle())
                w.done(0)

    timer = QtCore.QTimer()
    timer.timeout.connect(close_dialogs)
    timer.start(DIALOG_POLL_MS)

    def run(command, selected, text=None):
        del boxes[:]
        answer["text"] = text
        FreeCADGui.Selection.clearSelection()
        if selected is not None:
            FreeCADGui.Selection.addSelection(selected)
        before = set(o.Name for o in doc.Objects)
        FreeCADGui.runCommand(command)
        for _ in range(20):  # let the timer close a dialog opened last (the render's)
            QtGui.QApplication.processEvents()
            QtCore.QThread.msleep(DIALOG_POLL_MS // 4)
        return [doc.getObject(n) for n in set(o.Name for o in doc.Objects) - before]

    for command in ("ShadowVol_ShadowVolume", "ShadowVol_Accessibility", "ShadowVol_Render"):
        run(command, None)
        expect(boxes and "select exactly one object" in boxes[0], "%s without a selection: a message box (%s)" % (command, boxes))
    run("ShadowVol_Accessibility", part, "0,0,0")
    expect(boxes == ["shadowvol: --dir '0,0,0': zero-length direction"], "a zero direction: the command's message (%s)" % boxes)
    run("ShadowVol_ShadowVolume", part, "lamp:1,2,3")
    expect(len(boxes) == 1 and "expected 'dir:X,Y,Z' or 'point:X,Y,Z'" in boxes[0], "a bad light: the command's message (%s)" % boxes)

    new = run("ShadowVol_ShadowVolume", part)
    expect(len(new) == 1 and len(new[0].Shape.Faces) > 0 and not boxes, "Shadow volume from light: %d faces" % len(new[0].Shape.Faces))
    doc.removeObject(new[0].Name)
    del images[:]
    run("ShadowVol_Render", part)
    expect(len(images) == 1 and not boxes, "Render with shadows: the image is shown (%s)" % images)

    new = run("ShadowVol_Accessibility", part, os.environ["SV_DIR"])
    acc = [o for o in new if o.Name.startswith("Accessibility")]
    expect(len(acc) == 1 and not boxes, "Accessibility from direction: one result object")
    acc = acc[0]
    colors = acc.ViewObject.DiffuseColor
    expect(len(colors) == len(acc.Shape.Faces) == len(acc.FaceClasses), "one colour per face (%d)" % len(colors))
    green = [c[1] > c[0] and c[1] > c[2] for cls, c in zip(acc.FaceClasses, colors) if cls == "accessible"]
    red = [c[0] > c[1] and c[0] > c[2] for cls, c in zip(acc.FaceClasses, colors) if cls in ("shadowed", "undercut")]
    expect(green and red and all(green) and all(red),
           "the %d accessible faces are green, the %d inaccessible (shadowed) ones red" % (len(green), len(red)))
    timer.stop()

    FreeCADGui.Selection.clearSelection()
    view = FreeCADGui.ActiveDocument.ActiveView
    view.viewIsometric()
    view.fitAll()
    view.saveImage(os.environ["SV_OUT"], PICTURE_SIZE[0], PICTURE_SIZE[1], "White")
    say("picture " + os.environ["SV_OUT"])


status = 1
try:
    main()
    say("done")
    status = 0
except Exception:
    say("FAIL\n" + traceback.format_exc())
log.close()
os._exit(status)

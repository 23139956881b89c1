# shadowvol FreeCAD plugin: the ShadowVol workbench. Its commands live in shadowvol_freecad_gui
# (imported when the workbench is activated), the plain functions in shadowvol_freecad.


class ShadowVolWorkbench(Workbench):  # noqa: F821 (FreeCAD's InitGui namespace)
    MenuText = "ShadowVol"
    ToolTip = "Shadow volumes, accessibility and shadowed renders of the selected shape (shadowvol)"

    def Initialize(self):
        import shadowvol_freecad_gui
        self.appendToolbar("ShadowVol", shadowvol_freecad_gui.COMMANDS)
        self.appendMenu("ShadowVol", shadowvol_freecad_gui.COMMANDS)

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(ShadowVolWorkbench())  # noqa: F821

# shadowvol FreeCAD plugin, loaded by FreeCAD (GUI and freecadcmd) from its Mod folder. The
# commands are plain functions of shadowvol_freecad (this folder is on sys.path); the compiled
# module `shadowvol` is linked into this folder by scripts/install_freecad_plugin.sh.
import FreeCAD

FreeCAD.Console.PrintLog("shadowvol plugin: loaded (import shadowvol_freecad)\n")

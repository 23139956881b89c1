# The FreeCAD plugin end to end (label "freecad"; Release pass only): freecadcmd, headless, with
# the plugin installed into a fresh HOME by scripts/install_freecad_plugin.sh, runs
# freecad_plugin_test.py: each command on the samples against the `shadowvol` command's own
# reports for the same files. Needs freecadcmd (Debian: freecad); without it the test is not
# registered.
find_program(SV_FREECADCMD freecadcmd)
if(NOT SV_FREECADCMD)
  message(STATUS "shadowvol: freecadcmd not found, the FreeCAD plugin test is not registered")
  return()
endif()
add_test(NAME freecad.plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_freecad_test.sh
          ${SV_FREECADCMD} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} $<TARGET_FILE:shadowvol> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(freecad.plugin PROPERTIES LABELS "freecad" TIMEOUT 600)

# The Python package `shadowvol`: the compiled module (pybind11, shadowvol_module.cpp: the
# commands of sv::cli as functions) as shadowvol/shadowvol*.so, re-exported by
# shadowvol/__init__.py, and shadowvol/batch.py (the batch over a part library, docs/batch.md).
# Built into ${CMAKE_BINARY_DIR}/python/shadowvol/ (PYTHONPATH=${CMAKE_BINARY_DIR}/python), where
# the FreeCAD plugin's installer (scripts/install_freecad_plugin.sh) and its test find it.
pybind11_add_module(sv_python MODULE shadowvol_module.cpp)
set_target_properties(sv_python PROPERTIES
  OUTPUT_NAME shadowvol
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/shadowvol)
set(SV_PYTHON_SOURCES shadowvol/__init__.py shadowvol/batch.py)
foreach(f ${SV_PYTHON_SOURCES})
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/${f} COPYONLY)
endforeach()
target_compile_definitions(sv_python PRIVATE SV_VERSION="${PROJECT_VERSION}")
target_link_libraries(sv_python PRIVATE sv::cli sv_warnings)
# Installed into the interpreter's site-packages below the install prefix (the path of its
# posix_prefix scheme, e.g. lib/python3.11/site-packages, as `pip install --prefix` uses).
execute_process(COMMAND ${Python3_EXECUTABLE} -c
                  "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'))"
                OUTPUT_VARIABLE SV_PYTHON_SITE_DEFAULT OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SV_PYTHON_INSTALL_DIR "${SV_PYTHON_SITE_DEFAULT}" CACHE STRING "Where the Python module is installed, relative to the prefix")
install(TARGETS sv_python LIBRARY DESTINATION ${SV_PYTHON_INSTALL_DIR}/shadowvol)
install(FILES ${SV_PYTHON_SOURCES} DESTINATION ${SV_PYTHON_INSTALL_DIR}/shadowvol)
include(GNUInstallDirs)
# shadowvol-batch: `python3 -m shadowvol.batch` with the installed package on its path.
configure_file(shadowvol-batch.in ${CMAKE_BINARY_DIR}/python/shadowvol-batch @ONLY)
install(PROGRAMS ${CMAKE_BINARY_DIR}/python/shadowvol-batch DESTINATION ${CMAKE_INSTALL_BINDIR})
# `shadowvol batch ...` execs it (cli/main.cpp): beside the executable once installed, this one in the build.
target_compile_definitions(shadowvol PRIVATE SV_BATCH_BUILD_SCRIPT="${CMAKE_BINARY_DIR}/python/shadowvol-batch")
# The static libraries it links go into a shared object.
set_target_properties(sv_core sv_render sv_occ sv_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The module without FreeCAD (label "python"): every way of giving a model, against the command.
if(SV_BUILD_TESTS)
  add_test(NAME python.module
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/module_test.py
            $<TARGET_FILE:shadowvol> ${CMAKE_SOURCE_DIR}/samples ${CMAKE_CURRENT_BINARY_DIR}/test_work)
  set_tests_properties(python.module PROPERTIES LABELS "python" TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  # The command functions in memory (no temporary files) against the command's own outputs.
  add_test(NAME python.dict
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/dict_api_test.py
            $<TARGET_FILE:shadowvol> ${CMAKE_SOURCE_DIR}/samples ${CMAKE_CURRENT_BINARY_DIR}/test_work_dict)
  set_tests_properties(python.dict PROPERTIES LABELS "python" TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  # timeout=, Ctrl-C and progress= on long calls (label "python").
  add_test(NAME python.cancel
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/cancel_test.py ${CMAKE_SOURCE_DIR}/samples)
  set_tests_properties(python.cancel PROPERTIES LABELS "python" TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  # The typed API (Model objects, NumPy arrays) against the command's outputs (label "python").
  add_test(NAME python.typed
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/typed_api_test.py ${CMAKE_SOURCE_DIR}/samples
            ${CMAKE_CURRENT_BINARY_DIR}/test_work_typed)
  set_tests_properties(python.typed PROPERTIES LABELS "python" TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()

# shadowvol.batch (label "batch"): a local Dask cluster of 2 worker processes on loopback, over the
# samples and the real parts (SV_SHARED_STEP_DIR), against the serial run the fixture saves.
if(SV_BUILD_TESTS)
  set(_sv_batch_work ${CMAKE_CURRENT_BINARY_DIR}/batch_work)
  foreach(mode serial cluster kill killer crash commands external inputs)
    add_test(NAME batch.${mode}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/batch_test.py
              ${mode} ${CMAKE_SOURCE_DIR}/samples ${_sv_batch_work} ${SV_SHARED_STEP_DIR} $<TARGET_FILE:shadowvol>)
    set_tests_properties(batch.${mode} PROPERTIES LABELS "batch" TIMEOUT 240 SKIP_RETURN_CODE 77
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  endforeach()
  set_tests_properties(batch.serial PROPERTIES FIXTURES_SETUP sv_batch_serial)
  set_tests_properties(batch.cluster batch.kill batch.crash batch.external PROPERTIES FIXTURES_REQUIRED sv_batch_serial)
endif()

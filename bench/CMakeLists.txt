# Benchmarks: shadowvol's silhouettes against OpenCASCADE's Contap_Contour on the same faces.
# The bench may use OCCT directly (it reads the STEP files a second time to get OCCT faces).
set(SV_BENCH_OCCT_LIBS
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKHLR TKShHealing
  TKMesh TKXSBase TKSTEPBase TKSTEP TKSTEPAttr TKSTEP209 TKXCAF TKXDESTEP TKLCAF TKCAF TKCDF)
if(NOT DEFINED SV_SHARED_STEP_DIR)
  set(SV_SHARED_STEP_DIR "${CMAKE_SOURCE_DIR}/../shared/data/step" CACHE PATH "Folder of real STEP parts")
endif()

add_executable(silhouette_bench silhouette_bench.cpp outline_oracle.cpp occt_outlines.cpp)
target_include_directories(silhouette_bench SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(silhouette_bench PRIVATE ${CMAKE_SOURCE_DIR}/occ_bridge/src ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(silhouette_bench PRIVATE sv::occ sv::core ${SV_BENCH_OCCT_LIBS} sv_warnings)
target_compile_definitions(silhouette_bench PRIVATE
  SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples"
  SV_SHARED_STEP_DIR_DEFAULT="${SV_SHARED_STEP_DIR}")

if(SV_BUILD_TESTS)
  # Smoke test: every benchmark once on small input (torus_sphere; the CLI-level part and the
  # plots too where Python is found). No timing is checked.
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(_sv_bench_quick "$<TARGET_FILE:silhouette_bench> ${CMAKE_CURRENT_BINARY_DIR}/bench-out-quick --quick")
  if(Python3_Interpreter_FOUND)
    string(APPEND _sv_bench_quick " && ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.py"
           " ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bench-out-quick --quick")
  endif()
  add_test(NAME bench.quick COMMAND sh -c "${_sv_bench_quick}")
  set_tests_properties(bench.quick PROPERTIES LABELS "bench" TIMEOUT 300)
endif()

# POV-Ray scenes of a model and its shadow surfaces (pictures; the ray-traced reference).
add_executable(sv_pov_scene pov_scene.cpp)
target_link_libraries(sv_pov_scene PRIVATE sv::occ sv::core sv_warnings)

# Instanced scenes for the scaling benchmarks (copies of a model on a grid or in a row).
add_executable(sv_instance_step instance_step.cpp)
target_include_directories(sv_instance_step SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(sv_instance_step PRIVATE ${CMAKE_SOURCE_DIR}/occ_bridge/src)
target_link_libraries(sv_instance_step PRIVATE sv::occ sv::core ${SV_BENCH_OCCT_LIBS} sv_warnings)

# The exact ray caster against IntCurvesFace_ShapeIntersector: first hits per second.
add_executable(sv_ray_bench ray_bench.cpp)
target_include_directories(sv_ray_bench SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(sv_ray_bench PRIVATE ${CMAKE_SOURCE_DIR}/occ_bridge/src ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/occ_bridge)
target_link_libraries(sv_ray_bench PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} sv_warnings)
target_compile_definitions(sv_ray_bench PRIVATE
  SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples"
  SV_SHARED_STEP_DIR_DEFAULT="${SV_SHARED_STEP_DIR}")
# The accessibility benchmark's baseline: read a STEP file and run Contap_Contour on every face
# (bench/access_bench.py times it whole-process beside `shadowvol access`).
add_executable(sv_contap_read contap_read.cpp)
target_include_directories(sv_contap_read SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(sv_contap_read PRIVATE ${SV_BENCH_OCCT_LIBS})
# The oracle of `access --search` (issue #16): the undercut of N Fibonacci pull directions one by
# one, by the tests' mesh oracle, against the direction the search chose.
add_executable(sv_search_oracle search_oracle.cpp ${CMAKE_SOURCE_DIR}/tests/access/mesh_oracle.cpp)
target_include_directories(sv_search_oracle SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(sv_search_oracle PRIVATE ${CMAKE_SOURCE_DIR}/occ_bridge/src ${CMAKE_SOURCE_DIR}/tests/access)
target_link_libraries(sv_search_oracle PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} nlohmann_json::nlohmann_json sv_warnings)
# Reading speed (issue #17): OpenCASCADE's bare STEPCAFControl_Reader read and transfer beside
# the project's read and conversion (before and after the direct conversion, 1 and N threads).
add_executable(sv_read_bench read_bench.cpp)
target_include_directories(sv_read_bench SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(sv_read_bench PRIVATE ${CMAKE_SOURCE_DIR}/occ_bridge/src)
target_link_libraries(sv_read_bench PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} sv_warnings)

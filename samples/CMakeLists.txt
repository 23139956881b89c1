# Sample scenes (pawn, torus/sphere, teapot/mug, two parts) and their generator.
# The generator links OpenCASCADE directly: it only writes the committed STEP files and scene
# presets and is no part of the solver (see samples/README.md). Teapot data: teapot_patches.inc,
# produced once by tools/extract_teapot.py; the build never needs POV-Ray.

set(SV_SAMPLES_OCCT_LIBS
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKPrim TKBO TKBool
  TKShHealing TKOffset TKFillet TKXSBase TKSTEPBase TKSTEP TKSTEPAttr TKSTEP209
  TKLCAF TKCAF TKCDF TKXCAF TKXDESTEP)

add_library(sv_samples_gen STATIC
  src/build_checks.cpp
  src/ground_slab.cpp
  src/pawn.cpp
  src/torus_sphere.cpp
  src/teapot.cpp
  src/mug.cpp
  src/parts.cpp
  src/step_export.cpp
  src/sample_set.cpp)
add_library(sv::samples_gen ALIAS sv_samples_gen)
target_include_directories(sv_samples_gen
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(sv_samples_gen SYSTEM PUBLIC ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(sv_samples_gen PUBLIC ${SV_SAMPLES_OCCT_LIBS} PRIVATE sv_warnings)

add_executable(sv_make_samples src/make_samples_main.cpp)
target_link_libraries(sv_make_samples PRIVATE sv::samples_gen sv_warnings)

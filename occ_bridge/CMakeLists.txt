# occ_bridge: the only module that sees OpenCASCADE. STEP in (readStep) and out
# (writeCurvesStep, writeSurfacesStep, writePiecesStep), BREP text to and from STEP (brep_exchange.h, for the
# Python module); OCCT is linked privately and never appears in the
# public headers.
add_library(sv_occ
  src/geom_conversion.cpp
  src/step_loading.cpp
  src/heal_screen.cpp
  src/shape_conversion.cpp
  src/pcurve_fit.cpp
  src/elementary_reparam.cpp
  src/model_cache.cpp
  src/step_reader.cpp
  src/step_writer.cpp
  src/piece_writer.cpp
  src/point_placement.cpp
  src/brep_exchange.cpp
  src/shadow_volume_file.cpp
)
add_library(sv::occ ALIAS sv_occ)

# The OpenCASCADE toolkits the bridge uses (modelling data and algorithms, healing, STEP and
# XCAF data exchange, OCAF documents).
set(SV_OCC_LIBRARIES
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKPrim TKBO
  TKShHealing TKBool TKXSBase TKSTEPBase TKSTEP TKSTEPAttr TKSTEP209 TKXCAF TKXDESTEP
  TKLCAF TKCAF TKCDF TKV3d TKService
  CACHE INTERNAL "OpenCASCADE toolkits linked by sv::occ")

target_include_directories(sv_occ
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(sv_occ SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
# OCC_CATCH_SIGNALS turns signals inside OpenCASCADE into exceptions (src/occt_signals.h).
target_compile_definitions(sv_occ PRIVATE OCC_CONVERT_SIGNALS)
target_link_libraries(sv_occ
  PUBLIC sv::core
  PRIVATE ${SV_OCC_LIBRARIES} sv_warnings)

add_library(sv_core
  src/knots.cpp
  src/bspline_curve.cpp
  src/bspline_surface.cpp
  src/model.cpp
  src/bezier_extraction.cpp
  src/normal_field.cpp
  src/local_frame.cpp
  src/bernstein_roots.cpp
  src/zero_set.cpp
  src/curve_fit.cpp
  src/segment_bands.cpp
  src/trim.cpp
  src/edge_contours.cpp
  src/silhouette.cpp
  src/model_silhouettes.cpp
  src/contours.cpp
  src/casting.cpp
  src/shadow_volumes.cpp
  src/validation.cpp
  src/ray_caster.cpp
  src/surface_area.cpp
  src/uv_regions.cpp
  src/accessibility.cpp
  src/pull_search.cpp
  src/surface_box.cpp
  src/model_io.cpp
)
add_library(sv::core ALIAS sv_core)
target_include_directories(sv_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sv_core PUBLIC glm::glm Threads::Threads PRIVATE sv_warnings)

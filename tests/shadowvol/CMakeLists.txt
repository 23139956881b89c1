# Core tests: no OpenCASCADE here.
add_executable(sv_core_tests
  bspline_curve_test.cpp
  bspline_surface_test.cpp
  bezier_patch_test.cpp
  silhouette_test.cpp
  determinism_test.cpp
  validation_test.cpp
  ray_caster_test.cpp
  uv_regions_test.cpp
  surface_box_test.cpp
  model_io_test.cpp
  bernstein_roots_test.cpp
  casting_test.cpp
  curve_fit_test.cpp
  knots_test.cpp
  bezier_extraction_test.cpp
  segment_bands_test.cpp
  trim_test.cpp
  zero_set_test.cpp
  edge_contours_test.cpp
  normal_field_test.cpp
  model_test.cpp
  local_frame_test.cpp
  contours_test.cpp
  model_silhouettes_test.cpp
  shadow_volumes_test.cpp
)
target_link_libraries(sv_core_tests PRIVATE sv::core GTest::gtest_main sv_warnings)
gtest_discover_tests(sv_core_tests TEST_FILTER "-SilhouetteStress.*" PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)
# Seeded stress suites (1,000 random faces, extreme weights; SV_RANDOM_FACES=N sets the count):
# `ctest -L stress`, run by scripts/test.sh after the other passes (skip: --no-stress).
gtest_discover_tests(sv_core_tests TEST_FILTER "SilhouetteStress.*" TEST_PREFIX "stress." PROPERTIES LABELS "stress" TIMEOUT 1800 DISCOVERY_TIMEOUT 60)

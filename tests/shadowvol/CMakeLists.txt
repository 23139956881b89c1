# Core tests: no OpenCASCADE here.
add_executable(sv_core_tests
  bspline_curve_test.cpp
  bspline_surface_test.cpp
  bezier_patch_test.cpp
  silhouette_test.cpp
)
target_link_libraries(sv_core_tests PRIVATE sv::core GTest::gtest_main sv_warnings)
gtest_discover_tests(sv_core_tests PROPERTIES LABELS "core" DISCOVERY_TIMEOUT 60)

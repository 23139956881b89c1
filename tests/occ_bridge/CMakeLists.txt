# Bridge tests: they use OpenCASCADE directly as the oracle (and the bridge's private headers
# to reach the converted OCCT faces), so they link OCCT themselves.
add_executable(occ_bridge_tests
  test_support.cpp
  step_reader_test.cpp
  step_real_files_test.cpp
  step_bad_input_test.cpp
  step_writer_test.cpp
  shape_conversion_test.cpp
  no_occt_in_public_headers_test.cpp
  samples_read_test.cpp
  piece_writer_test.cpp
  conversion_paths_test.cpp
  heal_screen_test.cpp
)
target_include_directories(occ_bridge_tests PRIVATE ${CMAKE_SOURCE_DIR}/occ_bridge/src ${CMAKE_SOURCE_DIR}/tests)
target_include_directories(occ_bridge_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(occ_bridge_tests PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} GTest::gtest_main sv_warnings)
target_compile_definitions(occ_bridge_tests PRIVATE
  SV_SHARED_STEP_DIR_DEFAULT="${SV_SHARED_STEP_DIR}"
  SV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(occ_bridge_tests TEST_PREFIX "occ_bridge." DISCOVERY_TIMEOUT 60)
# The exact ray caster against IntCurvesFace_ShapeIntersector on the samples and real parts.
add_executable(ray_caster_occt_tests ray_caster_occt_test.cpp)
target_include_directories(ray_caster_occt_tests PRIVATE ${CMAKE_SOURCE_DIR}/occ_bridge/src ${CMAKE_SOURCE_DIR}/tests)
target_include_directories(ray_caster_occt_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(ray_caster_occt_tests PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} GTest::gtest_main sv_warnings)
target_compile_definitions(ray_caster_occt_tests PRIVATE
  SV_SHARED_STEP_DIR_DEFAULT="${SV_SHARED_STEP_DIR}"
  SV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(ray_caster_occt_tests TEST_FILTER "-*RealParts" TEST_PREFIX "occ_bridge." PROPERTIES TIMEOUT 900 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(ray_caster_occt_tests TEST_FILTER "*RealParts" TEST_PREFIX "occ_bridge." PROPERTIES LABELS "real" TIMEOUT 1800 DISCOVERY_TIMEOUT 60)

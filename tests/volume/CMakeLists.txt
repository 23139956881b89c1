# Shadow volumes (contours, casting, orientation) on shapes built with OpenCASCADE and on the
# samples; OCCT's ray intersector is the independent oracle of orientation, so these tests
# link OCCT (and the sample builders) themselves.
add_executable(volume_tests
  volume_test.cpp
  ${CMAKE_SOURCE_DIR}/tests/occ_bridge/test_support.cpp
)
target_include_directories(volume_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/occ_bridge ${CMAKE_SOURCE_DIR}/occ_bridge/src)
target_include_directories(volume_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(volume_tests PRIVATE sv::occ sv::core sv::samples_gen ${SV_OCC_LIBRARIES} GTest::gtest_main sv_warnings)
gtest_discover_tests(volume_tests TEST_PREFIX "volume." DISCOVERY_TIMEOUT 60)

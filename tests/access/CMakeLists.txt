# `shadowvol access` against an oracle of OCCT rays on area-weighted samples; output read back.
add_executable(access_tests access_test.cpp)
target_include_directories(access_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/cli ${CMAKE_SOURCE_DIR}/occ_bridge/src)
target_include_directories(access_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(access_tests PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} nlohmann_json::nlohmann_json GTest::gtest_main sv_warnings)
target_compile_definitions(access_tests PRIVATE SHADOWVOL_EXE="$<TARGET_FILE:shadowvol>"
                                                SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples"
                                                SV_SHARED_STEP_DIR="${SV_SHARED_STEP_DIR}")
add_dependencies(access_tests shadowvol)
gtest_discover_tests(access_tests TEST_PREFIX "access." PROPERTIES TIMEOUT 900 DISCOVERY_TIMEOUT 60)

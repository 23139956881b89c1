# Tests of the `shadowvol` command: they run the built executable and check exit codes and
# the one-line error messages. Inputs are generated with the bridge's STEP writer (no OCCT here)
# or taken from samples/.
add_executable(cli_tests info_test.cpp silhouettes_test.cpp)
target_link_libraries(cli_tests PRIVATE sv::occ sv::core nlohmann_json::nlohmann_json GTest::gtest_main sv_warnings)
target_compile_definitions(cli_tests PRIVATE SHADOWVOL_EXE="$<TARGET_FILE:shadowvol>"
                                             SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples")
add_dependencies(cli_tests shadowvol)
gtest_discover_tests(cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)

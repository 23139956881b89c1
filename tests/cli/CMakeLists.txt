# Tests of the `shadowvol` command: they run the built executable and check exit codes and
# the one-line error messages. Inputs are generated with the bridge's STEP writer (no OCCT here)
# or taken from samples/.
add_executable(cli_tests info_test.cpp silhouettes_test.cpp bad_input_test.cpp timeout_test.cpp
                         output_files_test.cpp render_volumes_test.cpp report_status_test.cpp cli_help_test.cpp summary_test.cpp
                         direction_syntax_test.cpp)
target_link_libraries(cli_tests PRIVATE sv::occ sv::core nlohmann_json::nlohmann_json GTest::gtest_main sv_warnings)
target_compile_definitions(cli_tests PRIVATE SHADOWVOL_EXE="$<TARGET_FILE:shadowvol>"
                                             SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples"
                                             SV_CLI_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             SV_VERSION="${PROJECT_VERSION}" SV_OCCT_VERSION="${OpenCASCADE_VERSION}")
add_dependencies(cli_tests shadowvol)
# The solving-timeout run waits for its budget to run out on purpose: 30 s in Release, 100 s
# under the sanitizers (label "slow": Release pass only; the reading timeout and the other
# limits run in both).
gtest_discover_tests(cli_tests TEST_FILTER "-CliTimeout.RunsOutWhileSolving*" TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)
gtest_discover_tests(cli_tests TEST_FILTER "CliTimeout.RunsOutWhileSolving*" TEST_PREFIX "cli." PROPERTIES LABELS "slow" DISCOVERY_TIMEOUT 60)

# Every real part of ../shared/data/step through info, silhouettes and render (label "real":
# the Release pass of scripts/test.sh runs it; `volume` has tests/volume/volume_real_files_test).
add_executable(cli_real_files_tests real_files_test.cpp)
target_include_directories(cli_real_files_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(cli_real_files_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main sv_warnings)
target_compile_definitions(cli_real_files_tests PRIVATE SHADOWVOL_EXE="$<TARGET_FILE:shadowvol>"
                                                        SV_SHARED_STEP_DIR_DEFAULT="${SV_SHARED_STEP_DIR}")
add_dependencies(cli_real_files_tests shadowvol)
gtest_discover_tests(cli_real_files_tests TEST_PREFIX "cli." PROPERTIES LABELS "real" TIMEOUT 1200 DISCOVERY_TIMEOUT 60)

# sv::cli::run on several threads at once against the same runs one after the other (issue 20).
add_executable(cli_run_concurrency_tests run_concurrency_test.cpp)
target_link_libraries(cli_run_concurrency_tests PRIVATE sv::cli GTest::gtest_main sv_warnings)
target_compile_definitions(cli_run_concurrency_tests PRIVATE SHADOWVOL_EXE="$<TARGET_FILE:shadowvol>" SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples")
gtest_discover_tests(cli_run_concurrency_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)

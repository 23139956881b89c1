# Samples: the generator, run into a temporary folder, reproduces the committed STEP files
# (geometry compared, not bytes) and scene presets; the committed models are valid and closed
# where they should be. Links OpenCASCADE directly, like the generator.
include(GoogleTest)

add_executable(sv_samples_test sample_files_test.cpp)
target_link_libraries(sv_samples_test PRIVATE sv::samples_gen GTest::gtest_main sv_warnings)
target_compile_definitions(sv_samples_test PRIVATE SV_SAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../samples")
gtest_discover_tests(sv_samples_test TEST_PREFIX "samples." DISCOVERY_TIMEOUT 60)

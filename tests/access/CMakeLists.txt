# `shadowvol access` against an oracle of OCCT rays on area-weighted samples; output read back.
add_executable(access_tests access_test.cpp)
target_include_directories(access_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/cli ${CMAKE_SOURCE_DIR}/occ_bridge/src)
target_include_directories(access_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(access_tests PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} nlohmann_json::nlohmann_json GTest::gtest_main sv_warnings)
target_compile_definitions(access_tests PRIVATE SHADOWVOL_EXE="$<TARGET_FILE:shadowvol>"
                                                SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples"
                                                SV_SHARED_STEP_DIR="${SV_SHARED_STEP_DIR}")
add_dependencies(access_tests shadowvol)
# The sample parts: 6-15 s each in Release, minutes under the sanitizers (label "slow": the
# sanitizer pass runs the sphere, the box, --search and the bad input, which go through the same
# code).
set(SV_ACCESS_SLOW "Access.Part*:Access.Pawn*:Access.TorusSphere:Access.Mould*")
gtest_discover_tests(access_tests TEST_FILTER "-AccessReal.*:AccessFiles.*:${SV_ACCESS_SLOW}" TEST_PREFIX "access." PROPERTIES TIMEOUT 900 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(access_tests TEST_FILTER "${SV_ACCESS_SLOW}" TEST_PREFIX "access." PROPERTIES LABELS "slow" TIMEOUT 900 DISCOVERY_TIMEOUT 60)
# Three real parts of ../shared/data/step against the oracle (issue #7's acceptance; 1-3 min
# each): label "real", the Release pass.
gtest_discover_tests(access_tests TEST_FILTER "AccessReal.*" TEST_PREFIX "access." PROPERTIES LABELS "real" TIMEOUT 1800 DISCOVERY_TIMEOUT 60)
# Every real part through `access` (a result or a clear error): label "real", the Release pass.
gtest_discover_tests(access_tests TEST_FILTER "AccessFiles.*" TEST_PREFIX "access." PROPERTIES LABELS "real" TIMEOUT 1200 DISCOVERY_TIMEOUT 60)

# `shadowvol access` against an oracle on area-weighted samples (a fine mesh of the part with a BVH
# of our own, mesh_oracle.cpp; OCCT's ray intersector as its reference); output read back.
add_executable(access_tests access_test.cpp mesh_oracle.cpp)
target_include_directories(access_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/cli ${CMAKE_SOURCE_DIR}/occ_bridge/src)
target_include_directories(access_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(access_tests PRIVATE sv::occ sv::core ${SV_OCC_LIBRARIES} nlohmann_json::nlohmann_json GTest::gtest_main sv_warnings)
target_compile_definitions(access_tests PRIVATE SHADOWVOL_EXE="$<TARGET_FILE:shadowvol>"
                                                SV_SAMPLES_DIR="${CMAKE_SOURCE_DIR}/samples"
                                                SV_SHARED_STEP_DIR_DEFAULT="${SV_SHARED_STEP_DIR}")
add_dependencies(access_tests shadowvol)
# The sample parts: 6-15 s each in Release, minutes under the sanitizers (label "slow": the
# sanitizer pass runs the sphere, the box, the exact box / cylinder / sphere cases, --search and
# the bad input, which go through the same code).
set(SV_ACCESS_SLOW "Access.Part*:Access.Pawn*:Access.TorusSphere:Access.Teapot*:Access.Mould*:AccessExact.PartUndercut*")
# Real parts of ../shared/data/step (label "real", the Release pass): t20_data, ec_turbine-A and wrenchnut against the oracle
# (issue #7's acceptance), every file through `access` (a result or a clear error).
set(SV_ACCESS_REAL "AccessReal.T20Data:AccessReal.EcTurbineAlongMinusZ:AccessReal.EcTurbineOblique:AccessReal.WrenchnutAlongMinusX:AccessFiles.*")
# Issue #16's acceptance sweep (label "sweep", run by `ctest -L sweep`, not by scripts/test.sh:
# it takes about an hour on 2 cores): every sample and real part for the six axis directions and
# three oblique ones against the mesh oracle, and the two oracles compared (AccessOracles).
# Also there until they pass (issue #16, docs/access_sweep.md): mambo_s34 (face 10: a lit sliver
# missed) and wrenchnut (face 6 back-facing where 9.5 % is lit) along (0.3, 0.5, -0.8).
set(SV_ACCESS_SWEEP "AccessSweep.*:AccessOracles.*:AccessReal.MamboS34:AccessReal.Wrenchnut")
gtest_discover_tests(access_tests TEST_FILTER "-${SV_ACCESS_REAL}:${SV_ACCESS_SLOW}:${SV_ACCESS_SWEEP}" TEST_PREFIX "access." PROPERTIES TIMEOUT 900 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(access_tests TEST_FILTER "${SV_ACCESS_SLOW}" TEST_PREFIX "access." PROPERTIES LABELS "slow" TIMEOUT 1800 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(access_tests TEST_FILTER "${SV_ACCESS_REAL}" TEST_PREFIX "access." PROPERTIES LABELS "real" TIMEOUT 1800 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(access_tests TEST_FILTER "${SV_ACCESS_SWEEP}" TEST_PREFIX "access." PROPERTIES LABELS "sweep" TIMEOUT 3600 DISCOVERY_TIMEOUT 60)

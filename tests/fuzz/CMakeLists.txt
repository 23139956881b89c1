# libFuzzer targets (SV_FUZZ=ON, clang only; the whole build carries
# -fsanitize=fuzzer-no-link,address,undefined, see the top CMakeLists.txt).
#   fuzz_solver     bytes → face, trims, light → sv::faceSilhouettes / sv::modelContours
#   fuzz_step_read  bytes → temporary file → sv::occ::readStep
# Seeds: tests/fuzz/corpus/<target>/. How to run them longer: tests/fuzz/README.md.
foreach(t fuzz_solver fuzz_step_read)
  add_executable(${t} ${t}.cpp)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${t} PRIVATE sv::core sv_warnings)
endforeach()
target_link_libraries(fuzz_step_read PRIVATE sv::occ)

# The seed corpora replayed once (no mutation): `ctest --test-dir build-fuzz`.
add_test(NAME fuzz.solver_seeds COMMAND fuzz_solver -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/solver)
add_test(NAME fuzz.step_read_seeds COMMAND fuzz_step_read -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/step)
set_tests_properties(fuzz.solver_seeds fuzz.step_read_seeds PROPERTIES LABELS "fuzz" TIMEOUT 600
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/scripts/lsan.supp:print_suppressions=0")

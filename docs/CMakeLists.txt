# docs/example_api.cpp, the C++ API's example (docs/api.md): built, and run by ctest on the
# torus-and-sphere sample; its image must equal the one `shadowvol render` makes with the same
# two lights and size (the command frames the camera and weighs the lights the same way).
add_executable(sv_example_api example_api.cpp)
target_link_libraries(sv_example_api PRIVATE sv::occ sv::render sv::core sv_warnings)
if(SV_BUILD_TESTS)
  add_test(NAME docs.ExampleApi
    COMMAND sh -c "\"$1\" \"$3\" \"$4/example.png\" && \"$2\" render \"$3\" --light dir:-1,-0.3,-0.5 --light dir:0.4,-0.6,-1 --size 400x300 -q -o \"$4/command.png\" && cmp \"$4/example.png\" \"$4/command.png\""
            sh $<TARGET_FILE:sv_example_api> $<TARGET_FILE:shadowvol> ${CMAKE_SOURCE_DIR}/samples/torus_sphere.step ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(docs.ExampleApi PROPERTIES LABELS "docs" TIMEOUT 300)
endif()

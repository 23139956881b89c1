# The renderer (issue 6): a scan-line Z-buffer for trimmed B-spline faces with shadows from the
# shadow volumes (section 5). Depends on sv::core and libpng only; no OpenCASCADE here.
find_package(PNG REQUIRED)
add_library(sv_render src/renderer.cpp src/occlusion_counts.cpp src/png_encode.cpp)
add_library(sv::render ALIAS sv_render)
target_include_directories(sv_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sv_render PUBLIC sv::core PRIVATE PNG::PNG sv_warnings)

# The `shadowvol` command. No algorithm here: it calls the modules and prints. The commands are
# a library (sv::cli, entry point sv::cli::run in run.cpp) that the executable and the Python
# module (python/) both call.
add_library(sv_cli STATIC
  run.cpp
  light_spec.cpp
  scene_file.cpp
  cmd_info.cpp
  cli_common.cpp
  cmd_silhouettes.cpp
  report_json.cpp
  cmd_volume.cpp
  cmd_render.cpp
  cmd_access.cpp
  output_files.cpp
  cli_help.cpp
)
add_library(sv::cli ALIAS sv_cli)
target_compile_definitions(sv_cli PRIVATE SV_VERSION="${PROJECT_VERSION}" SV_OCCT_VERSION="${OpenCASCADE_VERSION}")
target_include_directories(sv_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sv_cli
  PUBLIC sv::occ sv::render sv::core CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE sv_warnings)

add_executable(shadowvol main.cpp)
target_link_libraries(shadowvol PRIVATE sv::cli sv_warnings)
# `cmake --install BUILD --prefix PREFIX` puts the command in PREFIX/bin (the project's libraries
# are static; OpenCASCADE is found where the system installed it).
include(GNUInstallDirs)
install(TARGETS shadowvol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The `shadowvol` command. No algorithm here: it calls the modules and prints.
add_executable(shadowvol
  main.cpp
  light_spec.cpp
  scene_file.cpp
  cmd_info.cpp
  cli_common.cpp
  cmd_silhouettes.cpp
  cmd_volume.cpp
  cmd_render.cpp
  cmd_access.cpp
)
target_link_libraries(shadowvol PRIVATE sv::occ sv::render sv::core CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads sv_warnings)

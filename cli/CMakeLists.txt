# The `shadowvol` command. No algorithm here: it calls the modules and prints.
add_executable(shadowvol
  main.cpp
  cmd_info.cpp
)
target_link_libraries(shadowvol PRIVATE sv::occ sv::core CLI11::CLI11 nlohmann_json::nlohmann_json sv_warnings)

/// \file main.cpp
/// The `shadowvol` command: sv::cli::run (run.cpp, where the exit codes are listed) on argv.
#include <string>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  return sv::cli::run(std::vector<std::string>(argv + 1, argv + argc), /*standalone=*/true);
}

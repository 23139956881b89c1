/// \file no_occt_in_public_headers_test.cpp
/// OpenCASCADE stays inside occ_bridge/: no OCCT header, Handle or OCCT type in the public
/// headers, and no OCCT include in the modules that must not see it (core, render, cli).
/// samples/ (the STEP sample generator) builds shapes with OCCT itself and is not checked.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> sources(const fs::path& root) {
  std::vector<fs::path> out;
  if (!fs::is_directory(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".h" || ext == ".hpp" || ext == ".cpp" || ext == ".cc") out.push_back(e.path());
  }
  return out;
}

TEST(Layering, PublicBridgeHeadersHaveNoOcct) {
  const std::regex occt(R"(\.hxx|Handle\(|\bgp_|\bTopoDS_|\bGeom_|\bStandard_)");
  for (const fs::path& p : sources(fs::path(SV_SOURCE_DIR) / "occ_bridge/include"))
    EXPECT_FALSE(std::regex_search(slurp(p), occt)) << p;
}

TEST(Layering, NoOcctIncludeOutsideTheBridge) {
  const std::regex include(R"(#\s*include\s*[<"][A-Za-z0-9_]+\.hxx[>"])");
  for (const char* dir : {"shadowvol", "render", "cli"})
    for (const fs::path& p : sources(fs::path(SV_SOURCE_DIR) / dir))
      EXPECT_FALSE(std::regex_search(slurp(p), include)) << p;
}

}  // namespace

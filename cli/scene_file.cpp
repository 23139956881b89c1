/// \file scene_file.cpp
/// Scene presets: `key = value` lines, `#` comments (samples/scene_format.md).
#include "scene_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <glm/geometric.hpp>

namespace sv::cli {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// A positive integer filling the whole text.
bool parsePositiveInt(const std::string& t, int& out) {
  if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 6) return false;
  out = std::atoi(t.c_str());
  return out > 0;
}

}  // namespace

SceneResult parseScene(const std::string& text, const std::string& name) {
  SceneResult r;
  Scene& s = r.scene;
  std::set<std::string> seen;
  int upLine = 0;
  std::istringstream in(text);
  std::string raw;
  for (int lineNo = 1; std::getline(in, raw); ++lineNo) {
    // Strip the comment, then split "key = value".
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const std::string where = name + ":" + std::to_string(lineNo) + ": ";
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      r.error = where + "expected 'key = value', got '" + line + "'";
      return r;
    }
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    auto fail = [&](const std::string& problem) {
      r.error = where + key + ": " + problem;
      return r;
    };
    if (key != "light" && key != "eye" && key != "target" && key != "up" && key != "fov" && key != "size")
      return fail("unknown key");
    if (key != "light" && !seen.insert(key).second) return fail("given twice");
    if (value.empty()) return fail("missing value");

    std::string error;
    if (key == "light") {
      LightSpecResult l = parseLightSpec(value);
      if (!l.ok) return fail("'" + value + "': " + l.error);
      s.lights.push_back(l.spec);
    } else if (key == "eye" || key == "target" || key == "up") {
      glm::dvec3 v{0.0};
      if (!parseTaggedVector(value, key == "up" ? "dir" : "point", v, error)) return fail("'" + value + "': " + error);
      if (key == "eye") s.eye = v;
      if (key == "target") s.target = v;
      if (key == "up") {
        if (v == glm::dvec3(0.0)) return fail("'" + value + "': zero-length vector");
        s.up = v;
        upLine = lineNo;
      }
    } else if (key == "fov") {
      char* end = nullptr;
      errno = 0;
      const double f = std::strtod(value.c_str(), &end);
      if (end != value.c_str() + value.size() || !std::isfinite(f)) return fail("'" + value + "' is not a number");
      if (!(f > 0 && f < 180)) return fail("'" + value + "' is not in (0, 180) degrees");
      s.fovDegrees = f;
    } else {  // size
      const auto x = value.find('x');
      int w = 0, h = 0;
      if (x == std::string::npos || !parsePositiveInt(value.substr(0, x), w) || !parsePositiveInt(value.substr(x + 1), h))
        return fail("'" + value + "': expected WxH with positive integers, e.g. 500x350");
      s.width = w;
      s.height = h;
    }
  }
  // The up vector must not be parallel to the viewing direction.
  if (s.eye && s.target) {
    const glm::dvec3 d = *s.target - *s.eye;
    if (d == glm::dvec3(0.0)) {
      r.error = name + ": target: equals eye";
      return r;
    }
    const double c = glm::length(glm::cross(glm::normalize(d), glm::normalize(s.up)));
    if (c < 1e-9) {
      r.error = name + (upLine ? ":" + std::to_string(upLine) : std::string()) + ": up: parallel to target - eye";
      return r;
    }
  }
  r.ok = true;
  return r;
}

SceneResult readSceneFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    SceneResult r;
    r.error = path + ": cannot open the scene file";
    return r;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    SceneResult r;
    r.error = path + ": cannot read the scene file";
    return r;
  }
  return parseScene(text.str(), path);
}

}  // namespace sv::cli

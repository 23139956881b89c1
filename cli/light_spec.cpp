/// \file light_spec.cpp
/// Parsing `dir:X,Y,Z` and `point:X,Y,Z` (see light_spec.h).
#include "light_spec.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace sv::cli {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// One finite decimal number filling the whole of `text` (blanks around it allowed).
bool parseNumber(const std::string& text, const char* name, double& out, std::string& error) {
  const std::string t = trim(text);
  if (t.empty()) {
    error = std::string(name) + " is missing";
    return false;
  }
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) {
    error = std::string(name) + " '" + t + "' is not a number";
    return false;
  }
  // strtod accepts "nan", "inf" and overflows to ±HUGE_VAL: none of these is a coordinate.
  if (!std::isfinite(x)) {
    error = std::string(name) + " '" + t + "' is not finite";
    return false;
  }
  out = x;
  return true;
}

}  // namespace

bool parseVector3(const std::string& text, glm::dvec3& out, std::string& error) {
  const auto c1 = text.find(',');
  const auto c2 = c1 == std::string::npos ? std::string::npos : text.find(',', c1 + 1);
  if (c2 == std::string::npos || text.find(',', c2 + 1) != std::string::npos) {
    error = "expected three numbers X,Y,Z";
    return false;
  }
  return parseNumber(text.substr(0, c1), "X", out.x, error) &&
         parseNumber(text.substr(c1 + 1, c2 - c1 - 1), "Y", out.y, error) &&
         parseNumber(text.substr(c2 + 1), "Z", out.z, error);
}

bool parseTaggedVector(const std::string& text, const std::string& tag, glm::dvec3& out, std::string& error) {
  const std::string t = trim(text);
  const auto colon = t.find(':');
  if (colon == std::string::npos) return parseVector3(t, out, error);
  const std::string given = trim(t.substr(0, colon));
  if (given != tag) {
    if (given == "dir" || given == "point")
      error = tag == "dir" ? "a position, not a direction: write X,Y,Z or dir:X,Y,Z"
                           : "a direction, not a position: write X,Y,Z or point:X,Y,Z";
    else
      error = "expected X,Y,Z or " + tag + ":X,Y,Z";
    return false;
  }
  return parseVector3(t.substr(colon + 1), out, error);
}

LightSpecResult parseLightSpec(const std::string& text) {
  LightSpecResult r;
  r.spec.text = trim(text);
  const std::string& t = r.spec.text;
  const auto colon = t.find(':');
  const std::string kind = colon == std::string::npos ? std::string() : trim(t.substr(0, colon));
  if (kind != "dir" && kind != "point") {
    r.error = "expected 'dir:X,Y,Z' or 'point:X,Y,Z'";
    return r;
  }
  glm::dvec3 v{0.0};
  if (!parseVector3(t.substr(colon + 1), v, r.error)) return r;
  if (kind == "point") {
    r.spec.light = Light::point(v);
    r.ok = true;
    return r;
  }
  return directionalLightSpec(v, t);
}

LightSpecResult directionalLightSpec(const glm::dvec3& v, const std::string& text) {
  LightSpecResult r;
  r.spec.text = text;
  // Scale by the largest component first so that the length neither overflows nor underflows.
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0.0)) {
    r.error = "zero-length direction";
    return r;
  }
  const glm::dvec3 s = v / m;
  r.spec.light = Light::directional(s / std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z));
  r.ok = true;
  return r;
}

}  // namespace sv::cli

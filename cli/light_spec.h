#pragma once
/// \file light_spec.h
/// The light syntax shared by the command line (`--light SPEC`) and scene files (`light = SPEC`):
///   dir:X,Y,Z    directional light; (X, Y, Z) is the direction the light TRAVELS (any non-zero
///                length; it is scaled to unit length)
///   point:X,Y,Z  point light at (X, Y, Z), in model units
/// Numbers are decimal (strtod syntax, C locale), finite; spaces around them are ignored.
#include <optional>
#include <string>

#include "shadowvol/normal_field.h"

namespace sv::cli {

/// A parsed light together with the text it came from (kept for names and reports).
struct LightSpec {
  Light light;
  std::string text;  ///< the spec as written, surrounding blanks removed
};

/// A vector argument given either as text ("X,Y,Z", parsed by the command's rules) or, by a
/// caller holding numbers (the Python module), as a value with `text` naming it in messages.
struct VectorArgument {
  std::string text;
  std::optional<glm::dvec3> value;
};

/// Outcome of parseLightSpec: ok, or a one-line reason naming what is wrong ("expected
/// 'dir:X,Y,Z' or 'point:X,Y,Z'", "Y is not finite", "zero-length direction", ...). The
/// caller prefixes it with where the spec came from (the flag or the file and line).
struct LightSpecResult {
  bool ok = false;
  LightSpec spec;
  std::string error;
};

/// Parse one light spec. Never throws.
LightSpecResult parseLightSpec(const std::string& text);

/// The directional light travelling along v (any non-zero length, scaled to unit length) as
/// parseLightSpec gives "dir:X,Y,Z", with `text` as its spec (a caller holding the numbers).
LightSpecResult directionalLightSpec(const glm::dvec3& v, const std::string& text);

/// Parse "X,Y,Z" (three finite decimal numbers). On failure returns false and sets error.
bool parseVector3(const std::string& text, glm::dvec3& out, std::string& error);

/// Parse "X,Y,Z" or, in the light syntax, "dir:X,Y,Z" (tag "dir": a direction) or
/// "point:X,Y,Z" (tag "point": a position): the tag is optional, the other tag is an error
/// ("a position, not a direction: ..."). The vector is returned as written (not normalised).
bool parseTaggedVector(const std::string& text, const std::string& tag, glm::dvec3& out, std::string& error);

}  // namespace sv::cli

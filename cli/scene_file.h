#pragma once
/// \file scene_file.h
/// Reading a scene preset (`*.scene`, format in samples/scene_format.md): lights and camera.
/// Every key of the format is parsed and checked, also those a subcommand does not use.
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "light_spec.h"

namespace sv::cli {

struct Scene {
  std::vector<LightSpec> lights;     ///< `light` lines, in file order (repeatable key)
  std::optional<glm::dvec3> eye;     ///< `eye`; required only to render
  std::optional<glm::dvec3> target;  ///< `target`; required only to render
  glm::dvec3 up{0, 0, 1};            ///< `up`, default 0,0,1; not parallel to target − eye
  double fovDegrees = 40;            ///< `fov`, in (0, 180), default 40
  int width = 500, height = 350;     ///< `size = WxH`, default 500x350
};

/// Outcome of readSceneFile: ok, or one line "<path>:<line>: <key>: <problem>" (or
/// "<path>: <problem>" when the file cannot be read).
struct SceneResult {
  bool ok = false;
  Scene scene;
  std::string error;
};

/// Read and check a scene file. Never throws.
SceneResult readSceneFile(const std::string& path);

/// Parse scene text; `name` is used in error messages in place of a path.
SceneResult parseScene(const std::string& text, const std::string& name);

}  // namespace sv::cli

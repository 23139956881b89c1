// Read a STEP file, compute the shadow volumes of two lights, render them (docs/api.md).
// Usage: example_api MODEL.step OUT.png
#include <cmath>
#include <cstdio>

#include "occ_bridge/step_reader.h"
#include "render/renderer.h"
#include "shadowvol/shadow_volumes.h"

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: example_api MODEL.step OUT.png\n"), 2;
  const sv::occ::ReadResult read = sv::occ::readStep(argv[1]);
  if (!sv::occ::hasModel(read.status)) return std::fprintf(stderr, "%s\n", read.message.c_str()), 3;

  const std::vector<sv::Light> lights = {sv::Light::directional({-1, -0.3, -0.5}), sv::Light::directional({0.4, -0.6, -1})};
  sv::CancelToken token;  // token.cancel() from another thread (or a deadline) stops the work
  token.setTimeout(600);
  sv::ShadowVolumeOptions opt;
  opt.cancel = &token;
  opt.progress = [](const std::string& stage, int done, int total) { std::fprintf(stderr, "\r%s %d/%d ", stage.c_str(), done, total); };
  const sv::ShadowVolumeSet volumes = sv::shadowVolumes(read.model, lights, opt);
  if (volumes.status == sv::ShadowVolumeSet::Status::Cancelled) return std::fprintf(stderr, "\nstopped\n"), 130;

  std::vector<sv::render::SceneLight> scene;
  for (const sv::Light& l : lights) scene.push_back({l, glm::dvec3(1 / std::sqrt(2.0)), {}});
  for (const sv::ShadowVolume& v : volumes.surfaces) scene[v.light].shadows.push_back({v.surface, v.occlusion});
  const sv::render::Camera camera = sv::render::frameBox(read.model.box, 400, 300);
  sv::render::RenderOptions ro;
  ro.ground = true;  // a plane under the part for its shadows, as the command draws when it frames
  const sv::render::Image image = sv::render::renderScene(read.model, scene, camera, ro);
  const std::string problem = sv::render::writePng(argv[2], image.width, image.height, image.rgb);
  if (!problem.empty()) return std::fprintf(stderr, "%s: %s\n", argv[2], problem.c_str()), 5;
  std::fprintf(stderr, "\n%s: %zu shadow surfaces, 2 lights\n", argv[2], volumes.surfaces.size());
  return 0;
}

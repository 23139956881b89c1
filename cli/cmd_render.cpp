/// \file cmd_render.cpp
/// `shadowvol render SCENE.step -o IMAGE.png [--light SPEC ...] [--eye X,Y,Z --target X,Y,Z]
/// [--up X,Y,Z] [--fov DEG] [--size WxH] [--shadow-mask MASK.png] [--volumes VOL.step]
/// [--scene FILE] [--no-shadows] [--tol T] [--pixel-tol P] [--spp N] [--ground on|off|auto]
/// [--report R.json]`: the model drawn by
/// render::renderScene with hard shadows from its shadow volumes — computed here
/// (sv::modelContours + sv::castContour) or read from a `shadowvol volume` file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include <unistd.h>

#include "cli_common.h"
#include "command_runs.h"
#include "report_json.h"
#include "output_files.h"
#include "render/renderer.h"
#include "scene_file.h"
#include "occ_bridge/shadow_volume_file.h"
#include "shadowvol/shadow_volumes.h"

namespace sv::cli {
namespace {

/// Largest image side accepted (pixels), and the field of view's range (degrees, exclusive).
constexpr int kMaxImageSide = 16384;
constexpr double kMinFov = 0.0, kMaxFov = 180.0;
/// Screen-space tessellation tolerance range (pixels).
constexpr double kMinPixelTol = 0.05, kMaxPixelTol = 8.0;
/// Smallest shadow map accepted (texels per side).
constexpr int kMinShadowMap = 16;
/// Two lights are the same when their unit directions (or positions, relative to the larger
/// of 1 and their distance from the origin) differ by at most this.
constexpr double kSameLightRel = 1e-9;

bool sameLight(const Light& a, const Light& b) {
  if (a.kind != b.kind) return false;
  const double scale = a.kind == Light::Kind::Point ? std::max(1.0, glm::length(a.v)) : 1.0;
  return glm::length(a.v - b.v) <= kSameLightRel * scale;
}

std::string specList(const std::vector<std::string>& specs) {
  std::string s;
  for (const std::string& t : specs) s += (s.empty() ? "" : ", ") + t;
  return "[" + s + "]";
}

/// The lights a `shadowvol volume` file was computed for: the names of its compounds, "light N
/// SPEC" in order, which the STEP file holds as PRODUCT('light N SPEC', ...) (XCAF writes a
/// label's name as its product's). Read from the text: reading the shapes through OpenCASCADE
/// twice took seconds on a file of a thousand surfaces. Other products (the model of
/// --with-model) are skipped; an unreadable file gives no light (readStep reports it next).
std::vector<std::pair<int, std::string>> volumeFileLights(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string key = "PRODUCT('light ";
  std::vector<std::pair<int, std::string>> lights;
  for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    const size_t begin = at + key.size(), end = text.find('\'', begin);
    const size_t space = text.find(' ', begin);
    if (end == std::string::npos || space == std::string::npos || space > end) continue;
    const std::string number = text.substr(begin, space - begin);
    if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos || number.size() > 6) continue;
    lights.emplace_back(std::stoi(number), text.substr(space + 1, end - space - 1));
  }
  return lights;
}

/// --volumes against the lights: the same lights in the same order (volumeFileLights), or a
/// usage error naming both lists (returns kExitUsage after reporting).
int checkVolumeLights(const std::string& volumes, const std::vector<LightSpec>& lights) {
  std::vector<std::string> fileSpecs;
  bool same = true;
  for (const auto& [n, spec] : volumeFileLights(volumes)) {
    const size_t k = fileSpecs.size();
    fileSpecs.push_back(spec);
    const LightSpecResult l = parseLightSpec(spec);
    same = same && n == static_cast<int>(k) + 1 && l.ok && k < lights.size() && sameLight(l.spec.light, lights[k].light);
  }
  if (fileSpecs.empty()) return kExitOk;  // no light compounds: the face names are checked when read
  if (same && fileSpecs.size() == lights.size()) return kExitOk;
  std::vector<std::string> given;
  for (const LightSpec& l : lights) given.push_back(l.text);
  reportError("--volumes " + volumes + ": its shadow surfaces are for the lights " + specList(fileSpecs) +
              ", the lights given are " + specList(given) +
              "; give the same lights in the same order, or compute the volumes again with `shadowvol volume`");
  return kExitUsage;
}

bool parseSize(const std::string& s, int& w, int& h) {
  const std::regex re(R"(\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*)");
  std::smatch m;
  if (!std::regex_match(s, m, re)) return false;
  w = std::stoi(m[1]);
  h = std::stoi(m[2]);
  return true;
}

/// The image and the mask are PNG files, none of the outputs an input.
int checkRenderOutputs(const RenderCommandOptions& o) {
  return checkOutputFiles({{"-o", o.contour.output, {OutputFormat::Png}},
                           {"--shadow-mask", o.shadowMask, {OutputFormat::Png}},
                           {"--report", o.contour.report, {}}},
                          {o.contour.model, o.contour.scene, o.volumes});
}

/// The camera from the scene file and the flags (checked before reading anything); eye and
/// target stay empty when neither is given (framed automatically once the model is read).
/// Returns kExitOk or kExitUsage after reporting.
int parseCamera(const RenderCommandOptions& o, render::Camera& cam, std::optional<glm::dvec3>& eye,
                std::optional<glm::dvec3>& target) {
  Scene scene;
  if (!o.contour.scene.empty()) {
    const SceneResult s = readSceneFile(o.contour.scene);
    if (!s.ok) {
      reportError("--scene " + s.error);
      return kExitUsage;
    }
    scene = s.scene;
  }
  cam.up = scene.up;
  cam.fovDeg = scene.fovDegrees;
  cam.width = scene.width;
  cam.height = scene.height;
  eye = scene.eye;
  target = scene.target;
  // --eye and --target are positions (X,Y,Z or point:X,Y,Z), --up a direction (X,Y,Z or dir:X,Y,Z).
  auto vector = [&](const std::string& flag, const std::string& text, std::optional<glm::dvec3>& out) {
    const std::optional<glm::dvec3>& value = flag == "--eye" ? o.eyeValue : flag == "--target" ? o.targetValue : o.upValue;
    if (value) out = *value;
    if (value || text.empty()) return true;
    std::string error;
    glm::dvec3 v;
    if (!parseTaggedVector(text, flag == "--up" ? "dir" : "point", v, error)) {
      reportError(flag + " '" + text + "': " + error);
      return false;
    }
    out = v;
    return true;
  };
  std::optional<glm::dvec3> up;
  if (!vector("--eye", o.eye, eye) || !vector("--target", o.target, target) || !vector("--up", o.up, up)) return kExitUsage;
  if (up) cam.up = *up;
  if (o.fov) cam.fovDeg = *o.fov;
  if (!(cam.fovDeg > kMinFov && cam.fovDeg < kMaxFov)) {
    reportError("--fov " + formatNumber(cam.fovDeg) + ": must be in (0, 180) degrees");
    return kExitUsage;
  }
  if (o.sizeValue) {
    cam.width = o.sizeValue->first;
    cam.height = o.sizeValue->second;
  } else if (!o.size.empty() && !parseSize(o.size, cam.width, cam.height)) {
    reportError("--size '" + o.size + "': expected WxH, e.g. 500x350");
    return kExitUsage;
  }
  if (cam.width < 1 || cam.height < 1 || cam.width > kMaxImageSide || cam.height > kMaxImageSide) {
    reportError("--size " + std::to_string(cam.width) + "x" + std::to_string(cam.height) + ": each side must be in [1, 16384]");
    return kExitUsage;
  }
  if (eye.has_value() != target.has_value()) {
    reportError(std::string(eye ? "--eye" : "--target") + " given without " + (eye ? "--target" : "--eye"));
    return kExitUsage;
  }
  if (eye) {
    const glm::dvec3 d = *target - *eye;
    if (!(glm::length(d) > 0)) {
      reportError("--eye and --target: the same point");
      return kExitUsage;
    }
    if (!(glm::length(glm::cross(glm::normalize(d), cam.up)) > 1e-9)) {
      reportError("--up: zero or parallel to the viewing direction");
      return kExitUsage;
    }
  }
  return kExitOk;
}

/// The numeric render options in range (kExitOk, or kExitUsage after reporting).
int checkRenderNumbers(const RenderCommandOptions& o) {
  if (!(o.pixelTol >= kMinPixelTol && o.pixelTol <= kMaxPixelTol)) {
    reportError("--pixel-tol " + formatNumber(o.pixelTol) + ": must be in [0.05, 8] pixels");
    return kExitUsage;
  }
  if (o.shadowMap != 0 && (o.shadowMap < kMinShadowMap || o.shadowMap > kMaxImageSide)) {
    reportError("--shadow-map " + std::to_string(o.shadowMap) + ": must be in [16, 16384] texels");
    return kExitUsage;
  }
  if (o.spp < 1 || o.spp > render::kMaxSamplesPerPixel) {
    reportError("--spp " + std::to_string(o.spp) + ": must be in [1, " + std::to_string(render::kMaxSamplesPerPixel) + "] samples per pixel");
    return kExitUsage;
  }
  return kExitOk;
}

/// Each light's shadow surfaces cast from its contours (sv::castShadowVolumes); the contours
/// that could not be cast in `problems`.
void castShadows(const ContourJob& job, const Model& model, std::vector<render::SceneLight>& lights, std::vector<std::string>& problems) {
  std::vector<Light> ls;
  std::vector<const LightContours*> contours;
  for (size_t li = 0; li < job.runs.size(); ++li) {
    ls.push_back(job.lights[li].light);
    contours.push_back(&job.runs[li].result);
  }
  ShadowVolumeSet set;
  castShadowVolumes(model, ls, contours, 0, std::nullopt, nullptr, set);
  for (const ShadowVolume& v : set.surfaces) lights[v.light].shadows.push_back({v.surface, v.occlusion});
  for (const CastProblem& p : set.problems) problems.push_back("light " + std::to_string(p.light + 1) + ": " + p.message);
}

/// Each light's shadow surfaces read from --volumes, with their light and occlusion count as
/// fields (parsed by the bridge). kExitOk, else the exit code after reporting.
int readShadows(const std::string& volumes, std::vector<render::SceneLight>& lights) {
  const occ::ShadowVolumeRead vol = occ::readShadowVolumesStep(volumes);
  if (!occ::hasModel(vol.read.status)) {
    reportError(vol.read.message);
    return kExitInput;
  }
  if (!vol.notShadowSurface.empty()) {
    reportError(volumes + ": face '" + vol.notShadowSurface + "' is not a shadow surface of `shadowvol volume`");
    return kExitInput;
  }
  for (const ShadowVolume& v : vol.surfaces) {
    if (v.light < 0 || static_cast<size_t>(v.light) >= lights.size()) {
      reportError(volumes + ": shadow surfaces of light " + std::to_string(v.light + 1) + " but only " + std::to_string(lights.size()) +
                  " light(s) given");
      return kExitUsage;
    }
    lights[v.light].shadows.push_back({v.surface, v.occlusion});
  }
  return kExitOk;
}

/// The image and the mask written (kExitOk, or kExitOutput after reporting; no partial file).
int writeRenderImages(const RenderCommandOptions& o, const render::Image& img) {
  std::string problem = render::writePng(o.contour.output, img.width, img.height, img.rgb);
  if (!problem.empty()) {
    reportError(o.contour.output + ": " + problem);
    return kExitOutput;
  }
  if (o.shadowMask.empty()) return kExitOk;
  problem = render::writePng(o.shadowMask, img.width, img.height, maskRgb(img));
  if (!problem.empty()) {
    std::remove(o.contour.output.c_str());
    reportError(o.shadowMask + ": " + problem);
    return kExitOutput;
  }
  return kExitOk;
}

/// The renderer's stages on a terminal (stderr, one line rewritten; not with -q, not when
/// stderr is not a terminal).
std::function<void(const std::string&, int, int)> renderProgress(const SilhouettesOptions& options) {
  if (options.quiet || ::isatty(STDERR_FILENO) != 1) return {};
  return [](const std::string& stage, int done, int total) {
    if (total > 1) std::fprintf(stderr, "\r\033[Kshadowvol: render: %s %d/%d", stage.c_str(), done + 1, total);
    else std::fprintf(stderr, "\r\033[Kshadowvol: render: %s", stage.c_str());
    std::fflush(stderr);
  };
}

/// The summary lines of the image, the mask and the report.
void reportRenderWritten(const RenderCommandOptions& o, const ContourJob& job, const render::Image& img, size_t lights,
                         const render::RenderStats& stats, int code) {
  const std::string size = std::to_string(img.width) + "x" + std::to_string(img.height);
  reportWritten(o.contour, job, o.contour.output,
                size + " image, " + counted(lights, "light") + ", " +
                    (o.noShadows ? std::string("no shadows") : counted(static_cast<size_t>(stats.shadowSurfaces), "shadow surface")));
  if (!o.shadowMask.empty()) {
    size_t shadowed = 0;
    for (size_t k = 0; k < img.mask.size(); ++k) shadowed += img.shadowed(k) ? 1 : 0;
    reportWritten(o.contour, job, o.shadowMask, size + " shadow mask, " + counted(shadowed, "pixel") + " in shadow");
  }
  if (!o.contour.report.empty()) reportWritten(o.contour, job, o.contour.report, std::string("report, status ") + statusOf(code));
}

}  // namespace

CLI::App* addRenderCommand(CLI::App& app, RenderCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand("render", "Render a STEP scene to PNG with exact hard shadows from its shadow volumes");
  addContourOptions(*cmd, o.contour, "Output PNG image");
  cmd->add_option("--eye", o.eye, "Camera position X,Y,Z or point:X,Y,Z (with --target; default: the scene's, else framed automatically)");
  cmd->add_option("--target", o.target, "Point the camera looks at: X,Y,Z or point:X,Y,Z");
  cmd->add_option("--up", o.up, "Up direction X,Y,Z or dir:X,Y,Z (default 0,0,1)");
  cmd->add_option("--fov", o.fov, "Vertical field of view in degrees, in (0, 180) (default 40)");
  cmd->add_option("--size", o.size, "Image size WxH in pixels (default 500x350)");
  cmd->add_option("--shadow-mask", o.shadowMask, "Also write a mask PNG: 0 no surface, 255 surface lit by every light, 100 surface in the shadow of at least one light");
  cmd->add_option("--volumes", o.volumes, "Shadow surfaces from `shadowvol volume` (same lights, in order) instead of computing them");
  cmd->add_flag("--no-shadows", o.noShadows, "Draw without shadows");
  cmd->add_option("--pixel-tol", o.pixelTol, "Screen-space tessellation tolerance in pixels, in [0.05, 8] (default 0.5)");
  cmd->add_option("--spp", o.spp,
                  "Anti-aliasing: samples per pixel, 1..64 (default 1; taken where the pixels' centres show an edge; the mask stays per pixel centre)");
  cmd->add_option("--ground", o.ground,
                  "A ground plane under the part (z up) that shows its shadows: on, off, or auto (default: on when the camera is framed automatically)")
      ->check(CLI::IsMember({"on", "off", "auto"}));
  cmd->add_option("--shadow-map", o.shadowMap,
                  "Baseline for comparisons: shadows from an N x N shadow map per light instead of the shadow volumes (16..16384)");
  return cmd;
}

std::vector<std::uint8_t> maskRgb(const render::Image& img) {
  std::vector<std::uint8_t> mask(img.rgb.size());
  for (size_t k = 0; k < img.mask.size(); ++k) mask[3 * k] = mask[3 * k + 1] = mask[3 * k + 2] = img.mask[k];
  return mask;
}

int computeRender(const RenderCommandOptions& o, RenderRun& run) {
  const SilhouettesOptions& options = o.contour;
  // Camera arguments and numbers (checked before reading anything).
  render::Camera& cam = run.camera;
  std::optional<glm::dvec3> eye, target;
  if (const int code = parseCamera(o, cam, eye, target); code != kExitOk) return code;
  if (const int code = checkRenderNumbers(o); code != kExitOk) return code;
  // Contours only when they are needed (shadow volumes, not read from --volumes).
  const bool computeVolumes = !o.noShadows && o.volumes.empty() && o.shadowMap == 0;
  ContourJob& job = run.job;
  std::vector<std::string> outputs{options.output, o.shadowMask, options.report};
  // Lights and outputs are checked, the model read, and its contours computed when needed.
  const bool readVolumes = !o.noShadows && !o.volumes.empty() && o.shadowMap == 0;
  auto checkVolumes = [&](const Model&) { return readVolumes ? checkVolumeLights(o.volumes, job.lights) : static_cast<int>(kExitOk); };
  if (const int code = runContourJob(options, outputs, job, checkVolumes, computeVolumes); code != kExitOk) return code;
  const Model& model = job.read.model;
  if (eye) {
    cam.eye = *eye;
    cam.target = *target;
  } else {
    cam = render::frameBox(model.box, cam.width, cam.height, cam.fovDeg);
  }
  // Shadow surfaces per light: cast here, or read from --volumes.
  auto t0 = std::chrono::steady_clock::now();
  std::vector<render::SceneLight>& lights = run.lights;
  // Equal white lights whose sum stays about as bright as one.
  for (const LightSpec& l : job.lights)
    lights.push_back({l.light, glm::dvec3(1.0 / std::sqrt(static_cast<double>(job.lights.size()))), {}});
  if (computeVolumes) castShadows(job, model, lights, run.problems);
  else if (!o.noShadows && o.shadowMap == 0)
    if (const int code = readShadows(o.volumes, lights); code != kExitOk) return code;
  run.castMs = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  render::RenderOptions ro;
  ro.tolPixels = o.pixelTol;
  ro.shadows = !o.noShadows;
  ro.shadowMapSize = o.shadowMap;
  ro.threads = options.threads;
  ro.samplesPerPixel = o.spp;
  ro.ground = o.ground == "on" || (o.ground == "auto" && !eye);
  run.ground = ro.ground;
  ro.progress = renderProgress(options);
  ro.cancel = options.cancel;  // Ctrl-C: stopped here too, and nothing written (stopIfInterrupted)
  run.image = render::renderScene(model, lights, cam, ro, &run.stats);
  if (ro.progress) std::fprintf(stderr, "\r\033[K");
  run.renderMs = msSince(t0);
  return kExitOk;
}

int runRender(const RenderCommandOptions& o) {
  const SilhouettesOptions& options = o.contour;
  if (const int code = checkRenderOutputs(o); code != kExitOk) return code;
  RenderRun run;
  if (const int code = computeRender(o, run); code != kExitOk) return code;
  if (const int code = stopIfInterrupted(options); code != kExitOk) return code;
  if (const int code = writeRenderImages(o, run.image); code != kExitOk) return code;
  const int code = run.code();
  if (!options.report.empty()) {
    nlohmann::json report = renderReport(run, options);
    if (const int failed = writeReport(options, report, code); failed != kExitOk) {
      std::remove(o.shadowMask.c_str());
      return failed;
    }
  }
  reportRenderWritten(o, run.job, run.image, run.lights.size(), run.stats, code);
  reportRenderProblems(options, run);
  return code;
}

void reportRenderProblems(const SilhouettesOptions& options, const RenderRun& run) {
  reportPartial(run.job, options);
  for (const std::string& p : run.problems) reportError(options.model + ": " + p);
}

}  // namespace sv::cli

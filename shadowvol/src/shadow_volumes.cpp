#include "shadowvol/shadow_volumes.h"

#include <chrono>

namespace sv {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

ShadowVolume shadowVolumeOf(const Contour& c, int light, int contour, int part) {
  ShadowVolume v;
  v.light = light;
  v.contour = contour;
  v.part = part;
  v.kind = c.kind;
  v.occlusion = c.occlusion;
  v.sourceFace = c.sourceFace;
  v.otherFace = c.otherFace;
  v.sourceEdge = c.sourceEdge;
  return v;
}

void castShadowVolumes(const Model& model, const std::vector<Light>& lights, const std::vector<const LightContours*>& contours,
                       double length, const std::optional<Box>& clip, const CancelToken* cancel, ShadowVolumeSet& out) {
  const auto t0 = std::chrono::steady_clock::now();
  if (length <= 0) length = castLength(model.box);
  for (size_t li = 0; li < contours.size() && li < lights.size(); ++li) {
    if (stopRequested(cancel)) {
      out.status = ShadowVolumeSet::Status::Cancelled;
      break;
    }
    for (size_t k = 0; k < contours[li]->contours.size(); ++k) {
      const Contour& c = contours[li]->contours[k];
      const std::vector<CastResult> casts =
          clip ? castContourClipped(c.xyz, lights[li], *clip) : std::vector<CastResult>{castContour(c.xyz, lights[li], length)};
      for (size_t part = 0; part < casts.size(); ++part) {
        const int partIndex = casts.size() > 1 ? static_cast<int>(part) : -1;
        if (!casts[part].ok) {
          out.problems.push_back({static_cast<int>(li), static_cast<int>(k), partIndex, casts[part].message});
          continue;
        }
        ShadowVolume v = shadowVolumeOf(c, static_cast<int>(li), static_cast<int>(k), partIndex);
        v.surface = casts[part].surface;
        out.surfaces.push_back(std::move(v));
      }
    }
  }
  out.castMs += msSince(t0);
}

ShadowVolumeSet shadowVolumes(const Model& model, const std::vector<Light>& lights, const ShadowVolumeOptions& opt) {
  ShadowVolumeSet out;
  const auto t0 = std::chrono::steady_clock::now();
  ContourOptions co = opt.contours;
  if (co.interior.cancel == nullptr) co.interior.cancel = opt.cancel;
  bool partial = false;
  for (size_t li = 0; li < lights.size() && !stopRequested(co.interior.cancel); ++li) {
    if (opt.progress)
      co.interior.progress = [&opt, li](int done, int total) { opt.progress("contours light " + std::to_string(li + 1), done, total); };
    out.contours.push_back(modelContours(model, lights[li], co));
    partial = partial || out.contours.back().interior.unfinishedFaces > 0 || !out.contours.back().problems.empty();
  }
  out.contoursMs = msSince(t0);
  if (stopRequested(co.interior.cancel)) {
    out.status = ShadowVolumeSet::Status::Cancelled;
    return out;
  }
  std::vector<const LightContours*> contours;
  for (const LightContours& c : out.contours) contours.push_back(&c);
  castShadowVolumes(model, lights, contours, opt.length, opt.clip, opt.cancel, out);
  if (opt.progress) opt.progress("cast", static_cast<int>(out.contours.size()), static_cast<int>(lights.size()));
  if (out.status != ShadowVolumeSet::Status::Cancelled && (partial || !out.problems.empty()))
    out.status = ShadowVolumeSet::Status::Partial;
  return out;
}

}  // namespace sv

#include "occ_bridge/shadow_volume_file.h"

#include <regex>

namespace sv::occ {

std::string shadowVolumeName(const ShadowVolume& v, const Model& model) {
  std::string s = "light " + std::to_string(v.light + 1) + " " + toString(v.kind) + " count " + std::to_string(v.occlusion);
  s += " face " + std::to_string(model.faces[v.sourceFace].sourceIndex + 1);
  if (v.sourceEdge >= 0) s += " edge " + std::to_string(v.sourceEdge + 1);
  if (v.part >= 0) s += " part " + std::to_string(v.part + 1);
  return s;
}

std::vector<SurfaceGroup> shadowVolumeGroups(const ShadowVolumeSet& set, const Model& model,
                                             const std::vector<std::string>& lightNames) {
  std::vector<SurfaceGroup> groups(lightNames.size());
  for (size_t i = 0; i < lightNames.size(); ++i) groups[i].name = "light " + std::to_string(i + 1) + " " + lightNames[i];
  // No per-face colour: OCCT 7.6 writes XCAF colours in an order that follows shape addresses,
  // which would make the file depend on the thread count; the kind is in the name.
  for (const ShadowVolume& v : set.surfaces)
    groups[static_cast<size_t>(v.light)].items.push_back({shadowVolumeName(v, model), v.surface, std::nullopt, false});
  return groups;
}

ShadowVolumeRead readShadowVolumesStep(const std::string& path, const ReadOptions& options) {
  ShadowVolumeRead out;
  out.read = readStep(path, options);
  if (!hasModel(out.read.status)) return out;
  static const std::regex kName(R"(^light (\d{1,9}) (silhouette|shared_edge|boundary) count (\d{1,9})(?: face (\d{1,9}))?(?: edge (\d{1,9}))?(?: part (\d{1,9}))?)");
  for (const Face& f : out.read.model.faces) {
    std::smatch m;
    if (!std::regex_search(f.name, m, kName)) {
      out.notShadowSurface = f.name;
      out.surfaces.clear();
      return out;
    }
    ShadowVolume v;
    v.light = std::stoi(m[1]) - 1;
    v.kind = m[2] == "silhouette" ? ContourKind::Silhouette : m[2] == "shared_edge" ? ContourKind::SharedEdge : ContourKind::Boundary;
    v.occlusion = std::stoi(m[3]);
    v.sourceFace = m[4].matched ? std::stoi(m[4]) - 1 : -1;
    v.sourceEdge = m[5].matched ? std::stoi(m[5]) - 1 : -1;
    v.part = m[6].matched ? std::stoi(m[6]) - 1 : -1;
    v.surface = f.surface;
    out.surfaces.push_back(std::move(v));
  }
  return out;
}

}  // namespace sv::occ

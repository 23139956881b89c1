#include "shadowvol/local_frame.h"

#include <algorithm>

#include "shadowvol/tolerances.h"

namespace sv {

namespace {
/// Side poles within this of the side's first pole (relative to the diagonal) are one point.
constexpr double kSnapRel = 1e-12;
/// Rounding of the translation, in ulps of the original coordinates.
constexpr double kTranslationUlps = 4;
}  // namespace

LocalFrame localFrame(const BSplineSurface& s, const Light& light, double diag) {
  LocalFrame f;
  f.centre = s.poleBox().center();
  f.surface = s;
  BSplineSurface& local = f.surface;
  for (auto& P : local.poles) P = glm::dvec4((glm::dvec3(P) / P.w - f.centre) * P.w, P.w);
  const double snapTol = kSnapRel * std::max(diag, 1e-300) + 64 * tol::kMachineEpsilon * glm::length(f.centre);
  auto snapRow = [&](bool alongV, int idx) {
    const int n = alongV ? local.nv : local.nu;
    auto at = [&](int k) -> glm::dvec4& { return alongV ? local.hpole(idx, k) : local.hpole(k, idx); };
    const glm::dvec3 P0 = glm::dvec3(at(0)) / at(0).w;
    for (int k = 1; k < n; ++k)
      if (glm::length(glm::dvec3(at(k)) / at(k).w - P0) > snapTol) return;
    for (int k = 1; k < n; ++k) at(k) = glm::dvec4(P0 * at(k).w, at(k).w);
  };
  snapRow(true, 0);
  snapRow(true, local.nu - 1);
  snapRow(false, 0);
  snapRow(false, local.nv - 1);
  f.inputAbs = kTranslationUlps * tol::kMachineEpsilon * (glm::length(f.centre) + diag);
  f.light = light;
  if (light.kind == Light::Kind::Point) f.light.v = light.v - f.centre;
  return f;
}

}  // namespace sv

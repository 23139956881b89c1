#include "shadowvol/casting.h"

#include <algorithm>
#include <cmath>

namespace sv {

namespace {
/// Samples along the contour bounding its distance to a point light from below.
constexpr int kDistanceSamples = 512;
/// A point light closer than this to a contour (relative to the ruling length) lies on it.
constexpr double kLightOnContourRel = 1e-9;
}  // namespace

double castLength(const Box& b) {
  const double d = b.diagonal();
  const glm::dvec3 e = (b.hi - b.lo) + glm::dvec3(2 * d);
  return glm::length(e);
}

CastResult castContour(const Curve3& c, const Light& light, double length) {
  CastResult r;
  BSplineSurface& s = r.surface;
  s.degreeU = c.degree;
  s.degreeV = 1;
  s.knotsU = c.knots;
  s.knotsV = {0, 0, 1, 1};
  s.nu = c.poleCount();
  s.nv = 2;
  s.rational = c.rational;
  s.poles.resize(static_cast<size_t>(s.nu) * 2);
  if (light.kind == Light::Kind::Directional) {
    const double lv = glm::length(light.v);
    if (!(lv > 0) || !std::isfinite(lv)) {
      r.message = "zero-length or non-finite light direction";
      return r;
    }
    const glm::dvec3 step = light.v / lv * length;
    for (int i = 0; i < s.nu; ++i) {
      const glm::dvec4 P = c.poles[i];
      s.hpole(i, 0) = P;
      s.hpole(i, 1) = glm::dvec4(glm::dvec3(P) + P.w * step, P.w);
    }
  } else {
    const glm::dvec3 l = light.v;
    // min |C − l|: at most the sampled minimum; at least the distance to the pole box, which
    // contains the curve. Where the light is inside that box the sampled minimum, halved,
    // stands in (the rulings are then longer than needed, never shorter than ~length).
    double sampled = INFINITY;
    for (int k = 0; k <= kDistanceSamples; ++k) {
      const double t = c.firstParam() + (c.lastParam() - c.firstParam()) * k / kDistanceSamples;
      sampled = std::min(sampled, glm::length(c.eval(t) - l));
    }
    Box pb;
    for (int i = 0; i < c.poleCount(); ++i) pb.add(c.pole(i));
    const glm::dvec3 q = glm::clamp(l, pb.lo, pb.hi);
    const double boxDist = glm::length(q - l);
    const double dmin = boxDist > 0 ? boxDist : 0.5 * sampled;
    if (!(dmin > kLightOnContourRel * length)) {
      r.message = "the point light lies on the contour";
      return r;
    }
    const double S = length / dmin;
    for (int i = 0; i < s.nu; ++i) {
      const glm::dvec4 P = c.poles[i];
      s.hpole(i, 0) = P;
      s.hpole(i, 1) = glm::dvec4((1 + S) * glm::dvec3(P) - S * P.w * l, P.w);
    }
  }
  r.ok = s.isValid();
  if (!r.ok) r.message = "the cast surface is not a valid B-spline (non-finite poles)";
  return r;
}

}  // namespace sv

/// \file elementary_reparam.cpp
#include "elementary_reparam.h"

#include <ElSLib.hxx>
#include <GeomAdaptor_Surface.hxx>

#include <algorithm>
#include <cmath>

namespace sv::occ::detail {
namespace {

/// Points per direction at which make() checks σ against the surface.
constexpr int kCheckPoints = 5;
/// An angle this close (radians) outside the converted range is taken as inside it.
constexpr double kAngleSlack = 1e-9;

// The original surface's (u, v) of a point on it (ElSLib, closed form).
bool originalParameters(const GeomAdaptor_Surface& s, const gp_Pnt& P, double& u, double& v) {
  switch (s.GetType()) {
    case GeomAbs_Cylinder: ElSLib::Parameters(s.Cylinder(), P, u, v); return true;
    case GeomAbs_Cone: ElSLib::Parameters(s.Cone(), P, u, v); return true;
    case GeomAbs_Sphere: ElSLib::Parameters(s.Sphere(), P, u, v); return true;
    case GeomAbs_Torus: ElSLib::Parameters(s.Torus(), P, u, v); return true;
    default: return false;
  }
}

double nearest(double angle, double to) { return angle + 2 * M_PI * std::round((to - angle) / (2 * M_PI)); }

}  // namespace

double ElementaryReparam::Direction::map(double t) const {
  if (!angular) return a + b * t;
  // A periodic angle outside the converted range (beyond rounding) is brought into it; one
  // inside stays, so that a seam's two sides (θ0 and θ0 + 2π) keep their sides.
  if (period > 0 && (t < theta.front() - kAngleSlack || t > theta.back() + kAngleSlack))
    t = nearest(t, 0.5 * (theta.front() + theta.back()));
  const size_t m = theta.size() - 1;
  const size_t k = std::min(m - 1, static_cast<size_t>(std::max<std::ptrdiff_t>(
                                       0, std::upper_bound(theta.begin(), theta.end(), t) - theta.begin() - 1)));
  const double x = std::tan(0.5 * (t - theta[k]));
  const double tau = x / (p[k] - r[k] * x);
  return s[k] + tau * (s[k + 1] - s[k]);
}

gp_Pnt2d ElementaryReparam::map(const gp_Pnt2d& uv) const { return gp_Pnt2d(dirs_[0].map(uv.X()), dirs_[1].map(uv.Y())); }

std::shared_ptr<const ElementaryReparam> ElementaryReparam::make(const Handle(Geom_Surface)& original,
                                                                 const Handle(Geom_BSplineSurface)& converted, double u0,
                                                                 double u1, double v0, double v1, double tolerance) {
  const GeomAdaptor_Surface adaptor(original);
  const GeomAbs_SurfaceType type = adaptor.GetType();
  if (type != GeomAbs_Cylinder && type != GeomAbs_Cone && type != GeomAbs_Sphere && type != GeomAbs_Torus) return nullptr;
  auto out = std::make_shared<ElementaryReparam>();
  double su0, su1, sv0, sv1;
  converted->Bounds(su0, su1, sv0, sv1);
  const double mid[2] = {0.5 * (su0 + su1), 0.5 * (sv0 + sv1)};
  // The original parameter (direction d) of the B-spline's point at s along d, the other
  // parameter at the middle of its range.
  auto angleAt = [&](int d, double s) {
    const gp_Pnt P = d == 0 ? converted->Value(s, mid[1]) : converted->Value(mid[0], s);
    double u = 0, v = 0;
    originalParameters(adaptor, P, u, v);
    return d == 0 ? u : v;
  };
  for (int d = 0; d < 2; ++d) {
    Direction& dir = out->dirs_[d];
    dir.angular = d == 0 || type == GeomAbs_Sphere || type == GeomAbs_Torus;
    const int nk = d == 0 ? converted->NbUKnots() : converted->NbVKnots();
    for (int i = 1; i <= nk; ++i) dir.s.push_back(d == 0 ? converted->UKnot(i) : converted->VKnot(i));
    if (!dir.angular) {
      const double t0 = angleAt(d, dir.s.front()), t1 = angleAt(d, dir.s.back());
      if (t1 == t0) return nullptr;
      dir.b = (dir.s.back() - dir.s.front()) / (t1 - t0);
      dir.a = dir.s.front() - dir.b * t0;
      continue;
    }
    dir.period = (d == 0 ? original->IsUPeriodic() : original->IsVPeriodic()) ? 2 * M_PI : 0.0;
    // Angles at the knots, unwrapped from the face's lower bound along the knots (a circular
    // span's knot interval equals its angle up to a segmenting shift, and a re-origined
    // B-spline starts at 0), and each span's Möbius map from the angle at its middle.
    const double lower = d == 0 ? u0 : v0;
    dir.theta.push_back(nearest(angleAt(d, dir.s.front()), lower));
    for (size_t k = 1; k < dir.s.size(); ++k)
      dir.theta.push_back(nearest(angleAt(d, dir.s[k]), dir.theta[k - 1] + (dir.s[k] - dir.s[k - 1])));
    for (size_t k = 0; k + 1 < dir.s.size(); ++k) {
      const double sm = 0.5 * (dir.s[k] + dir.s[k + 1]);
      const double xm = std::tan(0.5 * (nearest(angleAt(d, sm), dir.theta[k] + (sm - dir.s[k])) - dir.theta[k]));
      const double xb = std::tan(0.5 * (dir.theta[k + 1] - dir.theta[k]));
      if (!(xb > 0) || xm == xb) return nullptr;
      const double r = (xb - 2 * xm) / (xm - xb);
      dir.r.push_back(r);
      dir.p.push_back(xb * (1 + r));
    }
    if (!std::is_sorted(dir.theta.begin(), dir.theta.end())) return nullptr;
  }
  // Check: S_bs(σ(u, v)) = S(u, v) over the face's bounds.
  for (int i = 0; i < kCheckPoints; ++i)
    for (int j = 0; j < kCheckPoints; ++j) {
      const double u = u0 + (u1 - u0) * i / (kCheckPoints - 1), v = v0 + (v1 - v0) * j / (kCheckPoints - 1);
      const gp_Pnt2d st = out->map(gp_Pnt2d(u, v));
      if (converted->Value(st.X(), st.Y()).Distance(original->Value(u, v)) > tolerance) return nullptr;
    }
  return out;
}

}  // namespace sv::occ::detail

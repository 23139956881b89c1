/// \file face_area.cpp
#include "face_area.h"

#include <BRepAdaptor_Curve2d.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Wire.hxx>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

namespace sv::occ::detail {
namespace {

/// Recursion depth limit of the adaptive rule (2^-kMaxDepth of an interval).
constexpr int kMaxDepth = 40;

// Gauss–Kronrod 7/15 nodes and weights on [−1, 1] (Kronrod nodes x[0..7], x[1,3,5] are Gauss).
constexpr std::array<double, 8> kX{0.991455371120812639, 0.949107912342758525, 0.864864423359769073, 0.741531185599394440,
                                   0.586087235467691130, 0.405845151377397167, 0.207784955007898468, 0.0};
constexpr std::array<double, 8> kWK{0.022935322010529225, 0.063092092629978553, 0.104790010322250184, 0.140653259715525919,
                                    0.169004726639267903, 0.190350578064785410, 0.204432940075298892, 0.209482141084727828};
constexpr std::array<double, 4> kWG{0.129484966168869693, 0.279705391489276668, 0.381830050505118945, 0.417959183673469388};

/// Adaptive Gauss–Kronrod of f over [a, b] to |error| ≤ eps·|result| + absEps.
template <class F>
double adapt(const F& f, double a, double b, double eps, double absEps, int depth = 0) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = kWK[7] * fc, g = kWG[3] * fc;
  for (int i = 0; i < 7; ++i) {
    const double s = f(c - h * kX[i]) + f(c + h * kX[i]);
    k += kWK[i] * s;
    if (i % 2 == 1) g += kWG[i / 2] * s;
  }
  k *= h;
  g *= h;
  if (std::abs(k - g) <= eps * std::abs(k) + absEps || depth >= kMaxDepth || !(std::abs(h) > 0)) return k;
  return adapt(f, a, c, eps, 0.5 * absEps, depth + 1) + adapt(f, c, b, eps, 0.5 * absEps, depth + 1);
}

/// Breakpoints of [a, b]: a, the knots inside, b.
std::vector<double> breaks(double a, double b, const TColStd_Array1OfReal& knots) {
  std::vector<double> out{a};
  for (int i = knots.Lower(); i <= knots.Upper(); ++i)
    if (knots(i) > std::min(a, b) && knots(i) < std::max(a, b)) out.push_back(knots(i));
  out.push_back(b);
  if (b < a) std::sort(out.begin() + 1, out.end() - 1, std::greater<double>());
  else std::sort(out.begin() + 1, out.end() - 1);
  return out;
}

}  // namespace

double faceAreaGreen(const TopoDS_Face& face, double epsRel) {
  const TopoDS_Face F = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
  BRepAdaptor_Surface S(F, false);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(F, u0, u1, v0, v1);
  // Surface knots (where the integrand's third derivative may jump): the inner integral runs
  // along the direction with fewer spans inside the face, the outer one along the pcurves.
  const int nu = S.NbUIntervals(GeomAbs_C3), nv = S.NbVIntervals(GeomAbs_C3);
  TColStd_Array1OfReal uk(1, nu + 1), vk(1, nv + 1);
  S.UIntervals(uk, GeomAbs_C3);
  S.VIntervals(vk, GeomAbs_C3);
  const bool alongU = breaks(u0, u1, uk).size() <= breaks(v0, v1, vk).size();
  auto jac = [&](double u, double v) {
    gp_Pnt p;
    gp_Vec du, dv;
    S.D1(u, v, p, du, dv);
    return du.Crossed(dv).Magnitude();
  };
  // A scale for the absolute floors: the Jacobian at the middle of the bounds times their area.
  const double scale = std::max(jac(0.5 * (u0 + u1), 0.5 * (v0 + v1)), 1e-300) * (u1 - u0) * (v1 - v0);
  // ∬ f du dv = ∮ G dv with G = ∫ from u0 to u of f ds; or = −∮ H du with H = ∫ from v0 to v.
  auto inner = [&](double u, double v) {
    double sum = 0;
    const std::vector<double> b = alongU ? breaks(u0, u, uk) : breaks(v0, v, vk);
    const double floor = 1e-3 * epsRel * scale / (alongU ? v1 - v0 : u1 - u0);
    for (size_t i = 0; i + 1 < b.size(); ++i)
      sum += alongU ? adapt([&](double s) { return jac(s, v); }, b[i], b[i + 1], epsRel, floor)
                    : adapt([&](double s) { return jac(u, s); }, b[i], b[i + 1], epsRel, floor);
    return sum;
  };
  // ∫ of the outer integrand along a pcurve piece, or along the straight uv segment closing a
  // gap between consecutive pcurves (edges meet at vertices within their tolerance, not exactly
  // in uv; an open loop would make the result depend on u₀ by G times the gap).
  auto along = [&](const std::function<void(double, gp_Pnt2d&, gp_Vec2d&)>& curve, double a, double b) {
    return adapt(
        [&](double t) {
          gp_Pnt2d p;
          gp_Vec2d d;
          curve(t, p, d);
          const double w = alongU ? d.Y() : -d.X();
          return w == 0 ? 0.0 : inner(p.X(), p.Y()) * w;
        },
        a, b, epsRel, 1e-3 * epsRel * scale);
  };
  auto segment = [&](const gp_Pnt2d& a, const gp_Pnt2d& b) {
    if (a.SquareDistance(b) == 0) return 0.0;
    const gp_Vec2d ab(a, b);
    return along([&](double s, gp_Pnt2d& p, gp_Vec2d& d) { p = a.Translated(ab * s), d = ab; }, 0, 1);
  };
  double area = 0;
  for (TopExp_Explorer wx(F, TopAbs_WIRE); wx.More(); wx.Next()) {
    bool first = true;
    gp_Pnt2d start, last;
    for (BRepTools_WireExplorer ex(TopoDS::Wire(wx.Current()), F); ex.More(); ex.Next()) {
      const TopoDS_Edge E = ex.Current();
      if (E.Orientation() == TopAbs_INTERNAL || E.Orientation() == TopAbs_EXTERNAL) continue;
      BRepAdaptor_Curve2d c(E, F);
      const double t0 = c.FirstParameter(), t1 = c.LastParameter();
      const bool reversed = E.Orientation() == TopAbs_REVERSED;
      const gp_Pnt2d from = c.Value(reversed ? t1 : t0), to = c.Value(reversed ? t0 : t1);
      if (first) start = from;
      else area += segment(last, from);
      first = false;
      last = to;
      const int nt = c.NbIntervals(GeomAbs_C3);
      TColStd_Array1OfReal tk(1, nt + 1);
      c.Intervals(tk, GeomAbs_C3);
      const std::vector<double> b = breaks(t0, t1, tk);
      double e = 0;
      for (size_t i = 0; i + 1 < b.size(); ++i)
        e += along([&](double t, gp_Pnt2d& p, gp_Vec2d& d) { c.D1(t, p, d); }, b[i], b[i + 1]);
      area += reversed ? -e : e;
    }
    if (!first) area += segment(last, start);
  }
  return std::abs(area);
}

}  // namespace sv::occ::detail

/// \file geom_conversion.cpp
#include "geom_conversion.h"

#include <Geom2dConvert.hxx>
#include <Geom2d_BezierCurve.hxx>
#include <Geom2d_Conic.hxx>
#include <Geom2d_Line.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomConvert.hxx>
#include <Precision.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_Line.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <TColgp_Array2OfPnt.hxx>

#include <cmath>
#include <vector>

#include "glm_occt.h"

namespace sv::occ::detail {
namespace {

// Distinct knots and multiplicities of a flat knot sequence (exact equality: the project's
// knot vectors are copies, not recomputed values).
void splitKnots(const std::vector<double>& flat, TColStd_Array1OfReal& knots, TColStd_Array1OfInteger& mults) {
  std::vector<double> k;
  std::vector<int> m;
  for (double t : flat) {
    if (!k.empty() && t == k.back())
      ++m.back();
    else {
      k.push_back(t);
      m.push_back(1);
    }
  }
  knots.Resize(1, static_cast<int>(k.size()), false);
  mults.Resize(1, static_cast<int>(m.size()), false);
  for (size_t i = 0; i < k.size(); ++i) {
    knots.SetValue(static_cast<int>(i) + 1, k[i]);
    mults.SetValue(static_cast<int>(i) + 1, m[i]);
  }
}

std::vector<double> flatKnots(const TColStd_Array1OfReal& seq) {
  std::vector<double> out;
  out.reserve(seq.Length());
  for (int i = seq.Lower(); i <= seq.Upper(); ++i) out.push_back(seq.Value(i));
  return out;
}

// Clamp an OCCT curve in place (periodic or unclamped end knots; see clampedBSpline for surfaces).
template <class C>
void clampEnds(const C& b) {
  if (b.IsNull()) return;
  if (b->IsPeriodic()) b->SetNotPeriodic();
  if (b->Multiplicity(1) <= b->Degree() || b->Multiplicity(b->NbKnots()) <= b->Degree())
    b->Segment(b->FirstParameter(), b->LastParameter());
}

}  // namespace

Handle(Geom_BSplineSurface) clampedBSpline(const Handle(Geom_Surface)& s) {
  Handle(Geom_BSplineSurface) b = Handle(Geom_BSplineSurface)::DownCast(s);
  if (b.IsNull()) {
    b = GeomConvert::SurfaceToBSplineSurface(s);
    if (b.IsNull()) return b;
  } else {
    b = Handle(Geom_BSplineSurface)::DownCast(b->Copy());
  }
  // Periodic directions are unwrapped (same parameterisation). OCCT's non-periodic
  // B-splines may still be unclamped (end multiplicity below degree + 1, e.g. after
  // SetUNotPeriodic or for uniform splines in the file): segmenting to the bounds clamps them.
  if (b->IsUPeriodic()) b->SetUNotPeriodic();
  if (b->IsVPeriodic()) b->SetVNotPeriodic();
  const int nku = b->NbUKnots(), nkv = b->NbVKnots();
  if (b->UMultiplicity(1) <= b->UDegree() || b->UMultiplicity(nku) <= b->UDegree() ||
      b->VMultiplicity(1) <= b->VDegree() || b->VMultiplicity(nkv) <= b->VDegree()) {
    double u0, u1, v0, v1;
    b->Bounds(u0, u1, v0, v1);
    b->Segment(u0, u1, v0, v1);
  }
  return b;
}

Handle(Geom2d_BSplineCurve) clampedBSpline(const Handle(Geom2d_Curve)& c, double t0, double t1) {
  // Find the basis, to choose a conversion that keeps the parameter.
  Handle(Geom2d_Curve) basis = c;
  while (auto tc = Handle(Geom2d_TrimmedCurve)::DownCast(basis)) basis = tc->BasisCurve();
  Handle(Geom2d_TrimmedCurve) trimmed = new Geom2d_TrimmedCurve(c, t0, t1);
  Handle(Geom2d_BSplineCurve) b;
  if (basis->IsKind(STANDARD_TYPE(Geom2d_Conic)))
    b = Geom2dConvert::CurveToBSplineCurve(trimmed, Convert_Polynomial);
  else
    b = Geom2dConvert::CurveToBSplineCurve(trimmed);
  clampEnds(b);
  return b;
}

Handle(Geom2d_BSplineCurve) exactBSpline(const Handle(Geom2d_Curve)& c, double t0, double t1) {
  Handle(Geom2d_BSplineCurve) b = Geom2dConvert::CurveToBSplineCurve(new Geom2d_TrimmedCurve(c, t0, t1));
  clampEnds(b);
  return b;
}

Handle(Geom_BSplineCurve) clampedBSpline(const Handle(Geom_Curve)& c, double t0, double t1) {
  // Conics too go through the default (Convert_TgtThetaOver2) conversion: exact, on [t0, t1],
  // the conic's parameter at the knots. Convert_Polynomial would give a curve on [0, 1] whose
  // parameter drifts from the conic's by ~1e-3 of the radius over a quarter circle.
  Handle(Geom_TrimmedCurve) trimmed = new Geom_TrimmedCurve(c, t0, t1);
  Handle(Geom_BSplineCurve) b = GeomConvert::CurveToBSplineCurve(trimmed);
  clampEnds(b);
  return b;
}

BSplineSurface toSv(const Handle(Geom_BSplineSurface)& s) {
  BSplineSurface out;
  out.degreeU = s->UDegree();
  out.degreeV = s->VDegree();
  out.nu = s->NbUPoles();
  out.nv = s->NbVPoles();
  TColStd_Array1OfReal ku(1, out.nu + out.degreeU + 1), kv(1, out.nv + out.degreeV + 1);
  s->UKnotSequence(ku);
  s->VKnotSequence(kv);
  out.knotsU = flatKnots(ku);
  out.knotsV = flatKnots(kv);
  out.rational = s->IsURational() || s->IsVRational();
  out.poles.resize(static_cast<size_t>(out.nu) * out.nv);
  // Row-major along u, 0-based: poles[i * nv + j] = (w·P, w) of OCCT pole (i+1, j+1).
  for (int i = 0; i < out.nu; ++i)
    for (int j = 0; j < out.nv; ++j) {
      const double w = out.rational ? s->Weight(i + 1, j + 1) : 1.0;
      out.hpole(i, j) = glm::dvec4(w * toGlm(s->Pole(i + 1, j + 1)), w);
    }
  return out;
}

namespace {

/// OCCT 2D or 3D B-spline curve → the project's homogeneous curve (0-based, flat knots).
template <int Dim, class OcctCurve>
BSplineCurve<Dim> curveToSv(const OcctCurve& c) {
  BSplineCurve<Dim> out;
  out.degree = c->Degree();
  const int n = c->NbPoles();
  TColStd_Array1OfReal k(1, n + out.degree + 1);
  c->KnotSequence(k);
  out.knots = flatKnots(k);
  out.rational = c->IsRational();
  out.poles.resize(n);
  for (int i = 0; i < n; ++i) {
    const double w = out.rational ? c->Weight(i + 1) : 1.0;
    out.poles[i] = typename BSplineCurve<Dim>::HPoint(w * toGlm(c->Pole(i + 1)), w);
  }
  return out;
}

}  // namespace

Curve2 toSv(const Handle(Geom2d_BSplineCurve)& c) { return curveToSv<2>(c); }

Curve3 toSv(const Handle(Geom_BSplineCurve)& c) { return curveToSv<3>(c); }

Handle(Geom_BSplineSurface) toOcct(const BSplineSurface& s) {
  TColgp_Array2OfPnt poles(1, s.nu, 1, s.nv);
  TColStd_Array2OfReal weights(1, s.nu, 1, s.nv);
  for (int i = 0; i < s.nu; ++i)
    for (int j = 0; j < s.nv; ++j) {
      const glm::dvec4& h = s.hpole(i, j);
      poles.SetValue(i + 1, j + 1, toPnt(glm::dvec3(h) / h.w));
      weights.SetValue(i + 1, j + 1, h.w);
    }
  TColStd_Array1OfReal ku(1, 1), kv(1, 1);
  TColStd_Array1OfInteger mu(1, 1), mv(1, 1);
  splitKnots(s.knotsU, ku, mu);
  splitKnots(s.knotsV, kv, mv);
  if (s.rational) return new Geom_BSplineSurface(poles, weights, ku, kv, mu, mv, s.degreeU, s.degreeV);
  return new Geom_BSplineSurface(poles, ku, kv, mu, mv, s.degreeU, s.degreeV);
}

Handle(Geom_BSplineCurve) toOcct(const Curve3& c) {
  const int n = c.poleCount();
  TColgp_Array1OfPnt poles(1, n);
  TColStd_Array1OfReal weights(1, n);
  for (int i = 0; i < n; ++i) {
    const glm::dvec4& h = c.poles[i];
    poles.SetValue(i + 1, toPnt(glm::dvec3(h) / h.w));
    weights.SetValue(i + 1, h.w);
  }
  TColStd_Array1OfReal k(1, 1);
  TColStd_Array1OfInteger m(1, 1);
  splitKnots(c.knots, k, m);
  if (c.rational) return new Geom_BSplineCurve(poles, weights, k, m, c.degree);
  return new Geom_BSplineCurve(poles, k, m, c.degree);
}

Handle(Geom2d_BSplineCurve) toOcct(const Curve2& c) {
  const int n = c.poleCount();
  TColgp_Array1OfPnt2d poles(1, n);
  TColStd_Array1OfReal weights(1, n);
  for (int i = 0; i < n; ++i) {
    const glm::dvec3& h = c.poles[i];
    poles.SetValue(i + 1, gp_Pnt2d(h.x / h.z, h.y / h.z));
    weights.SetValue(i + 1, h.z);
  }
  TColStd_Array1OfReal k(1, 1);
  TColStd_Array1OfInteger m(1, 1);
  splitKnots(c.knots, k, m);
  if (c.rational) return new Geom2d_BSplineCurve(poles, weights, k, m, c.degree);
  return new Geom2d_BSplineCurve(poles, k, m, c.degree);
}

}  // namespace sv::occ::detail

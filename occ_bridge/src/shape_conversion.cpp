/// \file shape_conversion.cpp
#include "shape_conversion.h"

#include <BRepAdaptor_Surface.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRep_Builder.hxx>
#include <TopoDS_Compound.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Bnd_Box2d.hxx>
#include <GeomProjLib.hxx>
#include <Precision.hxx>
#include <ElSLib.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <ShapeConstruct_ProjectCurveOnSurface.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_Circle.hxx>
#include <Geom2d_Line.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_Circle.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_ElementarySurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <GeomConvert.hxx>
#include <BSplCLib.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Iterator.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Vec2d.hxx>

#include <algorithm>
#include <array>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <vector>

#include "geom_conversion.h"
#include "glm_occt.h"
#include "occ_tolerances.h"
#include "occt_guard.h"
#include "pcurve_fit.h"
#include "shadowvol/parallel_for.h"
#include "shadowvol/surface_box.h"
#include "shadowvol/validation.h"

namespace sv::occ::detail {
using namespace sv::occ::tol;  // the bridge's tolerances (occ_tolerances.h)
namespace {

/// Samples and bisections of addKnotCrossings.
constexpr int kCrossingSamples = 64;
constexpr int kCrossingBisections = 40;

/// Samples of the same-parameter checks below (evenly spaced, ends included).
constexpr int kGapSamples = 16;

// Worst same-parameter distance |C(t) − S(p(t))| over [t0, t1], with (u, v) clamped to the
// surface's domain as the project evaluates (OCCT would extrapolate a B-spline beyond it).
double sameParameterGap(const Handle(Geom_Curve)& C, const Handle(Geom2d_Curve)& p, const Handle(Geom_Surface)& S,
                        double t0, double t1) {
  double u0, u1, v0, v1;
  S->Bounds(u0, u1, v0, v1);
  const bool clamp = !Precision::IsInfinite(u0) && !Precision::IsInfinite(u1) && !Precision::IsInfinite(v0) &&
                     !Precision::IsInfinite(v1);
  double worst = 0;
  for (int k = 0; k <= kGapSamples; ++k) {
    const double t = t0 + (t1 - t0) * k / kGapSamples;
    gp_Pnt2d uv = p->Value(t);
    if (clamp) uv.SetCoord(std::clamp(uv.X(), u0, u1), std::clamp(uv.Y(), v0, v1));
    worst = std::max(worst, S->Value(uv.X(), uv.Y()).Distance(C->Value(t)));
  }
  return worst;
}

// The gap a co-edge may have after conversion: that of the original co-edge (edge `original`
// with the orientation of `converted` on the FORWARD original face), grown by kGapGrowth.
// The same-parameter gap of the original co-edge (edge `original` with `orientation` on the
// FORWARD original face), measured; 0 without a 3D curve or pcurve.
double originalGap(const TopoDS_Edge& original, TopAbs_Orientation orientation, const TopoDS_Face& originalFace) {
  const TopoDS_Edge e = TopoDS::Edge(original.Oriented(orientation));
  double t0, t1, a, b;
  const Handle(Geom_Curve) C = BRep_Tool::Curve(e, t0, t1);
  const Handle(Geom2d_Curve) p = BRep_Tool::CurveOnSurface(e, originalFace, a, b);
  return C.IsNull() || p.IsNull() ? 0.0 : sameParameterGap(C, p, BRep_Tool::Surface(originalFace), t0, t1);
}

// originalGap of co-edge e of the converted face cf (its original edge, e's orientation, on the
// FORWARD original face), measured on the first call for the co-edge (gap < 0) and kept in gap.
double coedgeGap(const ConvertedFace& cf, const TopoDS_Edge& e, const TopoDS_Face& originalFwd, double& gap) {
  if (gap < 0) gap = originalGap(TopoDS::Edge(cf.origin.Find(e)), e.Orientation(), originalFwd);
  return gap;
}

// The gap a co-edge may have after conversion: that of the original co-edge (or the edge's
// tolerance, whichever is larger), grown by kGapGrowth, floored by kConvertedGapRelative of
// the face's size. A direct conversion (convertFaceDirect) keeps the original pcurve up to an
// exact conversion or a fit within kPcurveFitRelative of the face's size, or replaces it by a
// closer one (directPcurve): its allowance is the measured gap grown by kGapGrowth plus that
// fit, without the tolerance or the floor (a pcurve off its curve's parameter stays well
// inside those).
// gap: originalGap of the co-edge.
double allowedGap(double gap, const TopoDS_Edge& original, TopAbs_Orientation orientation, double faceSize,
                  bool direct) {
  if (direct) return kGapGrowth * gap + Precision::Confusion() + kPcurveFitRelative * faceSize;
  const double tolerance = BRep_Tool::Tolerance(TopoDS::Edge(original.Oriented(orientation)));
  return std::max(kGapGrowth * std::max(gap, tolerance) + Precision::Confusion(), kConvertedGapRelative * faceSize);
}

// Where the pcurve `along` (the original one, whose 3D curve keeps its parameter) crosses the
// interior knot lines knotsU, knotsV (in along's parameters; directions in which `original`, if
// given, is periodic skipped), added to `breaks`: a fit through a knot line — where the
// surface's higher derivatives jump, or σ changes span — converges fast only with a break
// there (the foot points of a 3D curve cross the surface's knot lines close by). Found by sign
// changes between kCrossingSamples samples and bisection.
std::vector<double> knotsOf(const Handle(Geom_BSplineSurface)& s, bool inU) {
  std::vector<double> out;
  for (int i = 1; i <= (inU ? s->NbUKnots() : s->NbVKnots()); ++i) out.push_back(inU ? s->UKnot(i) : s->VKnot(i));
  return out;
}

void addKnotCrossings(const std::vector<double>& knotsU, const std::vector<double>& knotsV,
                      const Handle(Geom_Surface)& original, const std::function<gp_Pnt2d(double)>& along, double t0,
                      double t1, std::vector<double>& breaks) {
  std::vector<gp_Pnt2d> q(kCrossingSamples + 1);
  for (int i = 0; i <= kCrossingSamples; ++i) q[i] = along(t0 + (t1 - t0) * i / kCrossingSamples);
  for (int dir = 0; dir < 2; ++dir) {
    if (!original.IsNull() && (dir == 0 ? original->IsUPeriodic() : original->IsVPeriodic())) continue;
    const std::vector<double>& knots = dir == 0 ? knotsU : knotsV;
    for (size_t k = 1; k + 1 < knots.size(); ++k) {
      const double knot = knots[k];
      for (int i = 0; i < kCrossingSamples; ++i) {
        const double c0 = q[i].Coord(dir + 1) - knot, c1 = q[i + 1].Coord(dir + 1) - knot;
        if ((c0 < 0) == (c1 < 0) || c0 == 0) continue;
        double lo = t0 + (t1 - t0) * i / kCrossingSamples, hi = t0 + (t1 - t0) * (i + 1) / kCrossingSamples;
        for (int it = 0; it < kCrossingBisections; ++it) {
          const double mid = 0.5 * (lo + hi);
          ((along(mid).Coord(dir + 1) - knot < 0) == (c0 < 0) ? lo : hi) = mid;
        }
        breaks.push_back(0.5 * (lo + hi));
      }
    }
  }
}

// The pcurve of c3 on the plane of a plane face: c3's own poles in the plane's (u, v) (the
// plane's parameterisation is an orthonormal affine map, so a rational B-spline projects to one
// with the same knots and weights): same-parameter with c3 by construction, and the orthogonal
// projection NurbsConvert's ProjLib_ComputeApprox makes of a 3D curve on a plane.
Handle(Geom2d_BSplineCurve) planePcurve(const gp_Pln& plane, const Handle(Geom_BSplineCurve)& c3) {
  const int n = c3->NbPoles();
  TColgp_Array1OfPnt2d poles(1, n);
  TColStd_Array1OfReal weights(1, n);
  for (int i = 1; i <= n; ++i) {
    double u = 0, v = 0;
    ElSLib::Parameters(plane, c3->Pole(i), u, v);
    poles.SetValue(i, gp_Pnt2d(u, v));
    weights.SetValue(i, c3->Weight(i));
  }
  TColStd_Array1OfReal knots(1, c3->NbKnots());
  TColStd_Array1OfInteger mults(1, c3->NbKnots());
  c3->Knots(knots);
  c3->Multiplicities(mults);
  if (c3->IsRational()) return new Geom2d_BSplineCurve(poles, weights, knots, mults, c3->Degree());
  return new Geom2d_BSplineCurve(poles, knots, mults, c3->Degree());
}

// The pcurve of a direct face's co-edge (convertFaceDirect: `p` on [a, b] is the original
// pcurve) on the model's range [t0, t1], same-parameter with the model's 3D curve c3 (null for
// degenerate edges) converted from the original `curve`, made as NurbsConvert makes it but
// exactly where it can be:
// - on a plane, c3 projected (planePcurve);
// - when the original co-edge's gap `gap` exceeds kKeepGapRelative of the face's size, the fit
//   (pcurve_fit.h) of the foot points of c3 on the surface (found from p∘ψ below), breaking
//   where p crosses the surface's knot lines (NurbsConvert re-approximates such pcurves);
// - under a 3D curve that keeps its parameter (or none), a line, B-spline or Bezier pcurve
//   converted exactly (NurbsConvert copies those);
// - else the fit of p∘ψ, ψ the conic's parameter of c3 (identity for a 3D curve that keeps
//   its parameter);
// - on an elementary surface (cf.reparam), either of the last two mapped by σ, breaking where
//   it crosses the angles of σ's pieces.
// Null with `why` set when none of these applies or the fit fails (the face then goes through
// NurbsConvert).
Handle(Geom2d_BSplineCurve) directPcurve(const ConvertedFace& cf, const Handle(Geom_Curve)& curve,
                                         const Handle(Geom_BSplineCurve)& c3, const Handle(Geom2d_Curve)& p, double a,
                                         double b, double t0, double t1, double gap, std::string& why) {
  const ParameterKind k3 = curve.IsNull() ? ParameterKind::Kept : parameterKind(curve);
  const ParameterKind k2 = parameterKind(p);
  if (k3 == ParameterKind::Other || k2 == ParameterKind::Other || (k3 == ParameterKind::Conic && c3.IsNull())) {
    why = "an edge's curve or pcurve is neither a line, conic, B-spline nor Bezier curve";
    return Handle(Geom2d_BSplineCurve)();
  }
  const Handle(Geom_Surface) original = BRep_Tool::Surface(cf.converted);
  if (const auto plane = Handle(Geom_Plane)::DownCast(original); !plane.IsNull() && !c3.IsNull())
    return planePcurve(plane->Pln(), c3);
  Handle(Geom2d_Curve) basis = p;
  while (auto t = Handle(Geom2d_TrimmedCurve)::DownCast(basis)) basis = t->BasisCurve();
  const bool project = !c3.IsNull() && gap > kKeepGapRelative * cf.size;
  if (!project && !cf.reparam && k3 == ParameterKind::Kept && k2 == ParameterKind::Kept) {
    Handle(Geom2d_BSplineCurve) pc = exactBSpline(p, a, b);
    if (pc.IsNull()) why = "a pcurve could not be converted to a B-spline";
    return pc;
  }
  // q(t) = p(a + (ψ(t) − t0)(b − a)/(t1 − t0)), or the foot point of c3(t) found from there.
  const GeomAdaptor_Surface onOriginal(original);
  auto along = [&](double t) {
    const double psi = k3 == ParameterKind::Conic ? conicParameter(curve, c3, t) : t;
    return p->Value(a + (psi - t0) * (b - a) / (t1 - t0));
  };
  // On the original surface: q, or the foot point of c3(t) found from there; on the
  // converted one: that, or its image by σ (an elementary surface).
  auto onFace = [&](double t) { return project ? footPoint(onOriginal, c3->Value(t), along(t)) : along(t); };
  auto exact = [&](double t) { return cf.reparam ? cf.reparam->map(onFace(t)) : onFace(t); };
  // Breaks where q's smoothness changes: the knots of c3, and where ψ reaches a knot of p.
  std::vector<double> breaks{t0, t1};
  if (!c3.IsNull())
    for (int i = 1; i <= c3->NbKnots(); ++i) breaks.push_back(c3->Knot(i));
  if (const auto pb = Handle(Geom2d_BSplineCurve)::DownCast(basis); !pb.IsNull())
    for (int i = 1; i <= pb->NbKnots(); ++i) {
      const double target = t0 + (pb->Knot(i) - a) * (t1 - t0) / (b - a);  // in ψ's range
      if (!(target > t0 && target < t1)) continue;
      breaks.push_back(k3 == ParameterKind::Conic ? inverseConicParameter(curve, c3, target, t0, t1) : target);
    }
  if (project && !cf.reparam)
    addKnotCrossings(knotsOf(cf.surface, true), knotsOf(cf.surface, false), original, along, t0, t1, breaks);
  if (cf.reparam) addKnotCrossings(cf.reparam->breaks(0), cf.reparam->breaks(1), Handle(Geom_Surface)(), onFace, t0, t1, breaks);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::remove_if(breaks.begin(), breaks.end(), [&](double x) { return x < t0 || x > t1; }), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(),
                           [&](double x, double y) { return y - x <= kBreakMerge * (t1 - t0); }),
               breaks.end());
  breaks.back() = t1;
  // The fit's tolerance: its stated fraction of the face's size, or a share of what the
  // check after it (allowedGap) tolerates beyond the file's own gap, if that is more.
  const double slack = (kGapGrowth - 1) * gap + Precision::Confusion();
  const double tolerance =
      std::max((project ? kProjectionFitRelative : kPcurveFitRelative) * cf.size, kFitShareOfSlack * slack);
  Handle(Geom2d_BSplineCurve) pc = fittedPcurve(exact, breaks, cf.surface, tolerance);
  if (pc.IsNull()) why = "a pcurve following its 3D curve's B-spline parameter could not be fitted";
  return pc;
}

// Co-edges of a wire in traversal order: BRepTools_WireExplorer when it visits every edge of
// the wire, else the stored order (wires BRepTools_WireExplorer cannot chain).
std::vector<TopoDS_Edge> orderedEdges(const TopoDS_Wire& wire, const TopoDS_Face& face) {
  std::vector<TopoDS_Edge> stored, chained;
  for (TopoDS_Iterator it(wire); it.More(); it.Next())
    if (it.Value().ShapeType() == TopAbs_EDGE) stored.push_back(TopoDS::Edge(it.Value()));
  for (BRepTools_WireExplorer wex(wire, face); wex.More(); wex.Next()) chained.push_back(wex.Current());
  return chained.size() == stored.size() ? chained : stored;
}

// Map the knots of c affinely from [a, b] onto [t0, t1] (the curve's shape is unchanged).
void remapRange(const Handle(Geom2d_BSplineCurve)& c, double a, double b, double t0, double t1) {
  TColStd_Array1OfReal k(1, c->NbKnots());
  c->Knots(k);
  for (int i = k.Lower(); i <= k.Upper(); ++i) k.SetValue(i, t0 + (k.Value(i) - a) * (t1 - t0) / (b - a));
  c->SetKnots(k);
}

// Shift a pcurve on a periodic surface by whole periods so that its middle is in [lo, hi]
// (period 0: not periodic in that direction).
void shiftIntoPeriod(const Handle(Geom2d_BSplineCurve)& c, double periodU, double periodV, double u0, double u1,
                     double v0, double v1) {
  const gp_Pnt2d mid = c->Value(0.5 * (c->FirstParameter() + c->LastParameter()));
  auto shift = [](double x, double lo, double hi, double period) {
    const double slack = kPeriodSlack * period;
    if (period <= 0 || (x >= lo - slack && x <= hi + slack)) return 0.0;
    return -std::floor((x - lo) / period) * period;
  };
  const double du = shift(mid.X(), u0, u1, periodU);
  const double dv = shift(mid.Y(), v0, v1, periodV);
  if (du != 0.0 || dv != 0.0) c->Translate(gp_Vec2d(du, dv));
}

/// The ways projectedPcurve projects a 3D curve, in the order convertShape tries them.
constexpr int kProjectionMethods = 2;

// The pcurve of the 3D curve C on [t0, t1] on the surface S, as a clamped B-spline on [t0, t1],
// by method 0, GeomProjLib::Curve2d, or 1, ShapeConstruct_ProjectCurveOnSurface, which also
// copes with curves that end on the boundary of a closed surface's domain (GeomProjLib's
// approximation gives up on some of those, e.g. an arc from the seam of a full cylinder).
// Null if the method fails. Callers run this inside guarded().
Handle(Geom2d_BSplineCurve) projectedPcurve(int method, const Handle(Geom_Curve)& C, double t0, double t1,
                                            const Handle(Geom_Surface)& S) {
  Handle(Geom2d_Curve) raw;
  if (method == 0) {
    raw = GeomProjLib::Curve2d(C, t0, t1, S);
  } else {
    Handle(ShapeConstruct_ProjectCurveOnSurface) pcos = new ShapeConstruct_ProjectCurveOnSurface;
    pcos->Init(S, Precision::Confusion());
    Handle(Geom_Curve) c3 = C;
    if (!pcos->Perform(c3, t0, t1, raw)) raw.Nullify();
  }
  return raw.IsNull() ? Handle(Geom2d_BSplineCurve)() : clampedBSpline(raw, t0, t1);
}

/// The ways a face is converted, in the order convertShape tries them.
enum class Method { Direct, NurbsConvert, Projection };

std::string methodName(Method m) {
  switch (m) {
    case Method::Direct: return "direct";
    case Method::NurbsConvert: return "NurbsConvert";
    case Method::Projection: return "fallback";
  }
  return "?";
}

/// A face and its co-edges built aside (convertShape): loop entries index `coedges`, CoEdge::face
/// is unset; commit rebases both.
struct FaceBuild {
  Face face;
  std::vector<CoEdge> coedges;
  std::vector<std::pair<int, Edge>> edgeCurves;  ///< edges this build took its own 3D curve for
  std::string error;                             ///< why the face failed; empty on success
};

bool sameCurve(const Curve3& a, const Curve3& b) {
  return a.degree == b.degree && a.rational == b.rational && a.knots == b.knots && a.poles == b.poles;
}

// Same range and same 3D curve (or both without), bit for bit.
bool sameEdgeCurve(const Edge& a, const Edge& b) {
  if (a.t0 != b.t0 || a.t1 != b.t1 || a.curve.has_value() != b.curve.has_value()) return false;
  return !a.curve || sameCurve(*a.curve, *b.curve);
}

}  // namespace

SurfaceType surfaceTypeOf(const TopoDS_Face& face) {
  switch (BRepAdaptor_Surface(face, false).GetType()) {
    case GeomAbs_Plane: return SurfaceType::Plane;
    case GeomAbs_Cylinder: return SurfaceType::Cylinder;
    case GeomAbs_Cone: return SurfaceType::Cone;
    case GeomAbs_Sphere: return SurfaceType::Sphere;
    case GeomAbs_Torus: return SurfaceType::Torus;
    case GeomAbs_BSplineSurface: return SurfaceType::BSpline;
    case GeomAbs_BezierSurface: return SurfaceType::Bezier;
    case GeomAbs_SurfaceOfRevolution: return SurfaceType::Revolution;
    case GeomAbs_SurfaceOfExtrusion: return SurfaceType::Extrusion;
    case GeomAbs_OffsetSurface: return SurfaceType::Offset;
    default: return SurfaceType::Other;
  }
}

bool nurbsConvertMisplacesSeam(const TopoDS_Face& face);
Handle(Geom_BSplineSurface) trimmedBSpline(const TopoDS_Face& fwd, double size, UVBox& box);

namespace {

bool isElementary(const Handle(Geom_Surface)& s) {
  return s->IsKind(STANDARD_TYPE(Geom_CylindricalSurface)) || s->IsKind(STANDARD_TYPE(Geom_ConicalSurface)) ||
         s->IsKind(STANDARD_TYPE(Geom_SphericalSurface)) || s->IsKind(STANDARD_TYPE(Geom_ToroidalSurface));
}

void changeBounds(const Handle(Geom_BSplineSurface)& s, bool inU, double a, double b) {
  TColStd_Array1OfReal k(1, inU ? s->NbUKnots() : s->NbVKnots());
  inU ? s->UKnots(k) : s->VKnots(k);
  BSplCLib::Reparametrize(a, b, k);
  inU ? s->SetUKnots(k) : s->SetVKnots(k);
}

// The B-spline BRepTools_NurbsConvertModification::NewSurface makes of the face's elementary
// surface, step for step (OCCT 7.6): the surface trimmed to the face's uv bounds (snapped to
// the surface's own within a tenth of the face's tolerance, one period at most), converted by
// GeomConvert, its knots mapped back onto the bounds where the conversion moved them; in model
// space (the face's location applied).
Handle(Geom_BSplineSurface) nurbsConvertSurface(const TopoDS_Face& F) {
  TopLoc_Location L;
  const Handle(Geom_Surface) S = BRep_Tool::Surface(F, L);
  double curvU1, curvU2, curvV1, curvV2, surfU1, surfU2, surfV1, surfV2, UTol, VTol;
  BRepTools::UVBounds(F, curvU1, curvU2, curvV1, curvV2);
  const double Tol = BRep_Tool::Tolerance(F), TolPar = 0.1 * Tol;
  double U1 = curvU1, U2 = curvU2, V1 = curvV1, V2 = curvV2;
  S->Bounds(surfU1, surfU2, surfV1, surfV2);
  if (std::abs(U1 - surfU1) <= TolPar) U1 = surfU1;
  if (std::abs(U2 - surfU2) <= TolPar) U2 = surfU2;
  if (std::abs(V1 - surfV1) <= TolPar) V1 = surfV1;
  if (std::abs(V2 - surfV2) <= TolPar) V2 = surfV2;
  if (!S->IsUPeriodic()) U1 = std::max(surfU1, curvU1), U2 = std::min(surfU2, curvU2);
  if (!S->IsVPeriodic()) V1 = std::max(surfV1, curvV1), V2 = std::min(surfV2, curvV2);
  if (S->IsUPeriodic() && U2 - U1 > S->UPeriod()) U2 = U1 + S->UPeriod();
  if (S->IsVPeriodic() && V2 - V1 > S->VPeriod()) V2 = V1 + S->VPeriod();
  Handle(Geom_Surface) SS = S;
  if (std::abs(surfU1 - U1) > Tol || std::abs(surfU2 - U2) > Tol || std::abs(surfV1 - V1) > Tol ||
      std::abs(surfV2 - V2) > Tol)
    SS = new Geom_RectangularTrimmedSurface(S, U1, U2, V1, V2);
  SS->Bounds(surfU1, surfU2, surfV1, surfV2);
  Handle(Geom_BSplineSurface) BS = GeomConvert::SurfaceToBSplineSurface(SS);
  if (BS.IsNull()) return BS;
  BS->Resolution(Tol, UTol, VTol);
  if (std::abs(curvU1 - surfU1) > UTol && !BS->IsUPeriodic()) changeBounds(BS, true, U1, U2);
  if (std::abs(curvV1 - surfV1) > VTol && !BS->IsVPeriodic()) changeBounds(BS, false, V1, V2);
  if (!L.IsIdentity()) BS = Handle(Geom_BSplineSurface)::DownCast(BS->Transformed(L.Transformation()));
  return BS;
}

}  // namespace

bool convertsDirectly(const TopoDS_Face& face) {
  TopLoc_Location loc;
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face, loc);
  if (s.IsNull()) return false;
  const Handle(Standard_Type) t = s->DynamicType();
  if (t == STANDARD_TYPE(Geom_BSplineSurface) || t == STANDARD_TYPE(Geom_BezierSurface) || t == STANDARD_TYPE(Geom_Plane))
    return true;
  return isElementary(s);
}

ConvertedFace convertFaceDirect(const TopoDS_Face& face) {
  ConvertedFace cf;
  cf.original = face;
  std::string error;
  const bool ok = guarded(
      [&] {
        if (!convertsDirectly(face)) {
          error = "the face's surface is not one convertFaceDirect converts";
          return;
        }
        cf.originalType = surfaceTypeOf(face);
        const TopoDS_Face fwd = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
        const Handle(Geom_Surface) s = BRep_Tool::Surface(fwd);
        Bnd_Box faceBox;
        BRepBndLib::Add(fwd, faceBox, false);
        cf.size = faceBox.IsVoid() ? 0.0 : std::sqrt(faceBox.SquareExtent());
        // A B-spline or Bezier surface is kept (unwrapped and clamped); a plane is trimmed to
        // the face's uv bounds and converted, an affine map of (u, v) itself — exactly what
        // BRepTools_NurbsConvertModification::NewSurface makes of either. An elementary
        // surface: NewSurface's B-spline and the map of (u, v) onto it.
        Handle(Geom_Surface) basis = s;
        double u0, u1, v0, v1;
        if (s->IsKind(STANDARD_TYPE(Geom_Plane))) {
          BRepTools::UVBounds(fwd, u0, u1, v0, v1);
          basis = new Geom_RectangularTrimmedSurface(s, u0, u1, v0, v1);
        } else if (isElementary(s)) {
          // NurbsConvert's B-spline, or where NurbsConvert misplaces the seam the fallback's.
          UVBox box{};
          basis = nurbsConvertMisplacesSeam(fwd) ? Handle(Geom_Surface)(trimmedBSpline(fwd, cf.size, box))
                                                 : Handle(Geom_Surface)(nurbsConvertSurface(fwd));
          if (basis.IsNull()) {
            error = "the elementary surface could not be converted to a B-spline";
            return;
          }
        }
        cf.surface = clampedBSpline(basis);
        if (cf.surface.IsNull()) {
          error = "the surface could not be converted to a B-spline";
          return;
        }
        if (isElementary(s)) {
          BRepTools::UVBounds(fwd, u0, u1, v0, v1);
          cf.reparam = ElementaryReparam::make(s, cf.surface, u0, u1, v0, v1, kReparamAgreement * cf.size);
          if (!cf.reparam) {
            error = "the elementary surface's B-spline is not the expected arcs";
            return;
          }
        } else {
          cf.periodU = s->IsUPeriodic() ? s->UPeriod() : 0.0;
          cf.periodV = s->IsVPeriodic() ? s->VPeriod() : 0.0;
        }
        TopTools_IndexedMapOfShape edges;
        TopExp::MapShapes(fwd, TopAbs_EDGE, edges);
        for (int i = 1; i <= edges.Extent(); ++i) cf.origin.Bind(edges(i), edges(i));
        cf.converted = fwd;
        cf.reversed = face.Orientation() == TopAbs_REVERSED;
        cf.direct = true;
      },
      error);
  if (!ok || !error.empty()) {
    cf.error = error.empty() ? "conversion failed" : error;
    cf.surface.Nullify();
  }
  return cf;
}

// An elementary surface (cylinder, cone, sphere, torus) rotated about its axis so that its u
// parameter starts at u0 of s: S'(u, v) = S(u + u0, v). Null for other surfaces, or when the
// rotated surface does not reproduce s within tol at (0, v) and (1, v).
//
// Why: GeomConvert::SurfaceToBSplineSurface converts a cylinder, cone or sphere trimmed to one
// full period in u as the whole periodic surface (knots from 0) and then CheckAndSegment's it at
// [u0, u0 + 2π] in B-spline parameter — which equals the angle only at the knots, so for u0 off a
// knot the B-spline's seam is rotated away from the face's (by 0.0376 rad for u0 = −π/2) and a
// face bounded by that seam crosses it. Re-origined, the face's extent is [0, 2π] and no
// segmenting happens. Does not handle the v direction (no OCCT conversion segments a closed v).
Handle(Geom_Surface) reoriginedU(const Handle(Geom_Surface)& s, double u0, double v, double tol) {
  const Handle(Geom_ElementarySurface) e = Handle(Geom_ElementarySurface)::DownCast(s);
  if (e.IsNull() || !e->IsUPeriodic()) return Handle(Geom_Surface)();
  // The rotation's sign follows the handedness of the surface's frame (u turns clockwise about
  // the axis for an indirect frame).
  const double angle = e->Position().Direct() ? u0 : -u0;
  const Handle(Geom_Surface) r = Handle(Geom_Surface)::DownCast(e->Rotated(e->Axis(), angle));
  if (r.IsNull()) return r;
  for (double u : {0.0, 1.0})
    if (r->Value(u, v).Distance(s->Value(u + u0, v)) > tol) return Handle(Geom_Surface)();
  return r;
}

// True when NurbsConvert is known to misplace the face's seam (see reoriginedU): a cylinder or
// cone face spanning one full period in u (BRepTools::UVBounds, as NurbsConvert trims it) from a
// u0 that is not a multiple of the period, without degenerate edges (which the fallback does not
// handle). Such faces go to the fallback first (convertShape).
bool nurbsConvertMisplacesSeam(const TopoDS_Face& face) {
  const Handle(Geom_Surface) s = BRep_Tool::Surface(face);
  if (s.IsNull() || !(s->IsKind(STANDARD_TYPE(Geom_CylindricalSurface)) || s->IsKind(STANDARD_TYPE(Geom_ConicalSurface))))
    return false;
  for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next())
    if (BRep_Tool::Degenerated(TopoDS::Edge(ex.Current()))) return false;
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  const double P = s->UPeriod();
  return u1 - u0 > P * (1 - kFullPeriodSlack) && std::abs(std::remainder(u0, P)) > kFullPeriodSlack * P;
}

// The face's surface trimmed to its tight uv box (`box`; re-origined in u when it is periodic,
// see reoriginedU), converted by GeomConvert and clamped; null if that fails.
Handle(Geom_BSplineSurface) trimmedBSpline(const TopoDS_Face& fwd, double size, UVBox& box) {
  const Handle(Geom_Surface) s0 = BRep_Tool::Surface(fwd);
  if (s0.IsNull()) return Handle(Geom_BSplineSurface)();
  // Tight uv box from the original pcurves.
  Bnd_Box2d tight;
  for (TopExp_Explorer ex(fwd, TopAbs_EDGE); ex.More(); ex.Next()) {
    double a, b;
    const Handle(Geom2d_Curve) p = BRep_Tool::CurveOnSurface(TopoDS::Edge(ex.Current()), fwd, a, b);
    if (p.IsNull()) return Handle(Geom_BSplineSurface)();
    for (int k = 0; k <= 4 * kGapSamples; ++k) tight.Add(p->Value(a + (b - a) * k / (4 * kGapSamples)));
  }
  if (tight.IsVoid()) return Handle(Geom_BSplineSurface)();
  double u0, v0, u1, v1;
  tight.Get(u0, v0, u1, v1);
  double bu0, bu1, bv0, bv1;
  s0->Bounds(bu0, bu1, bv0, bv1);
  // Periodic directions: at most one period (an extent within kFullPeriodSlack of it is one).
  // The box is the pcurves' as sampled, not unwrapped: pcurves of one face that lie in different
  // periods give a box wider than a period, cut here, and the checks in convertShape report it.
  if (s0->IsUPeriodic()) {
    const double P = s0->UPeriod();
    if (u1 - u0 > P * (1 - kFullPeriodSlack)) u1 = u0 + P;
  } else {
    u0 = std::max(u0, bu0), u1 = std::min(u1, bu1);
  }
  if (s0->IsVPeriodic()) {
    const double P = s0->VPeriod();
    if (v1 - v0 > P * (1 - kFullPeriodSlack)) v1 = v0 + P;
  } else {
    v0 = std::max(v0, bv0), v1 = std::min(v1, bv1);
  }
  // Re-origin u so that the trimmed extent starts at 0 (exact for elementary surfaces; other
  // surfaces are trimmed as they are — Geom_RectangularTrimmedSurface then moves u0 into the
  // surface's first period, which changes the B-spline's domain but not its shape).
  Handle(Geom_Surface) basis = s0;
  double du = 0;
  if (s0->IsUPeriodic()) {
    const Handle(Geom_Surface) r = reoriginedU(s0, u0, 0.5 * (v0 + v1), std::max(kReoriginAgreement * size, Precision::Confusion()));
    if (!r.IsNull()) basis = r, du = u0;
  }
  box = {u0, u1, v0, v1};
  return clampedBSpline(Handle(Geom_Surface)(new Geom_RectangularTrimmedSurface(basis, u0 - du, u1 - du, v0, v1)));
}

// The fallback when NurbsConvert spoils a face: the original surface itself as trimmedBSpline
// makes it; cf.converted is the original FORWARD face and its pcurves are made by projection
// (convertShape, cf.byProjection). False if it fails.
bool convertByProjectionInto(const TopoDS_Face& fwd, ConvertedFace& cf) {
  UVBox box{};
  const Handle(Geom_BSplineSurface) b = trimmedBSpline(fwd, cf.size, box);
  if (b.IsNull()) return false;
  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(fwd, TopAbs_EDGE, edges);
  cf.origin.Clear();
  for (int i = 1; i <= edges.Extent(); ++i) cf.origin.Bind(edges(i), edges(i));
  cf.converted = fwd;
  cf.reversed = cf.original.Orientation() == TopAbs_REVERSED;
  cf.surface = b;
  cf.periodU = cf.periodV = 0;
  cf.byProjection = true;
  cf.originalBox = box;
  return true;
}

ConvertedFace convertFaceByProjection(const TopoDS_Face& face) {
  ConvertedFace cf;
  cf.original = face;
  std::string error;
  bool made = false;
  const bool ok = guarded(
      [&] {
        cf.originalType = surfaceTypeOf(face);
        const TopoDS_Face fwd = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
        Bnd_Box faceBox;
        BRepBndLib::Add(fwd, faceBox, false);
        cf.size = faceBox.IsVoid() ? 0.0 : std::sqrt(faceBox.SquareExtent());
        made = convertByProjectionInto(fwd, cf);
      },
      error);
  if (!ok || !made) cf.error = error.empty() ? "the fallback conversion failed" : error;
  return cf;
}

ConvertedFace convertFace(const TopoDS_Face& face) {
  ConvertedFace cf;
  cf.original = face;
  std::string error;
  const bool ok = guarded(
      [&] {
        cf.originalType = surfaceTypeOf(face);
        // Convert the FORWARD face; surface, pcurves and 3D curves come out consistent.
        const TopoDS_Face fwd = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
        BRepBuilderAPI_NurbsConvert conv;
        conv.Perform(fwd, /*Copy=*/true);
        if (!conv.IsDone()) {
          error = "BRepBuilderAPI_NurbsConvert failed";
          return;
        }
        const TopoDS_Shape result = conv.Shape();
        if (result.IsNull() || result.ShapeType() != TopAbs_FACE) {
          error = "BRepBuilderAPI_NurbsConvert gave no face";
          return;
        }
        cf.reversed = (face.Orientation() == TopAbs_REVERSED) != (result.Orientation() == TopAbs_REVERSED);
        cf.converted = TopoDS::Face(result.Oriented(TopAbs_FORWARD));
        // Converted edge → original edge.
        TopTools_IndexedMapOfShape edges;
        TopExp::MapShapes(fwd, TopAbs_EDGE, edges);
        for (int i = 1; i <= edges.Extent(); ++i) {
          const TopoDS_Shape e = conv.ModifiedShape(edges(i));
          if (!e.IsNull()) cf.origin.Bind(e, edges(i));
        }
        // The surface, clamped.
        const Handle(Geom_Surface) s = BRep_Tool::Surface(cf.converted);
        if (s.IsNull()) {
          error = "the converted face has no surface";
          return;
        }
        cf.periodU = s->IsUPeriodic() ? s->UPeriod() : 0.0;
        cf.periodV = s->IsVPeriodic() ? s->VPeriod() : 0.0;
        Bnd_Box faceBox;
        BRepBndLib::Add(fwd, faceBox, false);
        cf.size = faceBox.IsVoid() ? 0.0 : std::sqrt(faceBox.SquareExtent());
        cf.surface = clampedBSpline(s);
        if (cf.surface.IsNull()) {
          error = "the surface could not be converted to a B-spline";
          return;
        }

      },
      error);
  if (!ok || !error.empty()) {
    cf.error = error.empty() ? "conversion failed" : error;
    cf.surface.Nullify();
  }
  return cf;
}

namespace {

// True for the faces BRepBndLib::AddOptimal boxes by their edges (OCCT 7.6's CanUseEdges): each
// coordinate is linear along the surface's rulings, so the face's extremes are on its edges —
// planes, cylinders, cones, extrusions, B-spline and Bezier surfaces of degree 1 with one span
// in a direction.
bool boxedByEdges(const TopoDS_Face& face) {
  const BRepAdaptor_Surface s(face, false);
  switch (s.GetType()) {
    case GeomAbs_Plane:
    case GeomAbs_Cylinder:
    case GeomAbs_Cone:
    case GeomAbs_SurfaceOfExtrusion: return true;
    case GeomAbs_BSplineSurface: {
      const Handle(Geom_BSplineSurface) b = s.BSpline();
      return (b->UDegree() == 1 && b->NbUKnots() == 2) || (b->VDegree() == 1 && b->NbVKnots() == 2);
    }
    case GeomAbs_BezierSurface: {
      const Handle(Geom_BezierSurface) b = s.Bezier();
      return b->UDegree() == 1 || b->VDegree() == 1;
    }
    default: return false;
  }
}

// The model's bounding box. optimalBox: tight — the faces' boxes in parallel, those bounded by
// their edges (boxedByEdges) by AddOptimal, the others from their converted surfaces
// (sv::faceBox: the box BRepBndLib::AddOptimal makes of the face over its uv bounds, within
// kFaceBoxRelative, at a fraction of its cost); the faces in Model::problems and the edges and
// vertices outside faces by AddOptimal. Else, or when AddOptimal fails, BRepBndLib::Add.
Box modelBox(const Model& m, const TopoDS_Shape& shape, const std::vector<TopoDS_Face>& faces, bool optimalBox,
             int threads, std::string& error) {
  Box out;
  if (optimalBox) {
    std::vector<Box> boxes(m.faces.size());
    std::vector<char> failed(m.faces.size(), 0);
    parallelFor(static_cast<int>(m.faces.size()), threads, [&](int i) {
      const TopoDS_Face& face = faces[m.faces[i].sourceIndex];
      if (!boxedByEdges(face)) {
        boxes[i] = faceBox(m, i, kFaceBoxRelative);
        return;
      }
      Bnd_Box b;
      std::string ignored;
      failed[i] = !guarded([&] { BRepBndLib::AddOptimal(face, b, false, false); }, ignored) || b.IsVoid();
      if (failed[i]) return;
      double x0, y0, z0, x1, y1, z1;
      b.Get(x0, y0, z0, x1, y1, z1);
      boxes[i].add(glm::dvec3(x0, y0, z0));
      boxes[i].add(glm::dvec3(x1, y1, z1));
    });
    for (const Box& b : boxes) out.add(b);
    optimalBox = std::none_of(failed.begin(), failed.end(), [](char f) { return f != 0; });
    Bnd_Box rest;
    const bool boxed = guarded(
        [&] {
          TopoDS_Compound loose;
          BRep_Builder builder;
          builder.MakeCompound(loose);
          bool any = false;
          for (const FaceProblem& p : m.problems) builder.Add(loose, faces[p.face]), any = true;
          for (TopExp_Explorer ex(shape, TopAbs_EDGE, TopAbs_FACE); ex.More(); ex.Next()) builder.Add(loose, ex.Current()), any = true;
          for (TopExp_Explorer ex(shape, TopAbs_VERTEX, TopAbs_EDGE); ex.More(); ex.Next()) builder.Add(loose, ex.Current()), any = true;
          if (any) BRepBndLib::AddOptimal(loose, rest, false, false);
        },
        error);
    if (boxed && optimalBox && !rest.IsVoid()) {
      double x0, y0, z0, x1, y1, z1;
      rest.Get(x0, y0, z0, x1, y1, z1);
      out.add(glm::dvec3(x0, y0, z0));
      out.add(glm::dvec3(x1, y1, z1));
    }
    if (boxed && optimalBox && !out.empty()) return out;
    out = Box();
  }
  Bnd_Box box;
  guarded([&] { BRepBndLib::Add(shape, box, false); }, error);
  if (!box.IsVoid()) {
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    out.add(glm::dvec3(x0, y0, z0));
    out.add(glm::dvec3(x1, y1, z1));
  }
  return out;
}

}  // namespace

namespace {
/// The model under construction from one shape: the shape's edge → faces map, which body each
/// face belongs to, its faces in explorer order, and which edges have their 3D curve already.
struct ShapeConversion {
  const TopoDS_Shape& shape;
  const FaceAttributeMap& attributes;
  Model m;
  TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
  TopTools_DataMapOfShapeInteger faceBody;
  std::vector<TopoDS_Face> faces;
  std::vector<bool> edgeHasCurve;

  ShapeConversion(const TopoDS_Shape& s, const FaceAttributeMap& a) : shape(s), attributes(a) {}

  /// Edges: one per key of the edge → faces map, classified by their face uses. False (a
  /// problem recorded) when the map cannot be built.
  bool mapEdges() {
    std::string error;
    if (!guarded([&] { TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edgeFaces); }, error)) {
      m.problems.push_back({-1, "edge map failed: " + error});
      return false;
    }
    m.edges.resize(edgeFaces.Extent());
    for (int i = 1; i <= edgeFaces.Extent(); ++i) {
      Edge& edge = m.edges[i - 1];
      guarded(
          [&] {
            const TopoDS_Edge e = TopoDS::Edge(edgeFaces.FindKey(i));
            const TopTools_ListOfShape& uses = edgeFaces(i);
            std::vector<TopoDS_Shape> distinct;
            for (TopTools_ListOfShape::Iterator it(uses); it.More(); it.Next()) {
              bool seen = false;
              for (const TopoDS_Shape& f : distinct) seen = seen || f.IsSame(it.Value());
              if (!seen) distinct.push_back(it.Value());
            }
            edge.tolerance = BRep_Tool::Tolerance(e);
            if (BRep_Tool::Degenerated(e))
              edge.kind = EdgeKind::Degenerate;
            else if (distinct.size() == 1)
              edge.kind = BRep_Tool::IsClosed(e, TopoDS::Face(distinct.front())) ? EdgeKind::Seam : EdgeKind::Free;
            else if (distinct.size() == 2 && uses.Extent() == 2)
              edge.kind = EdgeKind::Shared;
            else
              edge.kind = EdgeKind::NonManifold;
          },
          error);
    }
    return true;
  }

  /// Bodies: solids first, then shells outside any solid; and the faces, in explorer order.
  void mapBodiesAndFaces() {
    std::string error;
    guarded(
        [&] {
          TopTools_IndexedMapOfShape solids, shells, shellsInSolids;
          TopExp::MapShapes(shape, TopAbs_SOLID, solids);
          TopExp::MapShapes(shape, TopAbs_SHELL, shells);
          m.solidCount = solids.Extent();
          m.shellCount = shells.Extent();
          for (int k = 1; k <= solids.Extent(); ++k) {
            TopExp::MapShapes(solids(k), TopAbs_SHELL, shellsInSolids);
            for (TopExp_Explorer ex(solids(k), TopAbs_FACE); ex.More(); ex.Next())
              if (!faceBody.IsBound(ex.Current())) faceBody.Bind(ex.Current(), k - 1);
          }
          int body = m.solidCount;
          for (int k = 1; k <= shells.Extent(); ++k) {
            if (shellsInSolids.Contains(shells(k))) continue;
            for (TopExp_Explorer ex(shells(k), TopAbs_FACE); ex.More(); ex.Next())
              if (!faceBody.IsBound(ex.Current())) faceBody.Bind(ex.Current(), body);
            ++body;
          }
        },
        error);
    guarded(
        [&] {
          for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next())
            faces.push_back(TopoDS::Face(ex.Current()));
        },
        error);
    edgeHasCurve.assign(m.edges.size(), false);
  }

  /// Builds one face with its co-edges aside (FaceBuild; committed only if the whole face
  /// succeeds). With `alone`, the face takes its own 3D curve for every edge (as if it were the
  /// first face of each: nothing of the model is read, so builds run in parallel); else edges
  /// an earlier face committed keep that face's curve.
  FaceBuild buildFace(int index, const ConvertedFace& cf, bool alone) const {
    FaceBuild out;
    Face& face = out.face;
    std::string& faceError = out.error;
    std::string guardError;
    const TopoDS_Face originalFwd = TopoDS::Face(cf.original.Oriented(TopAbs_FORWARD));
    const bool ok = guarded(
        [&] {
          face.sourceIndex = index;
          face.surface = toSv(cf.surface);
          // The solver's own validation (shadowvol/validation.h): what it would reject is reported here.
          if (const std::string bad = surfaceProblem(face.surface); !bad.empty()) {
            faceError = "the converted surface is not usable: " + bad;
            return;
          }
          face.reversed = cf.reversed;
          face.originalType = cf.originalType;
          if (attributes.IsBound(cf.original)) {
            face.name = attributes.Find(cf.original).name;
            face.color = attributes.Find(cf.original).color;
          }
          if (faceBody.IsBound(cf.original)) face.solid = faceBody.Find(cf.original);
          const double u0 = face.surface.u0(), u1 = face.surface.u1(), v0 = face.surface.v0(), v1 = face.surface.v1();

          // Loops: the outer wire first, then the others in stored order.
          const TopoDS_Wire outer = BRepTools::OuterWire(cf.converted);
          std::vector<TopoDS_Wire> wires;
          if (!outer.IsNull()) wires.push_back(outer);
          for (TopoDS_Iterator it(cf.converted); it.More(); it.Next())
            if (it.Value().ShapeType() == TopAbs_WIRE && !it.Value().IsSame(outer))
              wires.push_back(TopoDS::Wire(it.Value()));

          for (const TopoDS_Wire& wire : wires) {
            Loop loop;
            loop.outer = wire.IsSame(outer);
            for (const TopoDS_Edge& e : orderedEdges(wire, cf.converted))
              if (!buildCoEdge(cf, e, alone, originalFwd, {u0, u1, v0, v1}, out, loop)) return;
            face.loops.push_back(std::move(loop));
          }
        },
        guardError);
    if (!ok && faceError.empty()) faceError = guardError.empty() ? "conversion failed" : guardError;
    return out;
  }

  /// The co-edge of edge e of the converted face, appended to out.coedges and the loop; false
  /// (out.error says why) when the face cannot be built. dom: the surface's u0, u1, v0, v1.
  bool buildCoEdge(const ConvertedFace& cf, const TopoDS_Edge& e, bool alone, const TopoDS_Face& originalFwd,
                   const std::array<double, 4>& dom, FaceBuild& out, Loop& loop) const {
    // The original edge and its index.
    if (!cf.origin.IsBound(e)) {
      out.error = "an edge of the converted face has no original";
      return false;
    }
    const int edgeIndex = edgeFaces.FindIndex(cf.origin.Find(e)) - 1;
    if (edgeIndex < 0) {
      out.error = "an edge of the face is not in the shape's edge map";
      return false;
    }
    const bool degenerate = BRep_Tool::Degenerated(e);
    if (cf.byProjection && degenerate) {
      out.error = "NurbsConvert failed on the face and the fallback does not handle degenerate edges";
      return false;
    }
    double t0 = 0, t1 = 0;
    const Curve3* known = nullptr;
    if (!edgeCurve(cf, e, edgeIndex, degenerate, alone, out, t0, t1, known)) return false;
    const Handle(Geom_Curve) c3 = known != nullptr ? Handle(Geom_Curve)(toOcct(*known)) : Handle(Geom_Curve)();
    Handle(Geom2d_BSplineCurve) pc;
    double a = 0, b = 0;
    Handle(Geom2d_Curve) c2;
    double measuredGap = -1;  // the original co-edge's gap, measured once when needed (coedgeGap)
    if (!facePcurve(cf, e, degenerate, originalFwd, c3, t0, t1, dom, out, pc, c2, a, b, measuredGap)) return false;
    if (!checkPcurve(cf, e, edgeIndex, originalFwd, c3, c2, a, b, t0, t1, dom, out, pc, measuredGap)) return false;

    CoEdge ce;
    ce.edge = edgeIndex;
    ce.pcurve = toSv(pc);
    if (const std::string bad = curveProblem(ce.pcurve); !bad.empty()) {
      out.error = "a converted pcurve is not usable: " + bad;
      return false;
    }
    ce.reversed = e.Orientation() == TopAbs_REVERSED;
    loop.coedges.push_back(static_cast<int>(out.coedges.size()));  // rebased at commit
    out.coedges.push_back(std::move(ce));
    return true;
  }

  /// The 3D curve and range of edge edgeIndex: the model's, else this face's (recorded in
  /// out.edgeCurves for the edge). False (out.error) when the face's curve is not usable.
  bool edgeCurve(const ConvertedFace& cf, const TopoDS_Edge& e, int edgeIndex, bool degenerate, bool alone,
                 FaceBuild& out, double& t0, double& t1, const Curve3*& known) const {
    if (!alone && edgeHasCurve[edgeIndex]) {
      t0 = m.edges[edgeIndex].t0, t1 = m.edges[edgeIndex].t1;
      if (m.edges[edgeIndex].curve) known = &*m.edges[edgeIndex].curve;
    } else {
      bool fresh = true;
      for (const auto& [k, ed] : out.edgeCurves)
        if (k == edgeIndex) {
          t0 = ed.t0, t1 = ed.t1, fresh = false;
          if (ed.curve) known = &*ed.curve;
        }
      if (fresh) {
        Edge rec;
        double f = 0, l = 0;
        const Handle(Geom_Curve) c3 = degenerate ? Handle(Geom_Curve)() : BRep_Tool::Curve(e, f, l);
        if (!c3.IsNull())
          rec.curve = toSv(clampedBSpline(c3, f, l));
        else
          BRep_Tool::Range(e, cf.converted, f, l);
        rec.t0 = f;
        rec.t1 = l;
        t0 = f, t1 = l;
        if (rec.curve)
          if (const std::string bad = curveProblem(*rec.curve); !bad.empty()) {
            out.error = "an edge's 3D curve is not usable: " + bad;
            return false;
          }
        out.edgeCurves.emplace_back(edgeIndex, std::move(rec));
        if (out.edgeCurves.back().second.curve) known = &*out.edgeCurves.back().second.curve;
      }
    }
    return true;
  }

  /// The pcurve of e on the converted surface, on the edge's range [t0, t1] (c2 and [a, b]: the
  /// converted face's own pcurve). False (out.error) when there is none or it cannot be made.
  bool facePcurve(const ConvertedFace& cf, const TopoDS_Edge& e, bool degenerate, const TopoDS_Face& originalFwd,
                  const Handle(Geom_Curve) & c3, double t0, double t1, const std::array<double, 4>& dom, FaceBuild& out,
                  Handle(Geom2d_BSplineCurve) & pc, Handle(Geom2d_Curve) & c2, double& a, double& b,
                  double& measuredGap) const {
    const double u0 = dom[0], u1 = dom[1], v0 = dom[2], v1 = dom[3];
    c2 = BRep_Tool::CurveOnSurface(e, cf.converted, a, b);
    if (c2.IsNull()) {
      out.error = "an edge has no pcurve on the face";
      return false;
    }
    if (cf.direct) {
      double f = 0, l = 0;
      const Handle(Geom_Curve) curve = degenerate ? Handle(Geom_Curve)() : BRep_Tool::Curve(e, f, l);
      const double gap = coedgeGap(cf, e, originalFwd, measuredGap);
      pc = directPcurve(cf, curve, Handle(Geom_BSplineCurve)::DownCast(c3), c2, a, b, t0, t1, gap, out.error);
      if (pc.IsNull()) return false;
    }
    if (!cf.byProjection) {
      if (!cf.direct) pc = clampedBSpline(c2, a, b);
      if (pc.IsNull()) {
        out.error = "a pcurve could not be converted to a B-spline";
        return false;
      }
      // (A direct face's fitted pcurve is on [t0, t1] already, its exact ones on [a, b].)
      const double pa = cf.direct ? pc->FirstParameter() : a, pb = cf.direct ? pc->LastParameter() : b;
      const double range = std::abs(t1 - t0);
      if (std::abs(pa - t0) > kRangeMismatch * range || std::abs(pb - t1) > kRangeMismatch * range)
        remapRange(pc, pa, pb, t0, t1);
      shiftIntoPeriod(pc, cf.periodU, cf.periodV, u0, u1, v0, v1);
    }
    return true;
  }

  /// Checks the pcurve against the 3D curve; NurbsConvert can spoil a pcurve (seen on cylinders
  /// whose face straddles the B-spline's seam), and the fallback makes every pcurve by
  /// projecting the 3D curve onto the clamped surface. False (out.error) when no pcurve is
  /// within the allowed gap.
  bool checkPcurve(const ConvertedFace& cf, const TopoDS_Edge& e, int edgeIndex, const TopoDS_Face& originalFwd,
                   const Handle(Geom_Curve) & c3, const Handle(Geom2d_Curve) & c2, double a, double b, double t0,
                   double t1, const std::array<double, 4>& dom, FaceBuild& out,
                   Handle(Geom2d_BSplineCurve) & pc, double& measuredGap) const {
    const double u0 = dom[0], u1 = dom[1], v0 = dom[2], v1 = dom[3];
    const bool seam = BRep_Tool::IsClosed(e, cf.converted);
    if (!c3.IsNull()) {
      const double allowed =
          allowedGap(coedgeGap(cf, e, originalFwd, measuredGap), TopoDS::Edge(cf.origin.Find(e)), e.Orientation(),
                     cf.size, cf.direct);
      double gap = pc.IsNull() ? 2 * allowed + 1 : sameParameterGap(c3, pc, cf.surface, t0, t1);
      if (gap > allowed && cf.direct) {
        out.error = "the pcurve of edge " + std::to_string(edgeIndex + 1) + " is " + std::to_string(gap) +
                    " from its 3D curve (allowed " + std::to_string(allowed) + ")";
        return false;
      }
      if (gap > allowed && (!seam || cf.byProjection)) {
        for (int method = 0; method < kProjectionMethods && gap > allowed; ++method) {
          const Handle(Geom2d_BSplineCurve) projected = projectedPcurve(method, c3, t0, t1, cf.surface);
          if (projected.IsNull()) continue;
          // On a seam the projection may land on either side: snap it to this co-edge's
          // side, read from the original pcurve (an iso line at the box's bound).
          if (seam) {
            const gp_Pnt2d p0 = c2->Value(a), p1 = c2->Value(b);
            const UVBox& ob = cf.originalBox;
            const bool isoU = std::abs(p0.X() - p1.X()) < Precision::PConfusion();
            const double side = isoU ? (std::abs(p0.X() - ob.u0) < std::abs(p0.X() - ob.u1) ? u0 : u1)
                                     : (std::abs(p0.Y() - ob.v0) < std::abs(p0.Y() - ob.v1) ? v0 : v1);
            for (int i = 1; i <= projected->NbPoles(); ++i) {
              const gp_Pnt2d q = projected->Pole(i);
              projected->SetPole(i, isoU ? gp_Pnt2d(side, q.Y()) : gp_Pnt2d(q.X(), side));
            }
          }
          const double projectedGap = sameParameterGap(c3, projected, cf.surface, t0, t1);
          if (projectedGap < gap) pc = projected, gap = projectedGap;
        }
      }
      if (gap > allowed || pc.IsNull()) {
        out.error = "the pcurve of edge " + std::to_string(edgeIndex + 1) + " is " + std::to_string(gap) +
                    " from its 3D curve after conversion (allowed " + std::to_string(allowed) +
                    (seam ? ", a seam)" : ")");
        return false;
      }
    } else if (cf.byProjection) {
      out.error = "NurbsConvert failed on the face and an edge has no 3D curve to project";
      return false;
    }
    return true;
  }

  /// Commits a face built without error: its edges' curves, its co-edges, the face.
  void commit(FaceBuild&& b) {
    const int faceIndex = static_cast<int>(m.faces.size());
    const int coedgeBase = static_cast<int>(m.coedges.size());
    for (auto& [k, ed] : b.edgeCurves) {
      if (edgeHasCurve[k]) continue;  // an earlier face's, equal (see fitsModel)
      m.edges[k].t0 = ed.t0;
      m.edges[k].t1 = ed.t1;
      m.edges[k].curve = std::move(ed.curve);
      edgeHasCurve[k] = true;
    }
    for (Loop& loop : b.face.loops)
      for (int& c : loop.coedges) c += coedgeBase;
    for (CoEdge& ce : b.coedges) {
      ce.face = faceIndex;
      m.edges[ce.edge].coedges.push_back(static_cast<int>(m.coedges.size()));
      m.coedges.push_back(std::move(ce));
    }
    m.faces.push_back(std::move(b.face));
  }

  /// True when a face built `alone` is what a build against the model would give: every edge it
  /// took its own curve for is either new or committed with the same range and curve.
  bool fitsModel(const FaceBuild& b) const {
    for (const auto& [k, ed] : b.edgeCurves)
      if (edgeHasCurve[k] && !sameEdgeCurve(m.edges[k], ed)) return false;
    return true;
  }

  /// Builds against the model and commits; the error ("" on success).
  std::string processFace(int index, const ConvertedFace& cf) {
    FaceBuild b = buildFace(index, cf, false);
    if (b.error.empty()) commit(std::move(b));
    return b.error;
  }

  /// Back to explorer order (faces and the co-edges' face indices), after deferred faces.
  void restoreExplorerOrder() {
    std::vector<int> order(m.faces.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](int x, int y) { return m.faces[x].sourceIndex < m.faces[y].sourceIndex; });
    std::vector<int> newIndex(order.size());
    std::vector<Face> sorted;
    sorted.reserve(order.size());
    for (size_t i = 0; i < order.size(); ++i) {
      newIndex[order[i]] = static_cast<int>(i);
      sorted.push_back(std::move(m.faces[order[i]]));
    }
    m.faces = std::move(sorted);
    for (CoEdge& ce : m.coedges) ce.face = newIndex[ce.face];
  }
};

ConvertedFace convertWith(Method method, const TopoDS_Face& f) {
  return method == Method::Direct         ? convertFaceDirect(f)
         : method == Method::NurbsConvert ? convertFace(f)
                                          : convertFaceByProjection(f);
}
}  // namespace

Model convertShape(const TopoDS_Shape& shape, const FaceAttributeMap& attributes, bool optimalBox, int threads,
                   bool direct, std::vector<std::string>* methods) {
  ShapeConversion sc(shape, attributes);
  if (!sc.mapEdges()) return std::move(sc.m);
  sc.mapBodiesAndFaces();
  Model& m = sc.m;
  const std::vector<TopoDS_Face>& faces = sc.faces;

  // Step 1, in parallel: each face's first method (Direct for B-spline, Bézier and plane faces;
  // the projection fallback for faces whose seam NurbsConvert is known to misplace — it is slow
  // on them, ~3 times the fallback; else NurbsConvert), converted and built alone.
  const int n = static_cast<int>(faces.size());
  std::vector<Method> firstMethod(n, Method::NurbsConvert);
  std::vector<ConvertedFace> converted(n);
  std::vector<FaceBuild> built(n);
  parallelFor(n, threads, [&](int i) {
    std::string ignored;
    guarded(
        [&] {
          firstMethod[i] = direct && convertsDirectly(faces[i]) ? Method::Direct
                           : nurbsConvertMisplacesSeam(faces[i]) ? Method::Projection
                                                                 : Method::NurbsConvert;
        },
        ignored);
    converted[i] = convertWith(firstMethod[i], faces[i]);
    if (converted[i].error.empty()) built[i] = sc.buildFace(i, converted[i], true);
  });

  // Step 2, in explorer order: commit each build that fits the model, else rebuild it against
  // the model. Faces whose method failed are retried after all others (step 3), so that they
  // meet the 3D curves their neighbours already fixed.
  std::vector<std::pair<int, std::string>> deferred;  // index, the first method's error
  if (methods) methods->assign(n, std::string());
  for (int index = 0; index < n; ++index) {
    std::string faceError = converted[index].error;
    if (faceError.empty()) {
      if (built[index].error.empty() && sc.fitsModel(built[index]))
        sc.commit(std::move(built[index]));
      else
        faceError = sc.processFace(index, converted[index]);
      if (faceError.empty() && methods) (*methods)[index] = methodName(firstMethod[index]);
    } else if (firstMethod[index] == Method::NurbsConvert) {
      m.problems.push_back({index, faceError});  // NurbsConvert itself failed: not retried
      faceError.clear();
    }
    if (!faceError.empty()) deferred.emplace_back(index, methodName(firstMethod[index]) + ": " + faceError);
    built[index] = FaceBuild();
    converted[index] = ConvertedFace();
  }

  // Step 3: the other methods in turn (NurbsConvert, then the projection fallback).
  for (const auto& [index, firstError] : deferred) {
    std::string errors = firstError;
    bool done = false;
    for (Method method : {Method::NurbsConvert, Method::Projection}) {
      if (method == firstMethod[index] || done) continue;
      const ConvertedFace cf = convertWith(method, faces[index]);
      const std::string e = cf.error.empty() ? sc.processFace(index, cf) : cf.error;
      done = e.empty();
      if (done && methods) (*methods)[index] = methodName(method);
      if (!done) errors += "; " + methodName(method) + ": " + e;
    }
    if (!done) m.problems.push_back({index, errors});
  }

  // Back to explorer order (faces and problems).
  if (!deferred.empty()) sc.restoreExplorerOrder();
  std::stable_sort(m.problems.begin(), m.problems.end(),
                   [](const FaceProblem& x, const FaceProblem& y) { return x.face < y.face; });

  std::string error;
  m.box = modelBox(m, shape, faces, optimalBox, threads, error);
  return std::move(sc.m);
}

}  // namespace sv::occ::detail

/// \file accessibility.cpp
#include "occ_bridge/accessibility.h"

#include <BOPTools_AlgoTools3D.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Splitter.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepGProp.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepTools.hxx>
#include <BRepTools_ReShape.hxx>
#include <ShapeAnalysis_Edge.hxx>
#include <ShapeFix_Face.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <IntCurvesFace_ShapeIntersector.hxx>
#include <IntTools_Context.hxx>
#include <Quantity_Color.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Lin.hxx>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "face_area.h"
#include "geom_conversion.h"
#include "glm_occt.h"
#include "occt_guard.h"
#include "step_document.h"
#include "step_loading.h"

namespace sv::occ {
using namespace detail;
namespace {

// All lengths below are relative to the model's bounding-box diagonal.
/// Hits nearer than this to a ray's origin are the contour itself.
constexpr double kSelfHitRel = 1e-7;
/// |n̂·d̂| below this at a hit on the contour's own faces: the ray touching the surface it left
/// (a silhouette's ruling is tangent there; the file's curve lies 1e-7 off, so the touch can
/// come back up to ~sqrt(2·R·1e-7) away, with n̂·d̂ of that order over R).
constexpr double kSelfGraze = 1e-2;
/// A hit on a contour's own face within this many of the contour's tolerances (over |n̂·d̂|)
/// is the contour itself (the file's edges lie up to their tolerance off their faces).
constexpr double kOwnTolFactor = 2;
/// ... for rays meeting the face at a sine of at least this (steeper than ~14°).
constexpr double kSliverMinSine = 0.25;
/// A front-facing and a back-facing crossing this close along a ray are one place (faces in
/// contact within the file's tolerances).
constexpr double kTieRel = 1e-6;
/// |n̂·d̂| below this anywhere: a grazing touch, not a crossing.
constexpr double kGraze = 1e-9;
/// n·d below −kFacing (unit vectors) is front-facing; edge-on is not accessible.
constexpr double kFacing = 1e-9;
/// Initial samples along a contour: one per this length, within [kMinSamples, kMaxSamples].
constexpr double kSampleStepRel = 4e-3;
constexpr int kMinSamples = 32, kMaxSamples = 4096;
/// The polyline through the traced points is refined until it is within this distance
/// (relative; or the tolerance if larger): the least-squares fit through them is then
/// within about its square over the curvature radius, below the tolerance.
constexpr double kPolylineRel = 1e-5;
/// Longest chord between consecutive points of a cut line.
constexpr double kMaxChordRel = 2e-2;
/// Bisection steps locating where a first hit jumps (2^-48 of the parameter range).
constexpr int kBisections = 48;
/// Refinement depth limit per sample interval.
constexpr int kMaxDepth = 30;
/// An interval whose chord is below kChordDone polyline tolerances is done; one still longer
/// than kJumpChord of them at the depth limit is a jump (the run ends there).
constexpr double kChordDone = 2, kJumpChord = 100;
/// Cut lines are extended past their ends by this much so that they cross the edge or curve
/// they end on instead of stopping a rounding error short of it.
constexpr double kExtendRel = 2e-5;
/// The cut curves are fitted to this fraction of the tolerance: the splitter makes the pieces'
/// pcurves by projecting them, and their areas are integrated over those, so an offset of ε
/// along a boundary of length L moves the areas by ε·L (the pieces must sum to their face's
/// area within 1e-6 relative).
constexpr double kFitFraction = 1e-2;
/// Degrees of the cut curves' least-squares fit. Between its data points a high-degree fit
/// through hundreds of unevenly spaced points (bisection-refined where the hits curve) can
/// oscillate — a degree-8 fit of torus_sphere's shadow loop crossed itself next to its ends
/// and the splitter made self-intersecting wires of it — so the fit is checked at the middle of
/// every data interval against the polyline (within kFitMidFactor polyline tolerances) and
/// made again as a cubic where it strays.
constexpr int kApproxDegMin = 3, kApproxDegMax = 8;
constexpr double kFitMidFactor = 2;
/// Run ends at contour ends closer than this are one point.
constexpr double kSnapRel = 1e-4;
/// A run's end where the first hit jumps, this near a contour's end on the run's face (within
/// kOnFaceRel), ends there: next to such a point the ray grazes a face and the intersector
/// finds or loses the short chord to it at random, so the bisection stops anywhere within
/// about that chord (seen: 2.4e-4 of the diagonal on t20_data's bore).
constexpr double kJunctionSnapRel = 1e-3, kOnFaceRel = 1e-6;
/// Classification rays start this far off the surface, along its normal.
constexpr double kLiftRel = 1e-6;
/// The splitter's fuzzy values (entities this close are one), tried in turn until the pieces
/// check (relative to the diagonal).
constexpr std::array<double, 4> kFuzzyRel{1e-6, 1e-5, 1e-4, 1e-7};
/// The pieces of a face must sum to its area within this (relative) to be accepted.
constexpr double kAreaCheckRel = 5e-7;
/// Interior points classified per piece (a majority decides).
constexpr int kClassifyPoints = 9;
/// uv grid searched for interior points.
constexpr int kGrid = 7;
/// Samples per edge measuring its pcurve's deviation from its 3D curve.
constexpr int kDeviationSamples = 64;
/// Relative accuracy asked of the area integration (face_area.h).
constexpr double kAreaEps = 1e-10;

double ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Σ over the face's edges of max(tolerance, deviation of its pcurve from its 3D curve) ×
/// length: the area between the trims the face's edges allow (see faceAreaUncertainty).
double areaUncertainty(const TopoDS_Face& face) {
  double u = 0;
  ShapeAnalysis_Edge sae;
  for (TopExp_Explorer x(face, TopAbs_EDGE); x.More(); x.Next()) {
    const TopoDS_Edge e = TopoDS::Edge(x.Current());
    if (BRep_Tool::Degenerated(e)) continue;
    double dev = 0;
    sae.CheckSameParameter(e, face, dev, kDeviationSamples);
    GProp_GProps g;
    BRepGProp::LinearProperties(e, g);
    u += std::max(dev, BRep_Tool::Tolerance(e)) * g.Mass();
  }
  return u;
}

/// One hit of a ray: face index (−1: none), point.
struct Hit {
  int face = -1;
  gp_Pnt p;
};

}  // namespace

struct AccessSplit::Impl {
  TopoDS_Shape shape, result;
  TopTools_IndexedMapOfShape faceMap;  // unique faces, explorer order
  std::vector<int> explorerToMap;       // explorer index → faceMap index (0-based)
  std::vector<int> mapToExplorer;       // faceMap index → first explorer index
  std::vector<BRepAdaptor_Surface> surfaces;  // per faceMap index
  std::vector<TopoDS_Face> pieceFaces;
  double diag = 1;

  /// Outward unit normal of map face f at (u, v); false where it is undefined.
  bool normal(int f, double u, double v, gp_Dir& n) const {
    BRepLProp_SLProps props(surfaces[f], u, v, 1, 1e-12);
    if (!props.IsNormalDefined()) return false;
    n = props.Normal();
    if (TopoDS::Face(faceMap(f + 1)).Orientation() == TopAbs_REVERSED) n.Reverse();
    return true;
  }
  int mapIndex(const TopoDS_Shape& face) const { return faceMap.FindIndex(face) - 1; }
};

AccessSplit::AccessSplit() : impl_(std::make_unique<Impl>()) {}
AccessSplit::~AccessSplit() = default;

namespace {

/// Cast rays along contours and build the cut lines as edges.
class Tracer {
 public:
  Tracer(const AccessSplit::Impl& m, IntCurvesFace_ShapeIntersector& inter, double tolRel)
      : m_(m), inter_(inter), tol_(std::max(tolRel, kPolylineRel) * m.diag) {}

  long rays = 0;
  /// The rays leave the contour's own face tangentially (an interior silhouette).
  void setTangent(bool t) { tangentOwn_ = t; }

  /// The contour's own tolerance (model units): see AccessContour::tolerance.
  void setOwnTolerance(double t) { ownTol_ = t; }

  /// The first crossing of the ray from c along d beyond the contour, if it is front-facing.
  Hit firstHit(const gp_Pnt& c, const gp_Dir& d, const std::vector<int>& ownFaces) {
    ++rays;
    inter_.Perform(gp_Lin(c, d), -kSelfHitRel * m_.diag, Precision::Infinite());
    Hit best;
    double bestW = Precision::Infinite(), backW = Precision::Infinite();
    int touchFront = -1, touchBack = -1;
    if (!inter_.IsDone()) return best;
    for (int i = 1; i <= inter_.NbPnt(); ++i) {
      const double w = inter_.WParameter(i);
      const int f = m_.mapIndex(inter_.Face(i));
      if (f < 0) continue;
      const bool own = std::find(ownFaces.begin(), ownFaces.end(), f) != ownFaces.end();
      gp_Dir n;
      if (!m_.normal(f, inter_.UParameter(i), inter_.VParameter(i), n)) continue;
      const double nd = n.Dot(d);
      // Crossings at the ray's origin are the contour itself: on its own faces, or on the
      // faces meeting it at its end vertices — or the contour lies on another face (a part
      // standing on a slab: the pawn's base circle lies on the slab's top). Such a face,
      // entered there, is where the shadow begins: the contour is a cut line on it.
      if (w < kSelfHitRel * m_.diag) {
        if (!own && std::abs(nd) >= kGraze) (nd < 0 ? touchFront : touchBack) = f;
        continue;
      }
      if (std::abs(nd) < (own && tangentOwn_ ? kSelfGraze : kGraze)) continue;
      // The curve lies up to its tolerance off its faces (and its vertices off the faces
      // meeting there): a sliver of such a face beyond it is met within about the tolerance
      // over |n̂·d̂| (the sine of the ray's angle with it). Grazing hits are left to the rules
      // above (capped: a ray landing near a silhouette is not a sliver).
      if (w < kOwnTolFactor * ownTol_ / std::max(std::abs(nd), kSliverMinSine)) continue;
      if (nd > 0) {
        backW = std::min(backW, w);
        continue;
      }
      if (w < bestW) {
        bestW = w;
        best.face = f;
        best.p = inter_.Pnt(i);
      }
    }
    // A crossing that leaves material (n·d > 0) first, or together with the first front-facing
    // one (two faces in contact, e.g. a part standing on a slab): the ray started inside (a
    // concave contour), so it bounds nothing.
    if (best.face >= 0 && backW <= bestW + kTieRel * m_.diag) best.face = -1;
    if (touchFront >= 0 && touchBack < 0) {
      best.face = touchFront;
      best.p = c;
    }
    return best;
  }

  /// Cut lines of one contour, as point runs on one face each.
  struct Run {
    int face = -1;
    std::vector<double> t;
    std::vector<gp_Pnt> p;
    bool startsAtContourEnd = false, endsAtContourEnd = false;
  };

  std::vector<Run> trace(const Curve3& c, const gp_Dir& d, const std::vector<int>& own) {
    const double t0 = c.firstParam(), t1 = c.lastParam();
    double length = 0;
    {
      glm::dvec3 prev = c.eval(t0);
      for (int i = 1; i <= 64; ++i) {
        const glm::dvec3 q = c.eval(t0 + (t1 - t0) * i / 64.0);
        length += glm::length(q - prev);
        prev = q;
      }
    }
    const int n = std::clamp(static_cast<int>(std::ceil(length / (kSampleStepRel * m_.diag))), kMinSamples, kMaxSamples);
    auto at = [&](double t) { return hitAt(c, t, d, own); };
    struct Sample {
      double t;
      Hit h;
    };
    std::vector<Sample> s;
    for (int i = 0; i <= n; ++i) {
      const double t = t0 + (t1 - t0) * i / n;
      s.push_back({t, at(t)});
    }
    std::vector<Run> runs;
    Run cur;
    auto flush = [&] {
      if (cur.face >= 0 && cur.p.size() >= 2) runs.push_back(cur);
      cur = Run{};
    };
    auto push = [&](double t, const Hit& h) {
      if (cur.face != h.face) flush();
      cur.face = h.face;
      cur.t.push_back(t);
      cur.p.push_back(h.p);
    };
    if (s[0].h.face >= 0) push(s[0].t, s[0].h);
    for (size_t i = 0; i + 1 < s.size(); ++i) refine(at, s[i].t, s[i].h, s[i + 1].t, s[i + 1].h, 0, push, flush);
    flush();
    for (Run& r : runs) {
      r.startsAtContourEnd = r.t.front() == t0;
      r.endsAtContourEnd = r.t.back() == t1;
    }
    return runs;
  }

 private:
  const AccessSplit::Impl& m_;
  IntCurvesFace_ShapeIntersector& inter_;
  double tol_;
  bool tangentOwn_ = false;
  double ownTol_ = 0;

  Hit hitAt(const Curve3& c, double t, const gp_Dir& d, const std::vector<int>& own) {
    return firstHit(toPnt(c.eval(t)), d, own);
  }

  static double distToSegment(const gp_Pnt& p, const gp_Pnt& a, const gp_Pnt& b) {
    const gp_Vec ab(a, b), ap(a, p);
    const double L2 = ab.SquareMagnitude();
    if (L2 <= 0) return ap.Magnitude();
    const double s = std::clamp(ap.Dot(ab) / L2, 0.0, 1.0);
    return gp_Vec(a.XYZ() + s * ab.XYZ(), p.XYZ()).Magnitude();
  }

  /// Emit the samples of (ta, tb] in order (a at ta already emitted when it hit): subdivide
  /// until the polyline is within the tolerance and chords are short; where the hit changes
  /// face or jumps, bisect to the jump and end the run there.
  template <class At, class Push, class Flush>
  void refine(At& at, double ta, const Hit& a, double tb, const Hit& b, int depth, Push& push, Flush& flush) {
    if (a.face < 0 && b.face < 0) {
      // Both miss: a short run between them is ignored (below the sampling step).
      return;
    }
    const double tm = 0.5 * (ta + tb);
    if (a.face >= 0 && a.face == b.face) {
      const double chord = a.p.Distance(b.p);
      if (chord <= kChordDone * tol_ || depth >= kMaxDepth) {
        if (chord > kJumpChord * tol_ && depth >= kMaxDepth) {  // a jump on the same face
          flush();
        }
        push(tb, b);
        return;
      }
      const Hit mh = at(tm);
      if (mh.face == a.face && distToSegment(mh.p, a.p, b.p) <= tol_ && chord <= kMaxChordRel * m_.diag &&
          mh.p.Distance(a.p) < chord && mh.p.Distance(b.p) < chord) {
        push(tm, mh);
        push(tb, b);
        return;
      }
      refine(at, ta, a, tm, mh, depth + 1, push, flush);
      refine(at, tm, mh, tb, b, depth + 1, push, flush);
      return;
    }
    // Different faces (or a miss on one side): bisect to the jump, a's side kept on a's face.
    double lo = ta, hi = tb;
    Hit hlo = a, hhi = b;
    for (int k = 0; k < kBisections; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      const Hit h = at(mid);
      if (h.face == a.face) {
        lo = mid;
        hlo = h;
      } else {
        hi = mid;
        hhi = h;
      }
    }
    if (a.face >= 0 && lo > ta) refine(at, ta, a, lo, hlo, depth + 1, push, flush);
    flush();
    if (hhi.face >= 0) push(hi, hhi);
    if (hi < tb && depth < kMaxDepth) refine(at, hi, hhi, tb, b, depth + 1, push, flush);
  }

};

/// A cut curve through the run's points (a fit within tol of them that follows their polyline to
/// kFitMidFactor·polylineTol), extended by extendStart / extendEnd at those ends; null when
/// the run is too short.
Handle(Geom_BSplineCurve) interpolateRun(const Tracer::Run& r, double tol, double polylineTol, double extendStart,
                                         double extendEnd) {
  std::vector<gp_Pnt> pts;
  std::vector<double> ts;
  for (size_t i = 0; i < r.p.size(); ++i) {
    const bool last = i + 1 == r.p.size();
    if (!pts.empty() && pts.back().Distance(r.p[i]) < tol) {
      if (!last || pts.size() < 2) continue;
      pts.back() = r.p[i];  // keep the exact end
      ts.back() = r.t[i];
      continue;
    }
    pts.push_back(r.p[i]);
    ts.push_back(r.t[i]);
  }
  if (pts.size() < 2) return nullptr;
  // Extend along the end chords (ends where the first hit jumps: they must cross what they
  // end on); ends at the contour's own ends are snapped to their neighbours' instead.
  auto ext = [&](const gp_Pnt& end, const gp_Pnt& prev, double tEnd, double tPrev, double extend, gp_Pnt& q, double& tq) {
    gp_Vec v(prev, end);
    const double L = v.Magnitude();
    q = end.Translated(v.Multiplied(extend / L));
    tq = tEnd + (tEnd - tPrev) * extend / L;
  };
  gp_Pnt q0, q1;
  double tq0, tq1;
  if (extendStart > 0) {
    ext(pts.front(), pts[1], ts.front(), ts[1], extendStart, q0, tq0);
    pts.insert(pts.begin(), q0);
    ts.insert(ts.begin(), tq0);
  }
  if (extendEnd > 0) {
    ext(pts.back(), pts[pts.size() - 2], ts.back(), ts[ts.size() - 2], extendEnd, q1, tq1);
    pts.push_back(q1);
    ts.push_back(tq1);
  }
  Handle(TColgp_HArray1OfPnt) P = new TColgp_HArray1OfPnt(1, static_cast<int>(pts.size()));
  Handle(TColStd_HArray1OfReal) T = new TColStd_HArray1OfReal(1, static_cast<int>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) {
    P->SetValue(static_cast<int>(i) + 1, pts[i]);
    T->SetValue(static_cast<int>(i) + 1, ts[i]);
  }
  // Parameters must increase strictly.
  for (int i = 2; i <= T->Length(); ++i)
    if (!(T->Value(i) > T->Value(i - 1))) return nullptr;
  // A least-squares B-spline within the tolerance of the points (far fewer poles than an
  // interpolation through all of them: the splitter and the area integration work per span).
  auto followsPolyline = [&](const Handle(Geom_BSplineCurve)& c) {
    for (int i = 1; i < P->Length(); ++i) {
      const gp_Pnt mid = c->Value(0.5 * (T->Value(i) + T->Value(i + 1)));
      const gp_Pnt a = P->Value(i), b = P->Value(i + 1);
      const gp_Vec ab(a, b);
      const double L2 = ab.SquareMagnitude();
      const double s = L2 > 0 ? std::clamp(gp_Vec(a, mid).Dot(ab) / L2, 0.0, 1.0) : 0.0;
      if (mid.Distance(a.Translated(ab * s)) > kFitMidFactor * polylineTol) return false;
    }
    return true;
  };
  for (const int degMax : {kApproxDegMax, kApproxDegMin}) {
    GeomAPI_PointsToBSpline approx(P->Array1(), T->Array1(), kApproxDegMin, degMax, GeomAbs_C2, kFitFraction * tol);
    if (approx.IsDone() && followsPolyline(approx.Curve())) return approx.Curve();
  }
  GeomAPI_Interpolate interp(P, T, false, kFitFraction * tol);
  interp.Perform();
  if (!interp.IsDone()) return nullptr;
  return interp.Curve();
}

}  // namespace

AccessSplitResult AccessSplit::run(const std::string& path, const std::vector<AccessDirectionInput>& directions,
                                   const AccessOptions& options) {
  AccessSplitResult R;
  Impl& m = *impl_;
  detail::LoadedStep loaded = detail::loadStep(path, ReadOptions{});
  if (loaded.status != ReadStatus::Ok && loaded.status != ReadStatus::Partial) {
    R.message = loaded.message;
    return R;
  }
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  std::string error;
  const bool ran = guarded(
      [&] {
        m.shape = loaded.shape;
        int fe = 0;
        for (TopExp_Explorer ex(m.shape, TopAbs_FACE); ex.More(); ex.Next(), ++fe) {
          const int k = m.faceMap.Add(ex.Current()) - 1;
          m.explorerToMap.push_back(k);
          if (k == static_cast<int>(m.mapToExplorer.size())) m.mapToExplorer.push_back(fe);
        }
        for (int k = 1; k <= m.faceMap.Extent(); ++k) m.surfaces.emplace_back(TopoDS::Face(m.faceMap(k)));
        Bnd_Box box;
        BRepBndLib::AddOptimal(m.shape, box, false, false);
        m.diag = box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent());
        R.diagonal = m.diag;
        const double tol = options.tolRel * m.diag;

        // Areas of the original faces, and how well their edges define them.
        for (int f : m.explorerToMap) {
          const TopoDS_Face face = TopoDS::Face(m.faceMap(f + 1));
          R.faceAreas.push_back(faceAreaGreen(face, kAreaEps));
          R.faceAreaUncertainty.push_back(areaUncertainty(face));
        }

        // 1. Cut lines.
        auto t0 = std::chrono::steady_clock::now();
        IntCurvesFace_ShapeIntersector inter;
        inter.Load(m.shape, 0.1 * tol);
        Tracer tracer(m, inter, options.tolRel);
        TopTools_ListOfShape tools;
        BRep_Builder builder;
        auto addCurve = [&](const Handle(Geom_BSplineCurve)& curve, double edgeTol) {
          if (curve.IsNull()) return;
          BRepBuilderAPI_MakeEdge me(curve);
          if (!me.IsDone()) return;
          TopoDS_Edge edge = me.Edge();
          builder.UpdateEdge(edge, std::max(Precision::Confusion(), edgeTol));
          tools.Append(edge);
          ++R.stats.cutCurves;
        };
        for (size_t di = 0; di < directions.size(); ++di) {
          const AccessDirectionInput& D = directions[di];
          const gp_Dir d = gp_Dir(toVec(D.direction));
          std::vector<Tracer::Run> runs;
          for (size_t ci = 0; ci < D.contours.size(); ++ci) {
            if (cancelled()) return;
            const AccessContour& C = D.contours[ci];
            progress("direction " + std::to_string(di + 1) + ": tracing contour " + std::to_string(ci + 1) + "/" +
                     std::to_string(D.contours.size()));
            ++R.stats.contours;
            std::vector<int> own;
            for (int f : C.faces)
              if (f >= 0 && f < static_cast<int>(m.explorerToMap.size())) own.push_back(m.explorerToMap[f]);
            if (C.cutsItsFace) {
              // The silhouette itself: the solver's curve lies within its tolerance of the face
              // (the contours are solved to the same relative tolerance).
              addCurve(detail::toOcct(C.curve), 2 * tol);
            }
            tracer.setTangent(C.cutsItsFace);
            tracer.setOwnTolerance(C.tolerance);
            for (Tracer::Run& run : tracer.trace(C.curve, d, own)) runs.push_back(std::move(run));
          }
          // Ends at the contours' own ends: the loop's next contour starts there, so its run
          // starts at (nearly) the same point; snap them together (one vertex).
          std::vector<gp_Pnt*> ends;
          for (Tracer::Run& r : runs) {
            if (r.startsAtContourEnd) ends.push_back(&r.p.front());
            if (r.endsAtContourEnd) ends.push_back(&r.p.back());
          }
          const double snap = kSnapRel * m.diag;
          for (size_t i = 0; i < ends.size(); ++i)
            for (size_t j = 0; j < i; ++j)
              if (ends[i]->Distance(*ends[j]) < snap) {
                *ends[i] = *ends[j];
                break;
              }
          // Ends where the first hit jumps: one that comes within the snap distance of a
          // contour's end (a silhouette meeting an edge, two edges meeting) ends there — the
          // hits degenerate next to such a point (the ray grazes the face the silhouette lies
          // on), and a run stopping short of it leaves its region open.
          std::vector<gp_Pnt> junctions;
          for (const AccessContour& C : D.contours) {
            junctions.push_back(toPnt(C.curve.eval(C.curve.firstParam())));
            junctions.push_back(toPnt(C.curve.eval(C.curve.lastParam())));
          }
          // ... and one that stops short of a silhouette of its face (the rays graze that
          // face there: the same random chord) ends on it, at its nearest point.
          std::vector<std::pair<int, Handle(Geom_BSplineCurve)>> silhouettes;
          for (const AccessContour& C : D.contours)
            if (C.cutsItsFace && !C.faces.empty() && C.faces[0] >= 0 && C.faces[0] < static_cast<int>(m.explorerToMap.size()))
              silhouettes.emplace_back(m.explorerToMap[C.faces[0]], detail::toOcct(C.curve));
          auto snapToJunction = [&](gp_Pnt& p, int face) {
            const double radius = kJunctionSnapRel * m.diag;
            for (const gp_Pnt& q : junctions)
              if (p.Distance(q) < radius &&
                  BRepExtrema_DistShapeShape(BRepBuilderAPI_MakeVertex(q).Vertex(), TopoDS::Face(m.faceMap(face + 1))).Value() <
                      kOnFaceRel * m.diag) {
                p = q;
                return true;
              }
            for (const auto& [f, curve] : silhouettes) {
              if (f != face) continue;
              GeomAPI_ProjectPointOnCurve proj(p, curve);
              if (proj.NbPoints() > 0 && proj.LowerDistance() < radius) {
                p = proj.NearestPoint();
                return true;
              }
            }
            return false;
          };
          for (Tracer::Run& run : runs) {
            // A run wholly within the snap radius of one contour end is noise of the rays
            // grazing the faces meeting there (its ends would both snap to that point).
            const bool cornerNoise = std::any_of(junctions.begin(), junctions.end(), [&](const gp_Pnt& q) {
              return std::all_of(run.p.begin(), run.p.end(), [&](const gp_Pnt& p) { return p.Distance(q) < kJunctionSnapRel * m.diag; });
            });
            if (cornerNoise) {
              ++R.stats.cornerRunsDropped;
              continue;
            }
            const bool startSnapped = !run.startsAtContourEnd && snapToJunction(run.p.front(), run.face);
            const bool endSnapped = !run.endsAtContourEnd && snapToJunction(run.p.back(), run.face);
            R.stats.runEndsSnapped += static_cast<int>(startSnapped) + static_cast<int>(endSnapped);
            Handle(Geom_BSplineCurve) rc = interpolateRun(run, tol, std::max(tol, kPolylineRel * m.diag), run.startsAtContourEnd || startSnapped ? 0 : kExtendRel * m.diag,
                                                         run.endsAtContourEnd || endSnapped ? 0 : kExtendRel * m.diag);
            addCurve(rc, 2 * kFitFraction * tol);
          }
        }
        R.stats.raysTraced = tracer.rays;
        R.stats.traceMs = ms(t0);
        if (cancelled()) return;

        // 2. Split.
        t0 = std::chrono::steady_clock::now();
        progress("splitting faces by " + std::to_string(R.stats.cutCurves) + " cut curves");
        // Per face (map index): its pieces. The splitter's result is checked — every piece
        // valid, the pieces' areas summing to their face's — and, where it fails, the split is
        // tried again with the next fuzzy value (coincidences the first one missed or merged).
        std::vector<std::vector<TopoDS_Face>> images(m.faceMap.Extent());
        if (!tools.IsEmpty()) {
          // Each attempt is scored by its faces that do not check; the first clean one is
          // taken, else the one with the fewest such faces (reported).
          int bestBad = -1;
          for (size_t attempt = 0; attempt < kFuzzyRel.size() && bestBad != 0; ++attempt) {
            if (cancelled()) return;
            ++R.stats.splitAttempts;
            BRepAlgoAPI_Splitter splitter;
            TopTools_ListOfShape args;
            args.Append(m.shape);
            splitter.SetArguments(args);
            splitter.SetTools(tools);
            splitter.SetFuzzyValue(kFuzzyRel[attempt] * m.diag);
            splitter.SetRunParallel(false);
            splitter.Build();
            if (!splitter.IsDone()) continue;
            std::vector<std::vector<TopoDS_Face>> im(m.faceMap.Extent());
            int bad = 0;
            for (int f = 0; f < m.faceMap.Extent(); ++f) {
              const TopoDS_Face original = TopoDS::Face(m.faceMap(f + 1));
              for (TopTools_ListIteratorOfListOfShape it(splitter.Modified(original)); it.More(); it.Next())
                im[f].push_back(TopoDS::Face(it.Value()));
              if (im[f].empty()) im[f].push_back(original);
              if (im[f].size() == 1 && im[f][0].IsSame(original)) continue;
              double sum = 0;
              bool good = true;
              for (const TopoDS_Face& piece : im[f]) {
                const double a = faceAreaGreen(piece, kAreaEps);
                sum += a;
                if (!(a > 0) || !BRepCheck_Analyzer(piece).IsValid()) good = false;
              }
              const double area = R.faceAreas[m.mapToExplorer[f]];
              if (!good || std::abs(sum - area) > kAreaCheckRel * area + R.faceAreaUncertainty[m.mapToExplorer[f]]) ++bad;
            }
            if (bestBad < 0 || bad < bestBad) {
              bestBad = bad;
              images = std::move(im);
              m.result = splitter.Shape();
            }
          }
          if (bestBad < 0) {
            error = "the face splitter failed";
            return;
          }
          if (bestBad > 0)
            R.warnings.push_back(std::to_string(bestBad) + " face(s) whose split pieces do not check (invalid, or areas " +
                                 "not summing to the face's): their classes are approximate");
          R.stats.facesSplitUnchecked = bestBad;
        } else {
          m.result = m.shape;
          for (int f = 0; f < m.faceMap.Extent(); ++f) images[f].push_back(TopoDS::Face(m.faceMap(f + 1)));
        }
        R.stats.splitMs = ms(t0);

        // 3. Classify every piece.
        Handle(BRepTools_ReShape) reshape = new BRepTools_ReShape;
        t0 = std::chrono::steady_clock::now();
        progress("classifying pieces");
        Handle(IntTools_Context) context = new IntTools_Context;
        IntCurvesFace_ShapeIntersector cls;
        cls.Load(m.shape, 0.1 * tol);
        std::vector<gp_Dir> dirs;
        for (const auto& D : directions) dirs.push_back(gp_Dir(toVec(D.direction)));
        for (size_t e = 0; e < m.explorerToMap.size(); ++e) {
          if (cancelled()) return;
          const int f = m.explorerToMap[e];
          if (m.mapToExplorer[f] != static_cast<int>(e)) continue;  // a repeated face: once
          const TopoDS_Face original = TopoDS::Face(m.faceMap(f + 1));
          (images[f].size() > 1 ? R.stats.facesSplit : R.stats.facesWhole)++;
          bool noRay = true;
          for (TopoDS_Face piece : images[f]) {
            // A piece the checker rejects (e.g. a wire the splitter oriented wrongly) is healed
            // by ShapeFix_Face and replaced in the result.
            if (!BRepCheck_Analyzer(piece).IsValid()) {
              ShapeFix_Face fix(piece);
              fix.Perform();
              const TopoDS_Face fixed = fix.Face();
              if (BRepCheck_Analyzer(fixed).IsValid()) {
                reshape->Replace(piece, fixed);
                piece = fixed;
                ++R.stats.piecesHealed;
              } else {
                R.warnings.push_back("face " + std::to_string(e + 1) + ": a piece the shape checker rejects");
              }
            }
            AccessPiece P;
            P.face = static_cast<int>(e);
            P.area = faceAreaGreen(piece, kAreaEps);
            P.frontFacing.assign(directions.size(), false);
            P.accessible.assign(directions.size(), false);
            P.agreeing.assign(directions.size(), 0);
            // Interior points: the splitter's own, then a uv grid, evenly thinned.
            std::vector<gp_Pnt2d> pts;
            gp_Pnt p3;
            gp_Pnt2d p2;
            if (BOPTools_AlgoTools3D::PointInFace(piece, p3, p2, context) == 0) pts.push_back(p2);
            double u0, u1, v0, v1;
            BRepTools::UVBounds(piece, u0, u1, v0, v1);
            BRepTopAdaptor_FClass2d fc(piece, 1e-9);
            std::vector<gp_Pnt2d> grid;
            for (int i = 0; i < kGrid; ++i)
              for (int j = 0; j < kGrid; ++j) {
                const gp_Pnt2d q(u0 + (u1 - u0) * (i + 0.5) / kGrid, v0 + (v1 - v0) * (j + 0.5) / kGrid);
                if (fc.Perform(q) == TopAbs_IN) grid.push_back(q);
              }
            const size_t want = std::min(kClassifyPoints - pts.size(), grid.size());
            for (size_t k = 0; k < want; ++k) pts.push_back(grid[k * grid.size() / want]);
            BRepAdaptor_Surface ps(piece);
            if (!pts.empty()) P.point = toGlm(ps.Value(pts.front().X(), pts.front().Y()));
            P.points = static_cast<int>(pts.size());
            for (size_t di = 0; di < dirs.size(); ++di) {
              int front = 0, yes = 0;
              for (const gp_Pnt2d& uv : pts) {
                BRepLProp_SLProps props(ps, uv.X(), uv.Y(), 1, 1e-12);
                if (!props.IsNormalDefined()) continue;
                gp_Dir n = props.Normal();
                if (piece.Orientation() == TopAbs_REVERSED) n.Reverse();
                if (!(n.Dot(dirs[di]) < -kFacing)) continue;
                ++front;
                noRay = false;
                ++R.stats.raysClassified;
                // From just off the surface along n (the ray climbs away from it too), so that
                // the point's own surface is not met again next to it.
                const gp_Pnt start = props.Value().Translated(gp_Vec(n) * (kLiftRel * m.diag));
                cls.Perform(gp_Lin(start, dirs[di].Reversed()), 0, Precision::Infinite());
                const bool blocked = cls.IsDone() && cls.NbPnt() > 0;
                if (!blocked) ++yes;
              }
              const int no = P.points - yes;
              P.frontFacing[di] = 2 * front > P.points;
              P.accessible[di] = yes > no;
              P.agreeing[di] = std::max(yes, no);
              if (yes > 0 && no > 0) ++R.stats.disagreeingPieces;
            }
            R.pieces.push_back(P);
            m.pieceFaces.push_back(piece);
          }
          if (noRay) ++R.stats.facesNoRay;
        }
        if (R.stats.piecesHealed > 0) m.result = reshape->Apply(m.result);
        R.stats.pieces = static_cast<int>(R.pieces.size());
        R.stats.classifyMs = ms(t0);
      },
      error);
  if (cancelled()) {
    R.message = path + ": interrupted";
    return R;
  }
  if (!ran || !error.empty()) {
    R.message = path + ": accessibility: " + (error.empty() ? "OpenCASCADE failed" : error);
    return R;
  }
  R.ok = true;
  return R;
}

WriteResult AccessSplit::write(const std::string& path, const std::string& partName, const std::vector<std::string>& pieceNames,
                               const std::vector<std::array<double, 3>>& pieceColors,
                               const std::vector<CurveGroup>& curves) const {
  const Impl& m = *impl_;
  if (m.result.IsNull()) return {WriteStatus::InvalidInput, path + ": nothing to write (no split part)"};
  if (pieceNames.size() != m.pieceFaces.size() || pieceColors.size() != m.pieceFaces.size())
    return {WriteStatus::InvalidInput, path + ": one name and colour per piece expected"};
  return detail::writeDocument(path, [&](const Handle(XCAFDoc_ShapeTool)& shapes, const Handle(XCAFDoc_ColorTool)& colors,
                                         std::string& error) {
    const TDF_Label label = shapes->AddShape(m.result, /*makeAssembly=*/false);
    detail::setName(label, partName);
    for (size_t i = 0; i < m.pieceFaces.size(); ++i) {
      const TDF_Label sub = shapes->AddSubShape(label, m.pieceFaces[i]);
      if (sub.IsNull()) continue;
      detail::setName(sub, pieceNames[i]);
      const auto& c = pieceColors[i];
      colors->SetColor(sub, Quantity_Color(c[0], c[1], c[2], Quantity_TOC_RGB), XCAFDoc_ColorSurf);
    }
    for (size_t g = 0; g < curves.size(); ++g) {
      BRep_Builder builder;
      TopoDS_Compound compound;
      builder.MakeCompound(compound);
      for (size_t i = 0; i < curves[g].items.size(); ++i) {
        const Curve3& c = curves[g].items[i].curve;
        if (!c.isValid()) {
          error = "curve group " + std::to_string(g + 1) + " item " + std::to_string(i + 1) + ": invalid B-spline curve";
          return false;
        }
        BRepBuilderAPI_MakeEdge me(detail::toOcct(c));
        if (me.IsDone()) builder.Add(compound, me.Edge());
      }
      const TDF_Label cl = shapes->AddShape(compound, /*makeAssembly=*/false);
      detail::setName(cl, curves[g].name);
    }
    return true;
  });
}

}  // namespace sv::occ

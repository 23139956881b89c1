/// Shadow volumes of shapes built with OpenCASCADE, checked against independent oracles:
///  - contour kinds, counts and lengths against the analytic answer (box, cylinder, cone,
///    sphere, torus) in both light kinds;
///  - orientation (Definition 2): at points of every shadow surface, a point just outside it
///    (along its normal) is lit and a point just inside is shadowed, wherever the surface bounds
///    the shadow — "shadowed" decided by a ray toward the light against the OCCT shape
///    (IntCurvesFace_ShapeIntersector), which knows nothing of the contours;
///  - the torus anomaly (Sec. 4.1): two of the four arcs of the star are reversed.
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom_Surface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <STEPControl_Reader.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Ax2.hxx>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <string>

#include "occ_bridge/step_reader.h"
#include "shadowvol/casting.h"
#include "shadowvol/contours.h"
#include "sv_samples/sample_shapes.h"
#include "shadow_oracle.h"
#include "test_support.h"

namespace sv::test {
namespace {

/// The oracle's points sit this far off a shadow surface (relative to the model's diagonal):
/// 100 times the contours' tolerance (1e-7), and small beside the distance to neighbouring
/// contours' shadow surfaces (a lid's fold runs 3e-4 beside its rim on the teapot), which
/// would otherwise lie between the two points.
constexpr double kOffsetRel = 1e-5;
/// Distances from the contour along the rulings at which the surfaces are probed (relative
/// to the diagonal) and the contour parameters (fractions of its range).
constexpr double kProbeDistances[] = {0.03, 0.15, 0.5};
constexpr double kProbeParams[] = {0.13, 0.31, 0.5, 0.69, 0.87};
/// At least this fraction of the probes must find the surface bounding the shadow (so that
/// the orientation test cannot pass by never deciding anything).
constexpr double kMinBoundingFraction = 0.2;
/// Analytic lengths: relative agreement expected of contour lengths (the solver works at 1e-7
/// of the diagonal; the length is measured on a 256-chord polyline, sag ~1e-5 on a circle).
constexpr double kLengthRel = 1e-4;

struct Scene {
  TopoDS_Shape shape;
  Model model;
};

Scene sceneOf(const TopoDS_Shape& shape, const std::string& name) {
  Scene s;
  s.shape = shape;
  const occ::ReadResult r = occ::readStep(writeStepFile(shape, name + ".step"));
  EXPECT_EQ(r.status, occ::ReadStatus::Ok) << r.message;
  s.model = r.model;
  return s;
}


struct OrientationCheck {
  int probes = 0, bounding = 0, wrong = 0, unclear = 0;
  std::string firstWrong;
};

OrientationCheck checkOrientation(const Scene& sc, const LightContours& lc, const Light& light) {
  OrientationCheck r;
  ShadowOracle oracle(sc.shape, light);
  const double diag = sc.model.box.diagonal(), L = castLength(sc.model.box), eps = kOffsetRel * diag;
  for (size_t k = 0; k < lc.contours.size(); ++k) {
    const Contour& c = lc.contours[k];
    const CastResult cast = castContour(c.xyz, light, L);
    EXPECT_TRUE(cast.ok) << cast.message;
    if (!cast.ok) continue;
    const BSplineSurface& S = cast.surface;
    for (double ft : kProbeParams) {
      const double t = S.u0() + ft * (S.u1() - S.u0());
      const double ruling = glm::length(S.eval(t, 1.0) - S.eval(t, 0.0));
      for (double fd : kProbeDistances) {
        const double s = fd * diag / ruling;
        const SurfaceDerivs D = S.derivs(t, s);
        const glm::dvec3 n = glm::cross(D.Su, D.Sv);
        if (glm::length(n) == 0) continue;
        const glm::dvec3 N = glm::normalize(n);
        ++r.probes;
        const bool in = oracle.shadowed(D.S - eps * N);
        const int hitsIn = oracle.hits();
        const bool out = oracle.shadowed(D.S + eps * N);
        const int hitsOut = oracle.hits();
        // The surface bounds the shadow here when crossing it changes the number of sheets the
        // ray to the light crosses by the surface's occlusion count (section 3.1, Fig. 3); where
        // other surfaces interfere (junctions, cusps, another shadow) it decides nothing.
        if (in == out && hitsIn == hitsOut) continue;
        if (std::abs(hitsIn - hitsOut) != c.occlusion) {
          ++r.unclear;
          continue;
        }
        ++r.bounding;
        if (hitsOut > hitsIn) {
          if (r.wrong++ == 0)
            r.firstWrong = std::string(toString(c.kind)) + " contour " + std::to_string(k) + " of face " +
                           std::to_string(c.sourceFace + 1) + " at t " + std::to_string(ft) + ", distance " +
                           std::to_string(fd) + " (hits inside " + std::to_string(hitsIn) + ", outside " +
                           std::to_string(hitsOut) + ", contour length " + std::to_string(c.length) + ", against " +
                           std::to_string(c.againstFaceNormal) + ")";
        }
      }
    }
  }
  return r;
}

void expectOriented(const Scene& sc, const LightContours& lc, const Light& light) {
  const OrientationCheck o = checkOrientation(sc, lc, light);
  EXPECT_EQ(o.wrong, 0) << o.firstWrong << " (" << o.wrong << " of " << o.bounding << " bounding probes wrong)";
  EXPECT_GE(o.bounding, kMinBoundingFraction * o.probes) << o.bounding << " of " << o.probes << " probes bound the shadow";
}

void expectClosedLoops(const LightContours& lc) {
  EXPECT_FALSE(lc.loops.empty());
  for (const ContourLoop& L : lc.loops)
    EXPECT_TRUE(L.closed) << "a loop of " << L.contours.size() << " contours is open: " << (L.why.empty() ? "" : L.why.front());
  EXPECT_TRUE(lc.problems.empty()) << lc.problems.front();
  EXPECT_EQ(lc.interior.unfinishedFaces, 0);
}

double totalLength(const LightContours& lc, ContourKind k) {
  double s = 0;
  for (const Contour& c : lc.contours)
    if (c.kind == k) s += c.length;
  return s;
}

int countKind(const LightContours& lc, ContourKind k) {
  int n = 0;
  for (const Contour& c : lc.contours) n += c.kind == k;
  return n;
}

const Light kOblique = Light::directional(glm::dvec3(-0.3, -0.5, -0.8));

TEST(ShadowVolume, BoxHasOnlySharedEdgeSilhouettes) {
  const Scene sc = sceneOf(BRepPrimAPI_MakeBox(2.0, 3.0, 1.0).Shape(), "box");
  // Directional: faces +x, +y, +z lit; the six edges between them and the others. A point
  // light beyond the corner (2, 3, 1) sees the same three faces.
  for (const Light& light : {kOblique, Light::point(glm::dvec3(4, 5, 6))}) {
    const LightContours lc = modelContours(sc.model, light);
    EXPECT_EQ(countKind(lc, ContourKind::SharedEdge), 6);
    EXPECT_EQ(countKind(lc, ContourKind::Silhouette), 0);
    EXPECT_EQ(countKind(lc, ContourKind::Boundary), 0);
    // The silhouette hexagon: 2 + 3 + 1 on each side of the lit corner, twice.
    EXPECT_NEAR(totalLength(lc, ContourKind::SharedEdge), 12.0, kLengthRel * 12.0);
    EXPECT_EQ(lc.edges.edgesShared, 12);
    EXPECT_EQ(lc.edges.edgesSkipped, 6);  // planar faces: every edge decided by the patch signs
    expectClosedLoops(lc);
    EXPECT_EQ(lc.loops.size(), 1u);
    expectOriented(sc, lc, light);
  }
}

TEST(ShadowVolume, CylinderRulingsAndCapArcs) {
  const Scene sc = sceneOf(BRepPrimAPI_MakeCylinder(1.0, 2.0).Shape(), "cylinder");
  // Axis z, radius 1, height 2. For any light direction with a horizontal component the
  // silhouettes are the two rulings (length 2 each) where the horizontal normal is ⟂ V; the
  // top cap is lit and the bottom is not, so the shared-edge silhouettes are the unlit half
  // of the top circle and the lit half of the bottom one (π each).
  const LightContours lc = modelContours(sc.model, kOblique);
  EXPECT_NEAR(totalLength(lc, ContourKind::Silhouette), 4.0, kLengthRel * 4.0);
  EXPECT_NEAR(totalLength(lc, ContourKind::SharedEdge), 2 * M_PI, kLengthRel * 2 * M_PI);
  expectClosedLoops(lc);
  expectOriented(sc, lc, kOblique);
  // A point light above and beside: rulings again (the cone of tangents from l), caps' arcs.
  const Light point = Light::point(glm::dvec3(3, 2, 5));
  const LightContours lp = modelContours(sc.model, point);
  EXPECT_NEAR(totalLength(lp, ContourKind::Silhouette), 4.0, kLengthRel * 4.0);
  EXPECT_GT(countKind(lp, ContourKind::SharedEdge), 1);
  expectClosedLoops(lp);
  expectOriented(sc, lp, point);
}

TEST(ShadowVolume, ConeRulingsAndCapArcs) {
  const double r1 = 1.0, r2 = 0.3, h = 2.0;
  const Scene sc = sceneOf(BRepPrimAPI_MakeCone(r1, r2, h).Shape(), "cone");
  const double slant = std::hypot(h, r1 - r2);
  for (const Light& light : {kOblique, Light::point(glm::dvec3(4, 3, 6))}) {
    const LightContours lc = modelContours(sc.model, light);
    // Two whole rulings (the light is outside the cone's double cone of tangents).
    EXPECT_NEAR(totalLength(lc, ContourKind::Silhouette), 2 * slant, kLengthRel * 2 * slant);
    EXPECT_GE(countKind(lc, ContourKind::SharedEdge), 2);
    expectClosedLoops(lc);
    expectOriented(sc, lc, light);
  }
}

TEST(ShadowVolume, SphereOneLoopOfTheRightLength) {
  const double r = 1.5;
  const Scene sc = sceneOf(BRepPrimAPI_MakeSphere(gp_Pnt(0.5, -0.2, 1.0), r).Shape(), "sphere");
  // Directional: a great circle. Point light at distance D: the circle of tangency has radius
  // r·sqrt(1 − r²/D²).
  const LightContours ld = modelContours(sc.model, kOblique);
  EXPECT_EQ(countKind(ld, ContourKind::Silhouette), 1);
  EXPECT_EQ(ld.contours.size(), 1u);  // seams and poles are no contour
  EXPECT_NEAR(totalLength(ld, ContourKind::Silhouette), 2 * M_PI * r, kLengthRel * 2 * M_PI * r);
  EXPECT_FALSE(ld.contours[0].againstFaceNormal);  // convex: the normal already points out
  expectClosedLoops(ld);
  expectOriented(sc, ld, kOblique);
  const glm::dvec3 l(4.0, 3.0, 5.0);
  const double D = glm::length(l - glm::dvec3(0.5, -0.2, 1.0));
  const LightContours lp = modelContours(sc.model, Light::point(l));
  EXPECT_EQ(lp.contours.size(), 1u);
  const double expected = 2 * M_PI * r * std::sqrt(1 - r * r / (D * D));
  EXPECT_NEAR(totalLength(lp, ContourKind::Silhouette), expected, kLengthRel * expected);
  expectClosedLoops(lp);
  expectOriented(sc, lp, Light::point(l));
}

TEST(ShadowVolume, TorusAnomalyTwoOfFourArcsReversed) {
  // The sample's torus (R = 2, r = 0.5, axis z) and light, 25.6° below its plane: the inner
  // silhouette seen from the light is a star with four cusps.
  const Scene sc = sceneOf(samples::makeTorus(), "torus");
  for (const Light& light : {Light::directional(glm::dvec3(-1, -0.3, -0.5)), Light::point(glm::dvec3(6.9, 2.1, 5.0))}) {
    const LightContours lc = modelContours(sc.model, light);
    EXPECT_EQ(lc.cuspSplits, 4);
    // The outer loop (one curve, convex side) and the star's four arcs.
    ASSERT_EQ(countKind(lc, ContourKind::Silhouette), 5);
    int against = 0;
    for (const Contour& c : lc.contours) against += c.againstFaceNormal;
    EXPECT_EQ(against, 2);
    expectClosedLoops(lc);
    EXPECT_EQ(lc.loops.size(), 2u);
    expectOriented(sc, lc, light);
  }
}

TopoDS_Shape makeWavyFace() {
  TColgp_Array2OfPnt poles(1, 5, 1, 5);
  for (int i = 1; i <= 5; ++i)
    for (int j = 1; j <= 5; ++j) poles.SetValue(i, j, gp_Pnt(i, j, 0.6 * std::sin(1.3 * i) * std::cos(0.9 * j)));
  TColStd_Array1OfReal knots(1, 3);
  TColStd_Array1OfInteger mults(1, 3);
  knots.SetValue(1, 0.0), knots.SetValue(2, 0.4), knots.SetValue(3, 1.0);
  mults.SetValue(1, 4), mults.SetValue(2, 1), mults.SetValue(3, 4);
  Handle(Geom_BSplineSurface) s = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  return BRepBuilderAPI_MakeFace(s, 1e-9).Face();
}

TEST(ShadowVolume, OpenWavyPatchBoundaryCountsOne) {
  const Scene sc = sceneOf(makeWavyFace(), "wavy");
  for (const Light& light : {Light::directional(glm::dvec3(1.0, 0.3, -0.25)), Light::point(glm::dvec3(-2, 3, 2))}) {
    const LightContours lc = modelContours(sc.model, light);
    ASSERT_GE(countKind(lc, ContourKind::Boundary), 4);  // the four free edges (split where F changes sign)
    EXPECT_GT(countKind(lc, ContourKind::Silhouette), 0) << "the light grazes the waves: folds expected";
    for (const Contour& c : lc.contours) EXPECT_EQ(c.occlusion, c.kind == ContourKind::Boundary ? 1 : 2);
    expectClosedLoops(lc);
    expectOriented(sc, lc, light);
  }
}

TEST(ShadowVolume, TeapotBoundariesCountOne) {
  const Scene sc = sceneOf(samples::makeTeapot(), "teapot");
  for (const Light& light : {Light::directional(glm::dvec3(0.7, 0.35, -0.62)), Light::point(glm::dvec3(6, 4, 8))}) {
    const LightContours lc = modelContours(sc.model, light);
    EXPECT_GT(countKind(lc, ContourKind::Boundary), 0);
    EXPECT_GT(countKind(lc, ContourKind::Silhouette), 0);
    for (const Contour& c : lc.contours) EXPECT_EQ(c.occlusion, c.kind == ContourKind::Boundary ? 1 : 2);
    expectClosedLoops(lc);
    expectOriented(sc, lc, light);
  }
}

TEST(ShadowVolume, BoundaryWhereTheFaceRunsAlongTheLight) {
  // Light straight down: the teapot lid's rim (radius 1.3, z = 2.4) ends in a vertical skirt, so
  // at that free edge the face's inward direction is the light's direction and the first-order
  // measure (C' × V)·inward vanishes; its shadow side comes from where the face goes beyond
  // that (it turns inward, over the lid). Three of its four pieces were reversed (found by the
  // POV-Ray sweep of issue 18, eye under the spout).
  const Scene sc = sceneOf(samples::makeTeapot(), "teapot_down");
  const Light light = Light::directional(glm::dvec3(0, 0, -1));
  const LightContours lc = modelContours(sc.model, light);
  EXPECT_GT(countKind(lc, ContourKind::Boundary), 0);
  expectOriented(sc, lc, light);
}

TEST(ShadowVolume, EveryPointFarthestAcrossTheLightIsOnAContour) {
  // Light straight down on the teapot: for every direction w across the light, the point of the
  // part farthest along w lies on the part's outline seen from the light, so on a contour. The
  // handle's far end is a ring along which both of its faces are edge-on (F ≡ 0 on the shared
  // edge, the facing just inside changing where the side silhouettes meet it): the ring's outer
  // half had no contour, so the shadow's outline was open there. Oracle: OpenCASCADE's own
  // evaluation of every face on a dense (u, v) grid (the teapot's faces are whole patches).
  const Scene sc = sceneOf(samples::makeTeapot(), "teapot_support");
  const Light light = Light::directional(glm::dvec3(0, 0, -1));
  const LightContours lc = modelContours(sc.model, light);
  std::vector<glm::dvec3> onContours;
  for (const Contour& c : lc.contours)
    for (int k = 0; k <= 400; ++k) onContours.push_back(c.xyz.eval(c.xyz.firstParam() + (c.xyz.lastParam() - c.xyz.firstParam()) * k / 400));
  std::vector<glm::dvec3> pts;
  for (TopExp_Explorer ex(sc.shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face f = TopoDS::Face(ex.Current());
    double u0, u1, v0, v1;
    BRepTools::UVBounds(f, u0, u1, v0, v1);
    const Handle(Geom_Surface) S = BRep_Tool::Surface(f);
    constexpr int n = 160;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const gp_Pnt p = S->Value(u0 + (u1 - u0) * i / n, v0 + (v1 - v0) * j / n);
        pts.emplace_back(p.X(), p.Y(), p.Z());
      }
  }
  const double diag = sc.model.box.diagonal();
  int far = 0;
  for (int k = 0; k < 72; ++k) {
    const double a = 2 * M_PI * k / 72;
    const glm::dvec3 w(std::cos(a), std::sin(a), 0);
    const glm::dvec3 p = *std::max_element(pts.begin(), pts.end(), [&](const glm::dvec3& x, const glm::dvec3& y) { return glm::dot(w, x) < glm::dot(w, y); });
    double best = INFINITY;
    for (const glm::dvec3& q : onContours) best = std::min(best, glm::length(glm::dvec2(q - p)));
    // Within the grid's spacing (the support point moves along the outline by about a cell).
    if (best > 5e-3 * diag) {
      ++far;
      ADD_FAILURE() << "w at " << k * 5 << " degrees: the farthest point (" << p.x << ", " << p.y << ", " << p.z << ") is " << best / diag
                    << " of the diagonal from every contour (seen from the light)";
    }
  }
  EXPECT_EQ(far, 0);
}

/// The dome z = −(x² + y²)/2 over [−1, 1] × [y0, y1] plus tau·y, as one Bézier patch of degree
/// (2, 2) (poles by blossoming: the blossom of −x²/2 is −ab/2).
Handle(Geom_BSplineSurface) domePatch(double y0, double y1, double tau) {
  TColgp_Array2OfPnt P(1, 3, 1, 3);
  const double xs[3][2] = {{-1, -1}, {-1, 1}, {1, 1}}, ys[3][2] = {{y0, y0}, {y0, y1}, {y1, y1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double y = 0.5 * (ys[j][0] + ys[j][1]);
      const double z = -0.5 * xs[i][0] * xs[i][1] - 0.5 * ys[j][0] * ys[j][1] + tau * y;
      P.SetValue(i + 1, j + 1, gp_Pnt(0.5 * (xs[i][0] + xs[i][1]), y, z));
    }
  TColStd_Array1OfReal K(1, 2);
  K(1) = 0;
  K(2) = 1;
  TColStd_Array1OfInteger M(1, 2);
  M(1) = M(2) = 3;
  return new Geom_BSplineSurface(P, K, K, M, M, 2, 2);
}

TEST(ShadowVolume, SilhouetteCrossingAnEdge) {
  // Issue 18: a dome split along y = 0 into two faces, the half y > 0 tilted by tau across the
  // edge (positions equal, normals tau apart), a light grazing it so that the silhouette
  // crosses the edge: each face's field changes sign at its own point, and between the two
  // the edge is a shared-edge piece 1e-4..2e-4 long. Its side came from the lit face's inward
  // direction, i.e. from the tilt; beyond 2θ²/κ of it (θ the grazing angle) the curvature
  // decides. With tau = 1e-4 (a G1 edge of a file) and with tau = 0.02 (a crease, the light
  // nearly across it) it was reversed: rays 1e-5 to 1e-7 off it crossed 2 sheets on its +N
  // side, 0 on its −N side. Rays counted by sv::RayCaster (ExactShadowOracle) at 1/10 and 1/100
  // of the piece's length.
  struct Case {
    double tau;
    glm::dvec3 light;
  };
  for (const Case& k : {Case{1e-4, {1, 1, 0.3}}, Case{-1e-4, {1, 1, 0.3}}, Case{0.02, {1, 0.01, 0.3}}, Case{-0.02, {1, 0.01, 0.3}}}) {
    const double tau = k.tau;
    const Light light = Light::directional(k.light);
    SCOPED_TRACE("tau " + std::to_string(tau));
    BRepBuilderAPI_Sewing sewing(1e-7);
    sewing.Add(BRepBuilderAPI_MakeFace(domePatch(-1, 0, 0), 1e-9));
    sewing.Add(BRepBuilderAPI_MakeFace(domePatch(0, 1, tau), 1e-9));
    sewing.Perform();
    const Scene sc = sceneOf(sewing.SewedShape(), "dome_" + std::to_string(tau));
    const LightContours lc = modelContours(sc.model, light);
    const RayCaster caster(sc.model);
    ExactShadowOracle oracle(caster, light);
    const double diag = sc.model.box.diagonal();
    int pieces = 0;
    for (const Contour& c : lc.contours) {
      if (c.kind != ContourKind::SharedEdge) continue;
      ++pieces;
      EXPECT_LT(c.length, 1e-3 * diag);
      const CastResult cast = castContour(c.xyz, light, castLength(sc.model.box));
      ASSERT_TRUE(cast.ok) << cast.message;
      const BSplineSurface& S = cast.surface;
      for (double ft : {0.25, 0.5, 0.75})
        for (double rel : {0.1, 0.01}) {
          const double t = S.u0() + ft * (S.u1() - S.u0());
          const SurfaceDerivs D = S.derivs(t, 0.02 * diag / glm::length(S.eval(t, 1) - S.eval(t, 0)));
          const glm::dvec3 N = glm::normalize(glm::cross(D.Su, D.Sv));
          oracle.shadowed(D.S - rel * c.length * N);
          const int in = oracle.hits();
          oracle.shadowed(D.S + rel * c.length * N);
          EXPECT_EQ(in - oracle.hits(), 2) << "at t " << ft << ", offset " << rel << " of the piece: " << in << " sheets inside, "
                                           << oracle.hits() << " outside (against_face_normal " << c.againstFaceNormal << ")";
        }
    }
    EXPECT_EQ(pieces, 1);
  }
}

TEST(ShadowVolume, MugSilhouettesAlongTheBooleanEdge) {
  const samples::Mug mug = samples::makeMug();
  const Scene sc = sceneOf(mug.solid, "mug");
  // Faces from the handle, by their index in TopExp order (which the STEP round trip keeps).
  std::vector<bool> handle(sc.model.faces.size(), false);
  int index = 0, found = 0;
  for (TopExp_Explorer ex(mug.solid, TopAbs_FACE); ex.More(); ex.Next(), ++index)
    for (const TopoDS_Face& f : mug.handleFaces)
      if (ex.Current().IsSame(f)) {
        for (size_t k = 0; k < sc.model.faces.size(); ++k)
          if (sc.model.faces[k].sourceIndex == index) handle[k] = true, ++found;
      }
  ASSERT_EQ(found, static_cast<int>(mug.handleFaces.size()));
  for (const Light& light : {Light::directional(glm::dvec3(0.7, 0.35, -0.62)), Light::point(glm::dvec3(9, 6, 7))}) {
    const LightContours lc = modelContours(sc.model, light);
    int alongIntersection = 0;
    for (const Contour& c : lc.contours)
      if (c.kind == ContourKind::SharedEdge && handle[c.sourceFace] != handle[c.otherFace]) ++alongIntersection;
    EXPECT_GT(alongIntersection, 0) << "no shared-edge silhouette on the handle/cup intersection";
    expectClosedLoops(lc);
    expectOriented(sc, lc, light);
  }
}

/// Largest |·| distance of a point from the box's boundary (0 on a face).
double distanceToBoxSurface(const Box& b, const glm::dvec3& p) {
  double d = INFINITY;
  for (int i = 0; i < 3; ++i) d = std::min({d, std::abs(p[i] - b.lo[i]), std::abs(p[i] - b.hi[i])});
  return d;
}

TEST(ShadowVolume, ClipBoxEndsRulingsExactlyOnTheBox) {
  const Scene sc = sceneOf(samples::makeTorus(), "torus_clip");
  Box clip;
  clip.lo = sc.model.box.lo - glm::dvec3(1.0, 2.0, 0.5);
  clip.hi = sc.model.box.hi + glm::dvec3(0.5, 1.0, 2.0);
  const double diag = clip.diagonal();
  // Directional, a point light outside the box, and one inside it above the torus (rulings in
  // every direction: their axis components change sign along the contours).
  for (const Light& light : {Light::directional(glm::dvec3(-1, -0.3, -0.5)), Light::point(glm::dvec3(6.9, 2.1, 5.0)),
                             Light::point(glm::dvec3(0.2, -0.1, 3.6))}) {
    const LightContours lc = modelContours(sc.model, light);
    ASSERT_FALSE(lc.contours.empty());
    int pieces = 0;
    for (const Contour& c : lc.contours) {
      const std::vector<CastResult> cast = castContourClipped(c.xyz, light, clip);
      double covered = 0;
      for (const CastResult& r : cast) {
        ASSERT_TRUE(r.ok) << r.message;
        ++pieces;
        const BSplineSurface& S = r.surface;
        covered += S.u1() - S.u0();
        for (int k = 0; k <= 16; ++k) {
          const double u = S.u0() + (S.u1() - S.u0()) * k / 16;
          const glm::dvec3 nearEnd = S.eval(u, 0.0), farEnd = S.eval(u, 1.0);
          EXPECT_LE(glm::length(nearEnd - c.xyz.eval(u)), 1e-12 * diag);
          // The far end is on the box, the segment inside it (convex), so it is where the
          // ruling leaves the box; and the ruling runs away from the light.
          EXPECT_TRUE(clip.contains(farEnd, 1e-12 * diag));
          EXPECT_LE(distanceToBoxSurface(clip, farEnd), 1e-12 * diag) << "u " << u;
          const glm::dvec3 d = lightDirectionAt(light, nearEnd), r2 = farEnd - nearEnd;
          EXPECT_GT(glm::dot(d, r2), 0);
          EXPECT_LE(glm::length(glm::cross(glm::normalize(d), glm::normalize(r2))), 1e-9);
        }
      }
      EXPECT_NEAR(covered, c.xyz.lastParam() - c.xyz.firstParam(), 1e-12 * (c.xyz.lastParam() - c.xyz.firstParam()));
    }
    EXPECT_GT(pieces, static_cast<int>(lc.contours.size()));  // some rulings leave through two faces
  }
}

TEST(ShadowVolume, OrientationAgreesWithFiniteDifferences) {
  // Eq. 10 analytic vs the finite-difference form of section 4.2 on the torus's silhouettes.
  const Scene sc = sceneOf(samples::makeTorus(), "torus_fd");
  const Light light = Light::directional(glm::dvec3(-1, -0.3, -0.5));
  const LightContours lc = modelContours(sc.model, light);
  const BSplineSurface& s = sc.model.faces[0].surface;
  // The finite-difference form is second-order only where S is C2 across its stencil: probes
  // within kFdKnotMargin (parameter units) of a knot line or of the seam (the NURBS torus is
  // C1 there) are skipped; the stencil reaches about 2e-4 from the probe. One probe of the 25
  // fell 4e-6 from the seam v = 0 once the silhouettes' parameterisation changed.
  constexpr double kFdKnotMargin = 1e-3;
  auto nearKnot = [&](double x, const std::vector<double>& K) {
    for (double k : K)
      if (std::abs(x - k) < kFdKnotMargin) return true;
    return false;
  };
  int compared = 0, skipped = 0;
  for (const Contour& c : lc.contours) {
    ASSERT_TRUE(c.uv.has_value());
    for (double f : kProbeParams) {
      const glm::dvec2 uv = c.uv->eval(c.uv->firstParam() + f * (c.uv->lastParam() - c.uv->firstParam()));
      const glm::dvec2 w = wrapIntoDomain(s, closedInU(s), closedInV(s), uv);
      if (nearKnot(w.x, s.knotsU) || nearKnot(w.y, s.knotsV)) {
        ++skipped;
        continue;
      }
      const double a = normalCurvatureAlongLight(s, light, w.x, w.y);
      const double fd = normalCurvatureAlongLightFD(s, light, w.x, w.y, 1e-4);
      EXPECT_NEAR(a, fd, 1e-5 * (1 + std::abs(a)));
      ++compared;
    }
  }
  EXPECT_EQ(compared + skipped, 5 * static_cast<int>(std::size(kProbeParams)));
  EXPECT_LE(skipped, 2);
}

}  // namespace
}  // namespace sv::test

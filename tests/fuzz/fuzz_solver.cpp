/// \file fuzz_solver.cpp
/// libFuzzer target on the solver's input: bytes → one B-spline face (degrees, knots, control
/// net, weights), its trimming loops and a light, then sv::faceSilhouettes or sv::modelContours
/// under a small work bound. Invalid input must be rejected by sv's validation (the face is
/// reported, never solved); valid input must give finite, valid curves. Crashes, hangs and
/// sanitizer reports are the findings. Build with -DSV_FUZZ=ON (clang); see tests/fuzz/README.md.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz_input.h"
#include "shadowvol/contours.h"
#include "shadowvol/silhouette.h"
#include "shadowvol/validation.h"

namespace {

using sv::fuzz::FuzzInput;

/// Work bound and time budget per face (the solver's own limits, as the CLI sets them): small,
/// so that one input runs in well under a second; what ignores them is a hang (-timeout).
constexpr long kFuzzMaxPatches = 500;
constexpr double kFuzzFaceBudgetMs = 2000;
/// Largest degree and extra poles per direction the decoder makes.
constexpr int kMaxDegree = 6, kMaxExtraPoles = 3;

void check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_solver: invariant broken: %s\n", what);
  std::abort();
}

/// A knot vector: clamped ends, interior knots from non-negative increments (0 repeats a knot,
/// so multiplicities above the degree, which validation must reject, do occur); raw: any bits.
std::vector<double> decodeKnots(FuzzInput& in, int p, int n, bool raw) {
  std::vector<double> K;
  if (raw) {
    for (int i = 0; i < n + p + 1; ++i) K.push_back(in.raw());
    return K;
  }
  const double a = 4 * in.unit();
  double x = a;
  K.assign(p + 1, a);
  for (int i = 0; i < n - p - 1; ++i) {
    x += in.byte() / 64.0;
    K.push_back(x);
  }
  x += 0.01 + in.byte() / 64.0;
  K.insert(K.end(), p + 1, x);
  return K;
}

/// Segment of the iso-line of S between two uv points on one iso-line, as an edge's 3D curve.
sv::Curve3 isoSegment(const sv::BSplineSurface& s, glm::dvec2 a, glm::dvec2 b) {
  if (a.y == b.y) {
    const sv::Curve3 c = sv::isoCurveAtV(s, a.y);
    return sv::restrictCurve(c, std::min(a.x, b.x), std::max(a.x, b.x));
  }
  const sv::Curve3 c = sv::isoCurveAtU(s, a.x);
  return sv::restrictCurve(c, std::min(a.y, b.y), std::max(a.y, b.y));
}

/// A loop of four free edges around the uv rectangle [lo, hi] (counter-clockwise for the
/// outer loop, clockwise for a hole).
void addRectLoop(sv::Model& m, int face, glm::dvec2 lo, glm::dvec2 hi, bool outer) {
  const glm::dvec2 c[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  sv::Loop loop;
  loop.outer = outer;
  for (int k = 0; k < 4; ++k) {
    glm::dvec2 a = c[k], b = c[(k + 1) % 4];
    if (!outer) std::swap(a, b);
    // Each edge runs along increasing u or v; the co-edge is reversed when the loop runs against it.
    const bool reversed = a.x > b.x || a.y > b.y;
    const glm::dvec2 from = reversed ? b : a, to = reversed ? a : b;
    const double t0 = from.y == to.y ? from.x : from.y, t1 = from.y == to.y ? to.x : to.y;
    sv::Edge e;
    e.kind = sv::EdgeKind::Free;
    e.t0 = t0;
    e.t1 = t1;
    if (t1 > t0) e.curve = isoSegment(m.faces[face].surface, from, to);
    else e.kind = sv::EdgeKind::Degenerate;
    sv::CoEdge ce;
    ce.edge = static_cast<int>(m.edges.size());
    ce.face = face;
    ce.reversed = reversed;
    if (t1 > t0) ce.pcurve = sv::Curve2::fromPoles(1, {t0, t0, t1, t1}, {from, to});
    e.coedges.push_back(static_cast<int>(m.coedges.size()));
    loop.coedges.push_back(static_cast<int>(m.coedges.size()));
    m.edges.push_back(std::move(e));
    m.coedges.push_back(std::move(ce));
  }
  m.faces[face].loops.push_back(std::move(loop));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzInput in(data, size);
  // Flags: what is raw (any bit pattern) and what is solved.
  const uint8_t flags = in.byte();
  const bool rational = flags & 1, pointLight = flags & 2, rawPoles = flags & 4, rawKnots = flags & 8,
             rawLight = flags & 16, wholeModel = flags & 32, hole = flags & 64, reversed = flags & 128;

  // Degrees and pole counts.
  const int pu = in.range(1, kMaxDegree), pv = in.range(1, kMaxDegree);
  const int nu = pu + 1 + in.range(0, kMaxExtraPoles), nv = pv + 1 + in.range(0, kMaxExtraPoles);
  std::vector<double> U = decodeKnots(in, pu, nu, rawKnots), V = decodeKnots(in, pv, nv, rawKnots);

  // Control net: a perturbed grid at some scale and offset (tiny/huge parts far from the
  // origin, nearly collinear rows when the perturbation is small), or raw doubles.
  const double scale = std::pow(10.0, in.range(-6, 6)), offset = std::pow(10.0, in.range(0, 9)) * in.unit();
  const double bump = in.unit(), flat = in.byte() / 255.0;
  std::vector<glm::dvec3> P;
  std::vector<double> W;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      if (rawPoles && in.flag()) {
        P.emplace_back(in.raw(), in.raw(), in.raw());
      } else {
        P.push_back(offset + scale * glm::dvec3(i + flat * in.unit(), j + flat * in.unit(), bump * in.unit()));
      }
      if (rational) W.push_back(rawPoles && in.flag() ? in.raw() : std::exp2(10 * in.unit()));
    }
  sv::Model m;
  sv::Face f;
  f.surface = sv::BSplineSurface::fromPoles(pu, pv, U, V, nu, nv, P, W);
  f.reversed = reversed;
  m.faces.push_back(std::move(f));
  m.box = m.faces[0].surface.poleBox();
  const sv::BSplineSurface& s = m.faces[0].surface;
  const bool surfaceOk = sv::surfaceProblem(s).empty();

  // Trims (only on a valid surface: the edges' curves are the surface's iso-lines).
  if (surfaceOk) {
    addRectLoop(m, 0, {s.u0(), s.v0()}, {s.u1(), s.v1()}, true);
    if (hole) {
      const double a = 0.1 + 0.35 * (in.unit() + 1) / 2, b = 0.55 + 0.35 * (in.unit() + 1) / 2;
      const double du = s.u1() - s.u0(), dv = s.v1() - s.v0();
      addRectLoop(m, 0, {s.u0() + a * du, s.v0() + a * dv}, {s.u0() + b * du, s.v0() + b * dv}, false);
    }
  }

  // Light: a direction (possibly zero, grazing) or a point near the part (possibly on it).
  glm::dvec3 l;
  if (rawLight) l = {in.raw(), in.raw(), in.raw()};
  else if (pointLight) l = m.box.center() + 2 * scale * glm::dvec3(in.unit(), in.unit(), in.unit()) * double(nu + nv);
  else l = {in.unit(), in.unit(), in.unit()};
  const sv::Light light = pointLight ? sv::Light::point(l) : sv::Light::directional(l);
  const bool inputOk = surfaceOk && sv::lightProblem(light).empty() && sv::modelProblems(m).empty();

  const double tols[4] = {1e-3, 1e-4, 1e-5, 1e-7};
  sv::SilhouetteOptions opt;
  opt.tol = tols[in.range(0, 3)];
  opt.diagonal = m.box.diagonal();
  opt.maxPatches = kFuzzMaxPatches;
  opt.timeBudgetMs = kFuzzFaceBudgetMs;

  // Solve; the outcome must say why it stopped, and valid input must give valid curves.
  if (wholeModel) {
    sv::ContourOptions co;
    co.interior.face = opt;
    co.interior.threads = 1;
    const sv::LightContours r = sv::modelContours(m, light, co);
    check(r.interior.faces.size() == 1, "one result per face");
    if (!inputOk) check(!r.interior.faces[0].finished || !r.problems.empty(), "invalid input is reported");
    for (const sv::Contour& c : r.contours) check(c.xyz.isValid(), "contour curves are valid");
  } else {
    const sv::FaceSilhouettes r = sv::faceSilhouettes(m.faces[0], &m, light, opt);
    if (!inputOk) check(!r.finished && !r.message.empty(), "invalid input is reported");
    if (!r.finished) check(!r.message.empty(), "an unfinished face says why");
    for (const sv::SilhouetteCurve& c : r.curves) check(c.xyz.isValid() && c.uv.isValid(), "silhouette curves are valid");
  }
  return 0;
}

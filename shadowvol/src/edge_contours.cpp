#include "shadowvol/edge_contours.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "shadowvol/bezier_extraction.h"
#include "shadowvol/knots.h"
#include "shadowvol/local_frame.h"
#include "shadowvol/silhouette.h"
#include "shadowvol/tolerances.h"

namespace sv {

using namespace tol::edges;  // tolerances.h

namespace {

/// Samples along an edge on which a face's field vanishes identically, and bisection steps, for
/// where the side of the edge facing the light changes (oneSidedChanges).
constexpr int kOneSidedSamples = 64;
constexpr int kOneSidedBisections = 100;
/// Composed pieces above this degree are refused (a work bound; real faces stay far below).
constexpr int kMaxComposedDegree = 600;

using Poly = std::vector<double>;  // Bernstein coefficients on [0, 1]

Poly mul(const Poly& a, const Poly& b) { return bernsteinProduct(a, b); }

Poly absPoly(const Poly& x) {
  Poly r(x.size());
  for (size_t k = 0; k < x.size(); ++k) r[k] = std::abs(x[k]);
  return r;
}

/// A polynomial in Bernstein form with a bound on the absolute error of each coefficient
/// (running error analysis: the products of Bernstein forms have positive weights, so products
/// of coefficientwise absolute values bound the coefficients of products).
struct EPoly {
  Poly v, e;
};

EPoly emul(const EPoly& P, const EPoly& Q) {
  const Poly aP = absPoly(P.v), aQ = absPoly(Q.v);
  EPoly r{mul(P.v, Q.v), mul(aP, Q.e)};
  const Poly pe = mul(P.e, aQ), ee = mul(P.e, Q.e), mag = mul(aP, aQ);
  const double g = tol::gamma(static_cast<int>(P.v.size() + Q.v.size()) + 4);
  for (size_t k = 0; k < r.e.size(); ++k) r.e[k] += pe[k] + ee[k] + g * mag[k];
  return r;
}

/// acc += s·x, where s carries the absolute error es.
void eaxpy(EPoly& acc, double s, double es, const EPoly& x) {
  if (acc.v.empty()) acc = {Poly(x.v.size(), 0.0), Poly(x.v.size(), 0.0)};
  for (size_t k = 0; k < x.v.size(); ++k) {
    acc.v[k] += s * x.v[k];
    acc.e[k] += std::abs(s) * x.e[k] + es * std::abs(x.v[k]) + tol::gamma(2) * (std::abs(acc.v[k]) + std::abs(s * x.v[k]));
  }
}

std::vector<EPoly> powers(const EPoly& x, int n) {
  std::vector<EPoly> p{EPoly{Poly{1.0}, Poly{0.0}}};
  for (int k = 1; k <= n; ++k) p.push_back(emul(p.back(), x));
  return p;
}

/// De Casteljau restriction of Bernstein coefficients on [0, 1] to [s0, s1].
Poly restrictPoly(Poly c, double s0, double s1) {
  const size_t n = c.size();
  auto leftPart = [&](Poly& p, double s) {  // p ← coefficients on [0, s]
    Poly t = p, L(n);
    L[0] = t[0];
    for (size_t r = 1; r < n; ++r) {
      for (size_t i = 0; i + r < n; ++i) t[i] = (1 - s) * t[i] + s * t[i + 1];
      L[r] = t[0];
    }
    p = L;
  };
  auto rightPart = [&](Poly& p, double s) {  // p ← coefficients on [s, 1]
    Poly t = p, R(n);
    R[n - 1] = t[n - 1];
    for (size_t r = 1; r < n; ++r) {
      for (size_t i = 0; i + r < n; ++i) t[i] = (1 - s) * t[i] + s * t[i + 1];
      R[n - 1 - r] = t[n - 1 - r];
    }
    p = R;
  };
  if (s1 < 1) leftPart(c, s1);
  if (s0 > 0) rightPart(c, s0 / s1);
  return c;
}

double evalPoly(const Poly& c, double s) {
  Poly t = c;
  for (size_t r = 1; r < t.size(); ++r)
    for (size_t i = 0; i + r < t.size(); ++i) t[i] = (1 - s) * t[i] + s * t[i + 1];
  return t[0];
}

/// Index of the span of `breaks` holding x (clamped to the first and last span).
int spanOf(const std::vector<double>& breaks, double x) {
  const int n = static_cast<int>(breaks.size()) - 1;
  const int k = static_cast<int>(std::upper_bound(breaks.begin(), breaks.end(), x) - breaks.begin()) - 1;
  return std::clamp(k, 0, n - 1);
}

}  // namespace

FaceField faceField(const BSplineSurface& s, const Light& light, double diag) {
  FaceField f;
  const LocalFrame frame = localFrame(s, light, diag);
  const PatchGrid<glm::dvec4> grid = bezierPatches(frame.surface);
  f.F.ubreaks = f.bound.ubreaks = grid.ubreaks;
  f.F.vbreaks = f.bound.vbreaks = grid.vbreaks;
  bool allPos = true, allNeg = true;
  for (const auto& Sw : grid.patches) {
    f.F.patches.push_back(silhouetteField(Sw, frame.light));
    f.bound.patches.push_back(silhouetteFieldBound(Sw, frame.light, frame.inputAbs));
    const auto& F = f.F.patches.back();
    const auto& B = f.bound.patches.back();
    for (size_t k = 0; k < F.c.size(); ++k) {
      allPos = allPos && F.c[k] > B.c[k];
      allNeg = allNeg && F.c[k] < -B.c[k];
    }
  }
  f.certainSign = allPos ? 1 : allNeg ? -1 : 0;
  f.closedU = closedInU(s);
  f.closedV = closedInV(s);
  f.u0 = s.u0();
  f.u1 = s.u1();
  f.v0 = s.v0();
  f.v1 = s.v1();
  return f;
}

int CoEdgeField::signAt(double t) const {
  if (certainSign != 0) return certainSign;
  if (pieces.empty()) return 0;
  size_t k = 0;
  while (k + 1 < pieces.size() && t > pieces[k].b) ++k;
  const Bernstein1& p = pieces[k];
  const double s = std::clamp((t - p.a) / (p.b - p.a), 0.0, 1.0);
  const double v = p.evalLocal(s);
  const double e = *std::max_element(p.err.begin(), p.err.end());
  return v > e ? 1 : v < -e ? -1 : 0;
}

namespace {
/// The sign of the face's field on every patch under the pcurve's control polygon (which
/// contains the pcurve, weights > 0) when it is certain there, else 0: the co-edge is then
/// decided without composing. `decideBySign` false always gives 0 (measuring the skip).
int certainSignUnderPcurve(const FaceField& field, const Model& model, const CoEdge& ce, const Curve2& pc,
                           bool decideBySign) {
  int certainSign = 0;
  glm::dvec2 lo(INFINITY), hi(-INFINITY);
  for (int i = 0; i < pc.poleCount(); ++i) {
    const glm::dvec2 q = wrapIntoDomain(model.faces[ce.face].surface, field.closedU, field.closedV, pc.pole(i));
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  if (!decideBySign) {
    // compose whatever the signs say (measuring the skip)
  } else if (field.certainSign != 0) {
    certainSign = field.certainSign;
  } else if (!(field.closedU || field.closedV)) {
    const int a0 = spanOf(field.F.ubreaks, lo.x), a1 = spanOf(field.F.ubreaks, hi.x);
    const int b0 = spanOf(field.F.vbreaks, lo.y), b1 = spanOf(field.F.vbreaks, hi.y);
    bool pos = true, neg = true;
    for (int a = a0; a <= a1; ++a)
      for (int b = b0; b <= b1; ++b) {
        const auto& F = field.F.at(a, b);
        const auto& B = field.bound.at(a, b);
        for (size_t k = 0; k < F.c.size(); ++k) {
          pos = pos && F.c[k] > B.c[k];
          neg = neg && F.c[k] < -B.c[k];
        }
      }
    certainSign = pos ? 1 : neg ? -1 : 0;
  }
  return certainSign;
}

/// G(t) = W^(da+db)·F(u(t), v(t)) in Bernstein form over one stretch [s0, s1] of a pcurve
/// segment lying in the patch (pa, pb), x, y, w its homogeneous coordinates restricted there
/// (Eq. 5's factor), with a running bound on every coefficient's rounding.
EPoly composeOnPatch(const FaceField& field, const Poly& x, const Poly& y, const Poly& w, int pa, int pb) {
  const int q = static_cast<int>(x.size()) - 1;
  const BezierPatch<double>& F = field.F.at(pa, pb);
  const BezierPatch<double>& E = field.bound.at(pa, pb);
  const int da = F.du, db = F.dv;
  if ((da + db) * q > kMaxComposedDegree) throw std::runtime_error("composed edge field degree too high");
  // A = (u − u0)/(u1 − u0)·W etc.: the patch's local parameters times W (Eq. 5 factor).
  const double iu = 1.0 / (F.u1 - F.u0), iv = 1.0 / (F.v1 - F.v0);
  EPoly A, B, C, D;
  for (EPoly* P : {&A, &B, &C, &D}) *P = {Poly(q + 1), Poly(q + 1)};
  const double g4 = tol::gamma(4);
  for (int i = 0; i <= q; ++i) {
    A.v[i] = (x[i] - F.u0 * w[i]) * iu;
    B.v[i] = (F.u1 * w[i] - x[i]) * iu;
    C.v[i] = (y[i] - F.v0 * w[i]) * iv;
    D.v[i] = (F.v1 * w[i] - y[i]) * iv;
    A.e[i] = g4 * (std::abs(x[i]) + std::abs(F.u0 * w[i])) * iu;
    B.e[i] = g4 * (std::abs(x[i]) + std::abs(F.u1 * w[i])) * iu;
    C.e[i] = g4 * (std::abs(y[i]) + std::abs(F.v0 * w[i])) * iv;
    D.e[i] = g4 * (std::abs(y[i]) + std::abs(F.v1 * w[i])) * iv;
  }
  // G = Σ c_ij C(da,i) C(db,j) A^i B^(da−i) C^j D^(db−j) = W^(da+db)·F(u(t), v(t)), with
  // the field's own coefficient bounds E_ij carried as errors of c_ij.
  const auto Ap = powers(A, da), Bp = powers(B, da), Cp = powers(C, db), Dp = powers(D, db);
  std::vector<EPoly> CD(db + 1);
  for (int j = 0; j <= db; ++j) CD[j] = emul(Cp[j], Dp[db - j]);
  EPoly G;
  for (int i = 0; i <= da; ++i) {
    EPoly R;
    for (int j = 0; j <= db; ++j) {
      const double cij = F.at(i, j) * binomial(db, j);
      eaxpy(R, cij, E.at(i, j) * binomial(db, j) + tol::gamma(1) * std::abs(cij), CD[j]);
    }
    eaxpy(G, binomial(da, i), 0.0, emul(emul(Ap[i], Bp[da - i]), R));
  }
  return G;
}

/// Composes one Bézier segment of the pcurve with the face's field: cut where it crosses the
/// surface's interior knot lines, one Bernstein piece per stretch, its sign changes appended to
/// out.roots; `allZero` stays true while every coefficient is within its bound of zero.
void composeSegment(const FaceField& field, const BSplineSurface& surf, const Curve2& seg, double paramTolRel,
                    CoEdgeField& out, bool& allZero) {
  const double periodU = field.u1 - field.u0, periodV = field.v1 - field.v0;
  const int q = seg.degree;
  const double ta = seg.firstParam(), tb = seg.lastParam();
  Poly X(q + 1), Y(q + 1), W(q + 1);
  for (int i = 0; i <= q; ++i) {
    X[i] = seg.poles[i].x;
    Y[i] = seg.poles[i].y;
    W[i] = seg.poles[i].z;
  }
  // A segment of a pcurve on a periodic surface may lie a period off the domain.
  const glm::dvec2 mid = seg.eval(0.5 * (ta + tb));
  const glm::dvec2 wrapped = wrapIntoDomain(surf, field.closedU, field.closedV, mid);
  if (wrapped != mid) {
    const double su = std::round((wrapped.x - mid.x) / periodU) * periodU;
    const double sv = std::round((wrapped.y - mid.y) / periodV) * periodV;
    for (int i = 0; i <= q; ++i) {
      X[i] += su * W[i];
      Y[i] += sv * W[i];
    }
  }
  // Where the segment crosses interior knot lines of the surface: sign changes of
  // X − k·W (or Y − k·W).
  std::vector<double> cuts{0.0, 1.0};
  auto crossings = [&](const std::vector<double>& breaks, const Poly& Z) {
    for (size_t k = 1; k + 1 < breaks.size(); ++k) {
      Bernstein1 f;
      f.c.resize(q + 1);
      f.err.resize(q + 1);
      for (int i = 0; i <= q; ++i) {
        f.c[i] = Z[i] - breaks[k] * W[i];
        f.err[i] = tol::gamma(4) * (std::abs(Z[i]) + std::abs(breaks[k] * W[i]));
      }
      for (double s : signChangeRoots(f, kRootParamTolRel)) cuts.push_back(s);
    }
  };
  crossings(field.F.ubreaks, X);
  crossings(field.F.vbreaks, Y);
  std::sort(cuts.begin(), cuts.end());
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double s0 = cuts[k], s1 = cuts[k + 1];
    if (s1 - s0 <= 0) continue;
    const double sm = 0.5 * (s0 + s1);
    const double um = evalPoly(X, sm) / evalPoly(W, sm), vm = evalPoly(Y, sm) / evalPoly(W, sm);
    const int pa = spanOf(field.F.ubreaks, um), pb = spanOf(field.F.vbreaks, vm);
    const EPoly G = composeOnPatch(field, restrictPoly(X, s0, s1), restrictPoly(Y, s0, s1), restrictPoly(W, s0, s1),
                                   pa, pb);
    Bernstein1 piece;
    piece.a = ta + (tb - ta) * s0;
    piece.b = ta + (tb - ta) * s1;
    piece.c = G.v;
    piece.err = G.e;
    for (size_t k2 = 0; k2 < G.v.size(); ++k2) allZero = allZero && std::abs(G.v[k2]) <= piece.err[k2];
    for (double r : signChangeRoots(piece, paramTolRel)) out.roots.push_back(r);
    out.pieces.push_back(std::move(piece));
  }
}

/// A sign change exactly at a piece boundary shows in neither piece's roots: compares the signs
/// on both sides of every boundary and adds the boundary as a root (span: the edge's).
void addBoundaryRoots(CoEdgeField& out, double span) {
  for (size_t k = 0; k + 1 < out.pieces.size(); ++k) {
    const Bernstein1& L = out.pieces[k];
    const Bernstein1& R = out.pieces[k + 1];
    const double eL = *std::max_element(L.err.begin(), L.err.end());
    const double eR = *std::max_element(R.err.begin(), R.err.end());
    // The last sign of L away from its end vs. the first of R: decided by the end coefficients'
    // neighbours when the end value itself is within rounding.
    auto endSign = [](const Bernstein1& P, double e, bool atEnd) {
      const int n = P.degree();
      for (int m = 0; m <= n; ++m) {
        const double v = atEnd ? P.c[n - m] : P.c[m];
        if (std::abs(v) > e) return v > 0 ? 1 : -1;
      }
      return 0;
    };
    const int sl = endSign(L, eL, true), sr = endSign(R, eR, false);
    if (sl != 0 && sr != 0 && sl != sr && std::abs(L.c.back()) <= eL + eR) {
      const bool known = std::any_of(out.roots.begin(), out.roots.end(),
                                     [&](double r) { return std::abs(r - L.b) <= kSameRootRel * span; });
      if (!known) out.roots.push_back(L.b);
    }
  }
}
}  // namespace

CoEdgeField coedgeField(const FaceField& field, const Model& model, int coedge, double paramTolRel,
                        bool decideBySign) {
  CoEdgeField out;
  out.coedge = coedge;
  const CoEdge& ce = model.coedges[coedge];
  const Edge& ed = model.edges[ce.edge];
  const Curve2 pc = restrictCurve(ce.pcurve, ed.t0, ed.t1);
  out.certainSign = certainSignUnderPcurve(field, model, ce, pc, decideBySign);
  if (out.certainSign != 0) return out;

  // Compose per Bézier segment of the pcurve and per surface patch it crosses.
  const BSplineSurface& surf = model.faces[ce.face].surface;
  bool allZero = true;
  for (const Curve2& seg : bezierSegments(pc)) composeSegment(field, surf, seg, paramTolRel, out, allZero);
  std::sort(out.roots.begin(), out.roots.end());
  out.identicallyZero = allZero;
  addBoundaryRoots(out, ed.t1 - ed.t0);
  std::sort(out.roots.begin(), out.roots.end());
  return out;
}

glm::dvec2 inwardDirectionUV(const Model& model, int coedge, double t, const TrimRegion& trim) {
  const CoEdge& ce = model.coedges[coedge];
  const Face& face = model.faces[ce.face];
  const BSplineSurface& s = face.surface;
  const auto d = ce.pcurve.derivs(t, 1);
  glm::dvec2 tan = d[1];
  const double lt = glm::length(tan);
  if (lt == 0) return {0, 0};
  tan /= lt;
  const glm::dvec2 left(-tan.y, tan.x);
  const double ext = std::max(s.u1() - s.u0(), s.v1() - s.v0());
  const double delta = kInwardOffsetRel * ext;
  const bool cu = closedInU(s), cv = closedInV(s);
  auto inFace = [&](glm::dvec2 q) {
    if (!cu && (q.x < s.u0() || q.x > s.u1())) return false;
    if (!cv && (q.y < s.v0() || q.y > s.v1())) return false;
    return trim.inside(q);
  };
  const bool l = inFace(d[0] + delta * left), r = inFace(d[0] - delta * left);
  if (l != r) return l ? left : -left;
  // Ambiguous (a point where the face is thinner than the offset, or a vertex): the loop
  // convention, material to the left of the traversal for a face of forward orientation.
  const bool leftIsInside = !ce.reversed;
  return leftIsInside ? left : -left;
}

glm::dvec3 inwardDirection(const Model& model, int coedge, double t, const TrimRegion& trim) {
  const CoEdge& ce = model.coedges[coedge];
  const BSplineSurface& s = model.faces[ce.face].surface;
  const glm::dvec2 uv = ce.pcurve.eval(t);
  const glm::dvec2 duv = inwardDirectionUV(model, coedge, t, trim);
  const glm::dvec2 tuv = ce.pcurve.derivs(t, 1)[1];
  const SurfaceDerivs D = s.derivs(uv.x, uv.y);
  glm::dvec3 in = D.Su * duv.x + D.Sv * duv.y;
  const glm::dvec3 T = D.Su * tuv.x + D.Sv * tuv.y;
  const double lT = glm::length(T);
  if (lT > 0) in -= glm::dot(in, T / lT) * (T / lT);
  const double l = glm::length(in);
  return l > 0 ? in / l : in;
}

int facingAt(const Model& model, const FaceField& field, const CoEdgeField& cf, double t, const Light& light,
             const TrimRegion& trim) {
  const CoEdge& ce = model.coedges[cf.coedge];
  const Face& face = model.faces[ce.face];
  const int outward = face.reversed ? -1 : 1;
  int s = cf.signAt(t);
  if (s == 0) {
    // F vanishes on the edge here: the side of the face next to it decides (Eq. 2 just inside).
    const glm::dvec2 uv = ce.pcurve.eval(t);
    const glm::dvec2 in = inwardDirectionUV(model, cf.coedge, t, trim);
    const double ext = std::max(field.u1 - field.u0, field.v1 - field.v0);
    const glm::dvec2 inside = uv + kInwardOffsetRel * ext * in;
    const double f = unitSilhouetteField(face.surface, light, inside.x, inside.y);
    s = f > kOneSidedZero ? 1 : f < -kOneSidedZero ? -1 : 0;
  }
  return s * outward;
}

/// Where the one-sided facing (facingAt) of a co-edge whose field vanishes identically changes
/// along [t0, t1]: F ≡ 0 on the edge (a ring of the surface that is edge-on all along, such as a
/// handle's far end under a vertical light), so which side of the edge turns to the light is
/// decided just inside the face, and that changes where an interior silhouette of the face
/// meets the edge. Sampled kOneSidedSamples times, each change bisected to kRootParamTolRel.
std::vector<double> oneSidedChanges(const Model& model, const FaceField& field, const CoEdgeField& cf, double t0, double t1,
                                    const Light& light, const TrimRegion& trim) {
  std::vector<double> out;
  auto side = [&](double t) { return facingAt(model, field, cf, t, light, trim); };
  double a = t0;
  int sa = side(a);
  for (int k = 1; k <= kOneSidedSamples; ++k) {
    const double b = t0 + (t1 - t0) * k / kOneSidedSamples;
    const int sb = side(b);
    if (sb != sa) {
      double lo = a, hi = b;
      for (int it = 0; it < kOneSidedBisections && hi - lo > kRootParamTolRel * (t1 - t0); ++it) {
        const double m = 0.5 * (lo + hi);
        (side(m) == sa ? lo : hi) = m;
      }
      out.push_back(0.5 * (lo + hi));
    }
    a = b, sa = sb;
  }
  return out;
}

EdgeContours edgeContours(const Model& model, const std::vector<FaceField>& fields, const Light& light,
                          bool decideBySign, const CancelToken* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  EdgeContours out;
  std::map<int, std::unique_ptr<TrimRegion>> trims;
  auto trimOf = [&](int face) -> const TrimRegion& {
    auto& p = trims[face];
    if (!p) p = std::make_unique<TrimRegion>(model.faces[face], model);
    return *p;
  };
  for (int e = 0; e < static_cast<int>(model.edges.size()); ++e) {
    if (cancel != nullptr && cancel->cancelRequested()) {
      out.problems.push_back("edge contours: cancelled before edge " + std::to_string(e + 1));
      break;
    }
    const Edge& ed = model.edges[e];
    if (ed.kind == EdgeKind::Seam || ed.kind == EdgeKind::Degenerate) {
      ++out.stats.ignored;
      continue;
    }
    if (ed.kind == EdgeKind::NonManifold) {
      out.problems.push_back("edge " + std::to_string(e + 1) + ": non-manifold (" + std::to_string(ed.coedges.size()) +
                             " faces), not a contour candidate");
      continue;
    }
    if (!ed.curve) {
      out.problems.push_back("edge " + std::to_string(e + 1) + ": no 3D curve");
      continue;
    }
    const bool shared = ed.kind == EdgeKind::Shared;
    if (shared && ed.coedges.size() != 2) continue;
    shared ? ++out.stats.edgesShared : ++out.stats.edgesFree;
    std::vector<CoEdgeField> cfs;
    try {
      for (int c : ed.coedges) cfs.push_back(coedgeField(fields[model.coedges[c].face], model, c, kRootParamTolRel, decideBySign));
    } catch (const std::exception& ex) {
      out.problems.push_back("edge " + std::to_string(e + 1) + ": " + ex.what());
      continue;
    }
    for (const CoEdgeField& cf : cfs) {
      const int c = cf.coedge;
      {
        cf.certainSign != 0 ? ++out.stats.coedgesCertain : ++out.stats.coedgesComposed;
        if (cf.identicallyZero) out.zeroCoedges.push_back(c);
      }
    }
    // Both faces certain and facing the same way: g > 0 all along; nothing to do.
    if (shared) {
      const auto& A = cfs[0];
      const auto& B = cfs[1];
      const int oa = model.faces[model.coedges[A.coedge].face].reversed ? -1 : 1;
      const int ob = model.faces[model.coedges[B.coedge].face].reversed ? -1 : 1;
      if (A.certainSign != 0 && B.certainSign != 0 && A.certainSign * oa == B.certainSign * ob) {
        ++out.stats.edgesSkipped;
        continue;
      }
    }
    // Interval ends: the edge's ends and every sign change of either factor of g (Eq. 5).
    std::vector<double> ts{ed.t0, ed.t1};
    for (const auto& cf : cfs)
      for (double r : cf.roots) ts.push_back(r);
    if (shared)
      for (const auto& cf : cfs)
        if (cf.identicallyZero) {
          const int f = model.coedges[cf.coedge].face;
          for (double r : oneSidedChanges(model, fields[f], cf, ed.t0, ed.t1, light, trimOf(f))) ts.push_back(r);
        }
    std::sort(ts.begin(), ts.end());
    const double same = kSameRootRel * (ed.t1 - ed.t0);
    std::vector<double> ends{ts.front()};
    for (size_t k = 1; k < ts.size(); ++k)
      if (ts[k] - ends.back() > same) ends.push_back(ts[k]);
    ends.back() = ed.t1;
    ends.front() = ed.t0;
    for (size_t k = 0; k + 1 < ends.size(); ++k) {
      const double a = ends[k], b = ends[k + 1], m = 0.5 * (a + b);
      EdgeContourPiece piece;
      piece.edge = e;
      piece.ta = a;
      piece.tb = b;
      if (shared) {
        const int fa = facingAt(model, fields[model.coedges[cfs[0].coedge].face], cfs[0], m, light,
                                trimOf(model.coedges[cfs[0].coedge].face));
        const int fb = facingAt(model, fields[model.coedges[cfs[1].coedge].face], cfs[1], m, light,
                                trimOf(model.coedges[cfs[1].coedge].face));
        // g < 0: one face lit (−1), the other not (+1, or 0 = edge-on, which is not lit).
        const bool aLit = fa < 0, bLit = fb < 0;
        if (aLit == bLit) continue;
        piece.shared = true;
        piece.coedge = aLit ? cfs[0].coedge : cfs[1].coedge;
        piece.otherCoedge = aLit ? cfs[1].coedge : cfs[0].coedge;
      } else {
        piece.coedge = cfs[0].coedge;
      }
      // Merge with the previous piece when nothing changed across the boundary.
      if (!out.pieces.empty()) {
        EdgeContourPiece& prev = out.pieces.back();
        if (prev.edge == e && prev.tb == a && prev.coedge == piece.coedge && prev.shared && piece.shared) {
          prev.tb = b;
          continue;
        }
      }
      out.pieces.push_back(piece);
    }
  }
  out.stats.millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sv

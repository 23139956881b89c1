#include "shadowvol/validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shadowvol/knots.h"
#include "shadowvol/tolerances.h"

namespace sv {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Degree, knot vector and domain of one parameter direction.
std::string knotProblem(const std::vector<double>& K, int p, int n, const char* dir) {
  const std::string d = dir;
  if (p < 1 || p > tol::kMaxDegree) return "degree" + d + " " + std::to_string(p) + " outside [1, " + std::to_string(tol::kMaxDegree) + "]";
  if (n < p + 1) return std::to_string(n) + " poles" + d + " for degree " + std::to_string(p);
  if (static_cast<long>(K.size()) != static_cast<long>(n) + p + 1)
    return "knot vector" + d + " of " + std::to_string(K.size()) + " knots for " + std::to_string(n) + " poles of degree " + std::to_string(p);
  for (double x : K)
    if (!std::isfinite(x) || std::abs(x) > tol::kMaxCoordinate) return "knot" + d + " " + number(x) + " not finite or too large";
  if (!isClampedKnotVector(K, p, n)) return "knot vector" + d + " not clamped, decreasing or with a multiplicity above the degree";
  const double a = K[p], b = K[K.size() - p - 1];
  if (!(b - a > tol::kMinDomainWidth * std::max(1.0, std::max(std::abs(a), std::abs(b)))))
    return "parameter domain" + d + " [" + number(a) + ", " + number(b) + "] too narrow";
  return {};
}

/// Homogeneous poles: finite, within the coordinate limit, weights > 0 with a bounded ratio.
template <class HPoint, int Dim>
std::string poleProblem(const std::vector<HPoint>& poles) {
  double wmin = INFINITY, wmax = 0;
  for (const HPoint& P : poles) {
    const double w = P[Dim];
    if (!std::isfinite(w) || !(w > 0)) return "weight " + number(w) + " not finite and > 0";
    for (int k = 0; k < Dim; ++k) {
      const double x = P[k] / w;
      if (!std::isfinite(P[k]) || !std::isfinite(x) || std::abs(x) > tol::kMaxCoordinate)
        return "control point coordinate " + number(x) + " not finite or beyond " + number(tol::kMaxCoordinate);
    }
    wmin = std::min(wmin, w);
    wmax = std::max(wmax, w);
  }
  if (wmax > tol::kMaxWeightRatio * wmin) return "weights span " + number(wmin) + " .. " + number(wmax) + " (ratio above " + number(tol::kMaxWeightRatio) + ")";
  return {};
}

}  // namespace

std::string surfaceProblem(const BSplineSurface& s) {
  if (s.nu < 1 || s.nv < 1 || static_cast<long>(s.poles.size()) != static_cast<long>(s.nu) * s.nv)
    return std::to_string(s.poles.size()) + " poles for a " + std::to_string(s.nu) + " x " + std::to_string(s.nv) + " net";
  if (std::string e = knotProblem(s.knotsU, s.degreeU, s.nu, " in u"); !e.empty()) return e;
  if (std::string e = knotProblem(s.knotsV, s.degreeV, s.nv, " in v"); !e.empty()) return e;
  return poleProblem<glm::dvec4, 3>(s.poles);
}

template <int Dim>
std::string curveProblem(const BSplineCurve<Dim>& c) {
  if (c.poles.empty()) return "no poles";
  if (std::string e = knotProblem(c.knots, c.degree, c.poleCount(), ""); !e.empty()) return e;
  return poleProblem<typename BSplineCurve<Dim>::HPoint, Dim>(c.poles);
}
template std::string curveProblem<2>(const BSplineCurve<2>&);
template std::string curveProblem<3>(const BSplineCurve<3>&);

std::string lightProblem(const Light& light) {
  const glm::dvec3& v = light.v;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k]) || std::abs(v[k]) > tol::kMaxCoordinate)
      return std::string(light.kind == Light::Kind::Point ? "point light position" : "light direction") + " (" + number(v.x) + ", " +
             number(v.y) + ", " + number(v.z) + ") not finite or beyond " + number(tol::kMaxCoordinate);
  if (light.kind == Light::Kind::Directional && v == glm::dvec3(0.0)) return "light direction of zero length";
  return {};
}

std::string faceProblem(const Face& face, const Model& m) {
  if (std::string e = surfaceProblem(face.surface); !e.empty()) return e;
  const long nc = static_cast<long>(m.coedges.size());
  for (const Loop& L : face.loops)
    for (int c : L.coedges) {
      if (c < 0 || c >= nc) return "loop co-edge " + std::to_string(c) + " out of range";
      const CoEdge& ce = m.coedges[c];
      if (ce.face < 0 || ce.face >= static_cast<long>(m.faces.size())) return "loop co-edge " + std::to_string(c + 1) + ": face index out of range";
      if (std::string e = curveProblem(ce.pcurve); !e.empty()) return "co-edge " + std::to_string(c + 1) + " pcurve: " + e;
    }
  return {};
}

std::vector<std::string> modelProblems(const Model& m, int maxProblems) {
  std::vector<std::string> out;
  auto add = [&](const std::string& what, size_t i, const std::string& e) {
    if (static_cast<int>(out.size()) < maxProblems) out.push_back(what + " " + std::to_string(i + 1) + ": " + e);
  };
  const long nf = static_cast<long>(m.faces.size()), ne = static_cast<long>(m.edges.size()), nc = static_cast<long>(m.coedges.size());
  auto in = [](int i, long n) { return i >= 0 && i < n; };
  // Faces: surfaces, loops and their pcurves.
  for (size_t f = 0; f < m.faces.size(); ++f)
    if (std::string e = faceProblem(m.faces[f], m); !e.empty()) add("face", f, e);
  // Co-edges: indices.
  for (size_t c = 0; c < m.coedges.size(); ++c)
    if (!in(m.coedges[c].edge, ne) || !in(m.coedges[c].face, nf)) add("co-edge", c, "edge or face index out of range");
  // Edges: parameter range, 3D curves, uses.
  for (size_t e = 0; e < m.edges.size(); ++e) {
    // (An edge without a curve is the contour finder's to report; one no face uses is ignored.)
    const Edge& ed = m.edges[e];
    if (ed.coedges.empty()) continue;
    if (!(std::isfinite(ed.t0) && std::isfinite(ed.t1) && ed.t0 < ed.t1)) add("edge", e, "parameter range not finite or empty");
    if (!(std::isfinite(ed.tolerance) && ed.tolerance >= 0)) add("edge", e, "tolerance not finite and >= 0");
    if (ed.curve)
      if (std::string p = curveProblem(*ed.curve); !p.empty()) add("edge", e, "curve: " + p);
    for (int c : ed.coedges)
      if (!in(c, nc) || m.coedges[c].edge != static_cast<int>(e)) add("edge", e, "co-edge index out of range or of another edge");
  }
  // The box scales every tolerance.
  const Box& b = m.box;
  if (b.empty() || !std::isfinite(b.diagonal())) out.insert(out.begin(), "model box empty or not finite");
  if (static_cast<int>(out.size()) > maxProblems) out.resize(maxProblems);
  return out;
}

}  // namespace sv

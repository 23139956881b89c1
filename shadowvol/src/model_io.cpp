/// \file model_io.cpp
#include "shadowvol/model_io.h"

#include <cstring>
#include <type_traits>

namespace sv {
namespace {

/// Appends plain values, lengths and vectors to a byte string.
struct Writer {
  std::string out;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    out.append(s);
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

/// Reads them back; every read checks the remaining length (ok turns false for good).
struct Reader {
  const std::string& in;
  size_t at = 0;
  bool ok = true;
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    if (!ok || in.size() - at < sizeof v) {
      ok = false;
      return;
    }
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
  }
  bool count(std::uint64_t& n, size_t elementSize) {
    get(n);
    ok = ok && n <= (in.size() - at) / elementSize;
    return ok;
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    if (!count(n, 1)) return;
    s.assign(in.data() + at, n);
    at += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    std::uint64_t n = 0;
    if (!count(n, sizeof(T))) return;
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), in.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};

template <int Dim>
void putCurve(Writer& w, const BSplineCurve<Dim>& c) {
  w.put(c.degree), w.put(c.knots), w.put(c.poles), w.put(c.rational);
}
template <int Dim>
void getCurve(Reader& r, BSplineCurve<Dim>& c) {
  r.get(c.degree), r.get(c.knots), r.get(c.poles), r.get(c.rational);
  r.ok = r.ok && c.isValid();
}

void putFace(Writer& w, const Face& f) {
  const BSplineSurface& s = f.surface;
  w.put(f.sourceIndex), w.put(s.degreeU), w.put(s.degreeV), w.put(s.knotsU), w.put(s.knotsV), w.put(s.nu), w.put(s.nv);
  w.put(s.poles), w.put(s.rational), w.put(f.reversed), w.put(f.originalType);
  w.put(static_cast<std::uint64_t>(f.loops.size()));
  for (const Loop& l : f.loops) w.put(l.coedges), w.put(l.outer);
  w.put(f.solid), w.put(f.name), w.put(f.color.has_value());
  if (f.color) w.put(*f.color);
}
void getFace(Reader& r, Face& f) {
  BSplineSurface& s = f.surface;
  r.get(f.sourceIndex), r.get(s.degreeU), r.get(s.degreeV), r.get(s.knotsU), r.get(s.knotsV), r.get(s.nu), r.get(s.nv);
  r.get(s.poles), r.get(s.rational), r.get(f.reversed), r.get(f.originalType);
  r.ok = r.ok && s.nu >= 0 && s.nv >= 0 && s.poles.size() == static_cast<size_t>(s.nu) * s.nv && s.isValid();
  std::uint64_t loops = 0;
  if (!r.count(loops, sizeof(std::uint64_t))) return;
  f.loops.resize(loops);
  for (Loop& l : f.loops) r.get(l.coedges), r.get(l.outer);
  bool colored = false;
  r.get(f.solid), r.get(f.name), r.get(colored);
  if (colored) f.color.emplace(), r.get(*f.color);
}

}  // namespace

std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (const unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string modelToBytes(const Model& m) {
  Writer w;
  w.put(kModelBytesVersion), w.put(m.source);
  w.put(static_cast<std::uint64_t>(m.faces.size()));
  for (const Face& f : m.faces) putFace(w, f);
  w.put(static_cast<std::uint64_t>(m.edges.size()));
  for (const Edge& e : m.edges) {
    w.put(e.kind), w.put(e.curve.has_value());
    if (e.curve) putCurve(w, *e.curve);
    w.put(e.t0), w.put(e.t1), w.put(e.tolerance), w.put(e.coedges);
  }
  w.put(static_cast<std::uint64_t>(m.coedges.size()));
  for (const CoEdge& c : m.coedges) w.put(c.edge), w.put(c.face), putCurve(w, c.pcurve), w.put(c.reversed);
  w.put(static_cast<std::uint64_t>(m.problems.size()));
  for (const FaceProblem& p : m.problems) w.put(p.face), w.put(p.reason);
  w.put(m.box.lo), w.put(m.box.hi), w.put(m.solidCount), w.put(m.shellCount);
  return std::move(w.out);
}

bool modelFromBytes(const std::string& bytes, Model& out) {
  Reader r{bytes};
  std::uint32_t version = 0;
  r.get(version);
  if (!r.ok || version != kModelBytesVersion) return false;
  Model m;
  r.get(m.source);
  std::uint64_t n = 0;
  if (r.count(n, sizeof(int))) m.faces.resize(n);
  for (Face& f : m.faces) getFace(r, f);
  if (r.count(n, sizeof(int))) m.edges.resize(n);
  for (Edge& e : m.edges) {
    bool curved = false;
    r.get(e.kind), r.get(curved);
    if (curved) e.curve.emplace(), getCurve(r, *e.curve);
    r.get(e.t0), r.get(e.t1), r.get(e.tolerance), r.get(e.coedges);
  }
  if (r.count(n, sizeof(int))) m.coedges.resize(n);
  for (CoEdge& c : m.coedges) r.get(c.edge), r.get(c.face), getCurve(r, c.pcurve), r.get(c.reversed);
  if (r.count(n, sizeof(int))) m.problems.resize(n);
  for (FaceProblem& p : m.problems) r.get(p.face), r.get(p.reason);
  r.get(m.box.lo), r.get(m.box.hi), r.get(m.solidCount), r.get(m.shellCount);
  if (!r.ok || r.at != bytes.size()) return false;
  // Indices in range.
  const int faces = static_cast<int>(m.faces.size()), edges = static_cast<int>(m.edges.size());
  const int coedges = static_cast<int>(m.coedges.size());
  for (const CoEdge& c : m.coedges)
    if (c.edge < 0 || c.edge >= edges || c.face < 0 || c.face >= faces) return false;
  for (const Edge& e : m.edges)
    for (int c : e.coedges)
      if (c < 0 || c >= coedges) return false;
  for (const Face& f : m.faces)
    for (const Loop& l : f.loops)
      for (int c : l.coedges)
        if (c < 0 || c >= coedges) return false;
  out = std::move(m);
  return true;
}

}  // namespace sv

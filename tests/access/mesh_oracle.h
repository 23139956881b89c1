#pragma once
/// \file mesh_oracle.h
/// Oracles of per-face accessibility for the `access` tests, independent of the product's ray
/// caster: point p of a face is accessible along d iff n(p)·d < 0 (outward normal) and the ray
/// p − t·d, t > 0, meets the part nowhere else.
///
/// Both oracles share one sampler (FaceSampler): a jittered grid × grid grid over the face's uv
/// bounds (one uniform point per cell), points outside the trim dropped, each weighted by
/// |Su × Sv| (stratified importance sampling, seeded per face and grid, so the samples do not
/// depend on the direction and are computed once for all directions). Only cells that the class
/// boundary crosses have a non-zero variance (at most 1/4), so the standard error is at most
/// 0.5·sqrt(Σ_boundary w²)/Σw, taking as boundary cells those next to a cell of the other class.
/// The coarse grid first, the fine one where the coarse bound is above the caller's limit.
///
/// - OcctRayOracle: each front-facing sample classified by IntCurvesFace_ShapeIntersector
///   (~3 ms a ray): the reference.
/// - MeshOracle: the shape triangulated by BRepMesh_IncrementalMesh at a fine deflection, the
///   triangles tagged with their face, a BVH of our own (median split, deterministic) and
///   Möller–Trumbore with a small barycentric slack; the few samples the mesh cannot decide
///   (a hit too close to the sample's tangent plane, a ray within the mesh's deflection of a
///   silhouette; see mesh_oracle.cpp) are re-tested with the OCCT intersector, and a grazing
///   sample's own curved face is decided by OCCT's intersector on that face alone.
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

class IntCurvesFace_ShapeIntersector;

namespace sv::test {

/// Front-facing: n̂·d̂ below −kFacing.
constexpr double kFacing = 1e-9;
/// The OCCT oracle's ray starts this far off the surface along the normal (relative to the diagonal).
constexpr double kLiftRel = 1e-6;

struct OracleFace {
  double fraction = 0, sigmaBound = 0;
  bool sampled = false;
  int grid = 0;  ///< the grid the result is from
  /// How far the face's edges define its area: Σ max(tolerance, pcurve deviation) × length.
  double areaUncertainty = 0;
};

struct FaceSample {
  gp_Pnt p;
  gp_Dir n;  ///< outward unit normal
  double w = 0;
  int cell = 0;  ///< i·grid + j
  double u = 0, v = 0;
};

/// Samples of one face on one grid (cells outside the trim, or without a normal, absent).
struct FaceSamples {
  int grid = 0;
  std::vector<FaceSample> samples;
};

/// Σ over the face's edges of max(its tolerance, the largest distance between its 3D curve and
/// its pcurve on the face, sampled) × its length.
double areaUncertainty(const TopoDS_Face& face);

/// The faces of a shape in TopExp_Explorer order with their samples, cached per grid.
class FaceSampler {
 public:
  FaceSampler(const TopoDS_Shape& shape, unsigned seed);
  size_t size() const { return faces_.size(); }
  const TopoDS_Face& face(size_t i) const { return faces_[i]; }
  const TopoDS_Shape& shape() const { return shape_; }
  double diagonal() const { return diag_; }
  const FaceSamples& samples(size_t i, int grid);
  /// blocked(face, sample): is the front-facing sample's ray blocked.
  using Blocked = std::function<bool(size_t, const FaceSample&)>;
  /// Every face: grid `coarse`, then `fine` where the bound is above sigmaLimit.
  std::vector<OracleFace> run(const gp_Dir& d, const Blocked& blocked, int coarse, int fine, double sigmaLimit);

 private:
  TopoDS_Shape shape_;
  std::vector<TopoDS_Face> faces_;
  std::vector<std::map<int, FaceSamples>> cache_;
  std::vector<double> uncertainty_;
  double diag_ = 1;
  unsigned seed_;
};

/// The reference: OCCT's ray intersector from p + kLiftRel·diag·n.
class OcctRayOracle {
 public:
  explicit OcctRayOracle(FaceSampler& sampler);
  ~OcctRayOracle();
  bool blocked(const FaceSample& s, const gp_Dir& d);
  std::vector<OracleFace> run(const gp_Dir& d, int coarse, int fine, double sigmaLimit);
  size_t rays() const { return rays_; }
  IntCurvesFace_ShapeIntersector& intersector() { return *inter_; }

 private:
  FaceSampler& sampler_;
  std::unique_ptr<IntCurvesFace_ShapeIntersector> inter_;
  size_t rays_ = 0;
};

class MeshOracle {
 public:
  struct Options {
    double deflectionRel = 1e-4;  ///< BRepMesh linear deflection, relative to the diagonal
    double angular = 0.1;         ///< BRepMesh angular deflection (radians)
    bool occtRetest = true;       ///< re-test the ambiguous samples with OCCT's intersector
    bool fatRay = true;           ///< four rays 2·δ_max across each: a disagreement is ambiguous
    bool lowRay = true;           ///< a ray from p itself (own face left out) against the lifted one
    bool grazing = true;          ///< grazing samples of curved faces (see mesh_oracle.cpp) ambiguous
  };
  struct Stats {
    size_t triangles = 0, rays = 0, offsetRays = 0, retests = 0, grazingRetests = 0 /* own-face-only exact rays */, unreliableRays = 0, nodesVisited = 0;
    double meshMs = 0, bvhMs = 0, maxDeflection = 0;
  };
  MeshOracle(FaceSampler& sampler, const Options& options);
  ~MeshOracle();
  std::vector<OracleFace> run(const gp_Dir& d, int coarse, int fine, double sigmaLimit);
  bool blocked(size_t face, const FaceSample& s, const gp_Dir& d);
  const Stats& stats() const { return stats_; }
  /// The last classification (for diagnostics): the central ray's clear hit, if any.
  struct LastRay {
    bool hit = false, ambiguous = false;
    int hitFace = -1;  ///< 0-based explorer index (canonical)
    double t = 0, h = 0;
  };
  const LastRay& lastRay() const { return last_; }
  /// Diagnostics: the face of the mesh node nearest to q and its distance.
  std::pair<int, double> nearestNode(const gp_Pnt& q) const;

 private:
  struct Impl;
  FaceSampler& sampler_;
  Options options_;
  std::unique_ptr<Impl> impl_;
  Stats stats_;
  LastRay last_;
};

}  // namespace sv::test

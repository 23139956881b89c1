#pragma once
/// \file ray_caster.h
/// Exact ray casting against a model's trimmed rational B-spline faces, without any
/// polygonal approximation of the surfaces: a bounding-volume hierarchy over the Bézier
/// patches of every face (bezier_extraction.h; boxes of their Cartesian poles, which contain
/// the patch for positive weights), ray–patch roots by Bézier clipping of the ray's two plane
/// distances (the ray o + t·d is the intersection of two planes a_k·x = c_k; on a patch
/// Sw = (wP, w) each distance is the polynomial a_k·(wP) − c_k·w in Bernstein form, whose
/// common zeros are the hits), refined by Newton in (u, v) to rounding, kept where the face's
/// trim (trim.h) holds (u, v). Used by accessibility (first hits of rulings, the class of a
/// region), the renderer (eye counts) and the point-light-inside-a-solid check.
///
/// Queries are const and may run concurrently from many threads.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "shadowvol/model.h"

namespace sv {

/// One crossing of a ray with a trimmed face.
struct RayHit {
  int face = -1;       ///< index into Model::faces
  double t = 0;        ///< ray parameter: p = o + t·d, with d as given (not normalised)
  glm::dvec2 uv{0.0};  ///< on the face's surface, inside its domain
  glm::dvec3 p{0.0};   ///< the surface point S(u, v)
  /// n̂·d̂ with n̂ the face's outward unit normal (Face::reversed applied) and d̂ the unit ray
  /// direction: < 0 the ray enters the face's solid side from outside (it meets the face's
  /// front), > 0 it leaves; near 0 a grazing touch. Where Su × Sv vanishes (a pole, a collapsed
  /// edge) the normal's limit from inside the patch is used.
  double cosine = 0;
};

struct RayCasterStats {
  long nodes = 0;         ///< hierarchy nodes (built)
  long patches = 0;       ///< Bézier patches (leaves; curved spans are split in up to 16)
  long spans = 0;         ///< Bézier patches of the faces' knot spans, before splitting
  double buildMs = 0;     ///< time to build the hierarchy and the trims
};

class RayCaster {
 public:
  /// Build the hierarchy over every face of `model` (kept by reference: it must outlive this).
  explicit RayCaster(const Model& model);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  /// Every hit of o + t·d (d ≠ 0) with the trimmed faces for t in (tmin, tmax), ordered by t
  /// (ties by face, then u, then v: deterministic). A ray through an edge shared by two faces
  /// gives a hit on each face that holds the point within its trim. Tangential touches that
  /// the root finder resolves are included (their |cosine| is small; callers decide), except
  /// along a planar patch: a ray parallel to it (within 1e-12) and within a few 1e-9·diagonal of
  /// its plane grazes it along a segment and gets no hit there.
  std::vector<RayHit> hits(const glm::dvec3& o, const glm::dvec3& d, double tmin, double tmax) const;

  /// The hit of least t in (tmin, tmax) that `accept` takes (empty accept: any hit); faces
  /// whose boxes lie beyond the best hit found so far are not visited.
  std::optional<RayHit> firstHit(const glm::dvec3& o, const glm::dvec3& d, double tmin, double tmax,
                                 const std::function<bool(const RayHit&)>& accept = {}) const;

  /// Whether p lies strictly inside a closed solid of the model: the parity of transversal
  /// crossings of a ray from p (another direction is tried when a crossing is grazing or
  /// lands within rounding of a trim boundary).
  bool insideSolid(const glm::dvec3& p) const;

  const RayCasterStats& stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sv

#pragma once
/// \file renderer.h
/// A Z-buffer renderer for trimmed B-spline faces with hard shadows from shadow volumes
/// (section 5 of the paper, first approach). No OpenCASCADE here.
///
/// Surfaces are tessellated per view to a screen-space tolerance (no global polygonal
/// approximation: the grid of each face is refined until the projected chords stray less than
/// the tolerance from the projected surface) and rasterised by scan lines into a Z-buffer that
/// keeps, per pixel, the visible point and its normal. Shadow surfaces are rasterised the same
/// way, per light: every fragment in front of the visible point adds its occlusion count when it
/// faces the eye (entering the shadow) and subtracts it when it faces away (leaving); a positive
/// total means the light is occluded there. Each pixel starts from the count of the eye itself
/// (the number of the model's faces the segment from the eye to the light crosses, from their
/// exact crossings: sv::RayCaster), plus the exact crossings of shadow surfaces between the eye
/// and the near plane along its ray, so an eye inside a shadow volume, or a near plane cutting
/// one, is right. The counting is in render/src/occlusion_counts.h.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "shadowvol/box.h"
#include "shadowvol/cancel.h"
#include "shadowvol/bspline_surface.h"
#include "shadowvol/model.h"
#include "shadowvol/normal_field.h"
#include "shadowvol/trim.h"

namespace sv::render {

/// Pinhole camera from eye toward target; right = (target − eye) × up, up made orthogonal to
/// the viewing direction; fovDeg the vertical field of view; square pixels; pixel (i, j) is
/// column i from the left, row j from the top, sampled through its centre.
struct Camera {
  glm::dvec3 eye{0, -10, 5}, target{0, 0, 0}, up{0, 0, 1};
  double fovDeg = 40;
  int width = 500, height = 350;
};

/// A camera that frames the box: looking at its centre from an oblique direction (from the
/// front right, above; z up), at the distance where the box's eight corners fill `fill` of the
/// image along its tighter side (width or height), the eye kept outside the box's bounding
/// sphere.
inline constexpr double kFrameFill = 0.8;
Camera frameBox(const Box& box, int width, int height, double fovDeg = 40, double fill = kFrameFill);

/// The ground under a part (RenderOptions::ground): a square plane z = box.lo.z − kGroundGapRel·d
/// (d the box's diagonal) centred under the box, of side kGroundSideRel·d, facing up. It
/// receives the part's shadows and casts none (with RenderOptions::shadowMapSize, the map
/// covers the part's bounding sphere only: ground beyond it is drawn lit).
inline constexpr double kGroundGapRel = 1e-4, kGroundSideRel = 3.0;
Face groundFace(const Box& partBox, const glm::dvec3& colour);

/// The camera's frame: unit right, up and forward vectors, and the focal length in pixels.
struct View {
  glm::dvec3 eye, right, up, forward;
  double focal = 1;  ///< pixels per unit of tan(angle)
  int width = 0, height = 0;
  double nearDist = 0;  ///< near plane distance along forward (model units)
  double minCos = 1;    ///< cosine between the widest pixel ray and forward
  /// Where each pixel is sampled, from its centre (pixels, x right, y down; anti-aliasing's
  /// sub-pixel samples): pixel (i, j) sees the scene at (i + 0.5 + offset.x, j + 0.5 + offset.y).
  glm::dvec2 offset{0.0};
  /// Screen position (x right, y down, pixels; pixel centres at +0.5, shifted by −offset) and
  /// depth along forward.
  glm::dvec3 project(const glm::dvec3& p) const;
  /// Unit direction of the ray through pixel (i, j)'s sample (its centre + offset).
  glm::dvec3 ray(int i, int j) const;
};
View makeView(const Camera& c, double nearDist, glm::dvec2 offset = glm::dvec2(0.0));

/// Anti-aliasing's sample positions within a pixel, from its centre (each coordinate in
/// [−0.5, 0.5)): sample 0 is the centre, the others follow the R2 low-discrepancy sequence
/// (Roberts 2018: the plastic number's powers), deterministic.
glm::dvec2 sampleOffset(int sample);

struct Mesh {
  std::vector<glm::dvec3> pos, nrm;
  std::vector<glm::dvec2> uv;  ///< the surface parameters of each vertex
  std::vector<std::array<int, 3>> tri;
};

/// Tessellate s on [u0, u1] × [v0 + vStart·(v1 − v0), v0 + vFraction·(v1 − v0)] for the view: a grid refined
/// until every projected chord stays within tolPixels of the projected surface (checked at
/// cell midpoints), at most maxCells per direction; triangles kept when their centroid is in
/// the trimmed domain (trim may be null: the whole domain). Normals are Su × Sv, negated when
/// `reversed`. A `cancel` token that stops (checked per grid row) gives an empty mesh.
Mesh tessellate(const BSplineSurface& s, const TrimRegion* trim, bool reversed, const View& view, double tolPixels,
                int maxCells = 512, double vFraction = 1.0, double vStart = 0.0, const CancelToken* cancel = nullptr);

/// A shadow surface of one light: the ruled surface, oriented out of the shadow, and its
/// occlusion count (2 silhouettes and shared edges, 1 boundaries).
struct ShadowSurface {
  BSplineSurface surface;
  int occlusion = 2;
};

struct SceneLight {
  Light light;
  glm::dvec3 colour{1.0};
  std::vector<ShadowSurface> shadows;  ///< this light's shadow surfaces
};

struct RenderOptions {
  double tolPixels = 0.5;     ///< screen-space tessellation tolerance
  bool shadows = true;
  /// > 0: shadows from a shadow map of this many texels square per light instead of the
  /// shadow volumes (the baseline users pick today; for comparisons only).
  int shadowMapSize = 0;
  int threads = 0;  ///< worker threads of the per-pixel stages and the shadow pass (0 = all hardware threads)
  /// Anti-aliasing: samples per pixel (1..kMaxSamplesPerPixel), averaged in linear radiance (a
  /// box filter). Sample 0 is the pixel's centre and gives the mask, Image::occluded and
  /// Image::covered (per pixel, as without anti-aliasing). With `adaptiveSamples` the other
  /// samples are taken only where the centres' 3×3 neighbourhood shows an edge: two faces
  /// (silhouettes and creases), a covered pixel beside an empty one, or a light occluded at one
  /// centre and not at another; elsewhere a pixel keeps its centre's colour.
  int samplesPerPixel = 1;
  bool adaptiveSamples = true;
  /// Called from the rendering thread at each stage ("tessellate", "raster", "shadows" per
  /// light, "shade"; anti-aliasing's passes as "sample K/N shadows" ...) with the work done and
  /// the total (may be empty).
  std::function<void(const std::string& stage, int done, int total)> progress;
  /// Stops the render at its next check (each grid row of a face's tessellation, each batch of
  /// triangles rastered, each shadow surface counted, each light; after a stopped raster nothing
  /// is refined, counted or shaded): the image then is incomplete and RenderStats::cancelled
  /// says so.
  /// May be null.
  const CancelToken* cancel = nullptr;
  glm::dvec3 ambient{0.12};
  double diffuse = 0.75, specular = 0.25, shininess = 40;
  glm::dvec3 defaultColour{0.8, 0.8, 0.78};
  glm::dvec3 background{1.0};
  /// Draw a ground under the model (groundFace): it shows the shadows the part casts; no shadow
  /// surfaces of its own (the lights' counts are the model's).
  bool ground = false;
  glm::dvec3 groundColour{0.55, 0.56, 0.52};
  /// Visible points and shadow-surface crossings near them are refined onto the true surfaces
  /// (Newton on S(u, v) = eye + w·d from the tessellation's (u, v)): the shadow test compares
  /// exact depths. A crossing counts when it is this far (relative to the diagonal) in front.
  double depthBiasRel = 1e-9;
  /// Shadow fragments within this of the depth of a visible point that Newton did not put on its
  /// face (relative to the diagonal; covers the model tessellation's sag) are refined before the
  /// comparison; elsewhere each fragment's own depth error bound decides (occlusion_counts.h).
  double refineBandRel = 2e-2;
};

/// The largest RenderOptions::samplesPerPixel.
inline constexpr int kMaxSamplesPerPixel = 64;

struct RenderStats {
  long facesDrawn = 0, modelTriangles = 0;
  int samplesPerPixel = 1;
  long pixelsResampled = 0;  ///< pixels given the samples beyond the centre (anti-aliasing)
  long cracksFilled = 0;  ///< pixels between two adjacent faces' tessellations, filled
  long pixelsRefined = 0, fragmentsRefined = 0;  ///< Newton refinements that converged
  long nearPlaneCuts = 0;  ///< shadow surfaces passing between the eye and the near plane
  long shadowSurfaces = 0, shadowTriangles = 0;
  /// Shadow surfaces not drawn: behind the eye, or wholly beside the rectangle of the visible
  /// pixels (outside the view frustum, or where no model face is seen).
  long shadowSurfacesCulled = 0;
  int lightsSkipped = 0;  ///< lights none of whose shadow surfaces was drawn (all culled)
  std::vector<int> eyeCounts;  ///< per light: the count the eye starts from (shadow volumes only)
  /// Stage times (all samples); the counts above are those of the centre sample.
  double tessellateMs = 0, rasterMs = 0, shadowMs = 0, shadeMs = 0;
  bool cancelled = false;  ///< RenderOptions::cancel stopped the render: the image is incomplete
};

/// The shadow mask's values (issue 18), one byte per pixel: no visible surface, a visible
/// surface in the shadow of at least one light, a visible surface every light reaches.
inline constexpr std::uint8_t kMaskNoSurface = 0;
inline constexpr std::uint8_t kMaskShadowed = 100;
inline constexpr std::uint8_t kMaskLit = 255;

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major from the top, 3 bytes per pixel
  /// Per light (in the order given), per pixel: 1 where that light is occluded at the visible
  /// point (shadowed by the model, or the surface turned away from it), else 0; any number of
  /// lights. All 0 with RenderOptions::shadows off.
  std::vector<std::vector<std::uint8_t>> occluded;
  /// Per pixel: kMaskNoSurface, kMaskShadowed (some light occluded) or kMaskLit.
  std::vector<std::uint8_t> mask;
  std::vector<std::uint8_t> covered;  ///< per pixel: 1 when a model face is visible
  /// Whether some light is occluded at pixel k (row-major index).
  bool shadowed(size_t k) const { return mask[k] == kMaskShadowed; }
};

/// Render the model's faces (colours from Face::color or the default) lit by the lights.
Image renderScene(const Model& model, const std::vector<SceneLight>& lights, const Camera& camera, const RenderOptions& opt,
                  RenderStats* stats = nullptr);

/// Write an 8-bit RGB PNG (libpng) through a temporary file renamed onto path; "" or the reason.
std::string writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

/// The same PNG in memory (the bytes writePng writes): "" and `out` filled, or the reason.
std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>& out);

}  // namespace sv::render

/// Issue 18's volume orientation sweep (label "stress"): for every sample (samples/*.step) and
/// every file of ../shared/data/step, seeded lights — directions on a Fibonacci sphere and
/// point lights around and inside the bounding box — and every shadow face of every light
/// checked by the independent oracle of shadow_oracle.h (rays toward the light, counted by
/// sv::RayCaster on the model — checked against OpenCASCADE elsewhere; OCCT's own intersector
/// misses the close pairs of hits of rays just inside a silhouette, see ExactShadowOracle —
/// which knows nothing of the contours): at each probe, a point a small distance off the face
/// on each side, and the number of sheets its ray toward the light crosses. Crossing the face
/// must change that number by the face's occlusion count, with more sheets on its inside (−N)
/// than on its outside (+N); a face whose deciding probes mostly say the opposite is reversed.
///
/// Every face gets the same number of probe parameters whatever its length (pieces shorter
/// than 1e-3 of the diagonal are probed as densely as long ones), each at two distances along
/// its rulings and five offsets off it (1e-5 … 1e-9 of the diagonal, each at most a fiftieth of
/// the piece's length and of its length seen from the light, so that a short piece's probes
/// stay beside it). The two smallest offsets that decide give the probe's verdict (none when
/// they disagree): a ray just inside a silhouette of curvature κ meets the face at
/// ±sqrt(2·offset/κ) along the light, so larger offsets see the neighbouring pieces too (next
/// to cusps the verdict changes with the offset; such probes are counted as `mixed`). Known
/// conflict: next to an edge piece where a silhouette crosses the edge, the lit face's
/// first-order side holds only within 2θ²/κ of the shadow surface (θ the grazing angle), and
/// shadowvol orients such a piece for what lies beyond; offsets below that sliver read it
/// reversed (teapot_mug's spout joint, 2 faces of 7627 over the full sweep).
///
/// Size: SV_VOLUME_SWEEP_DIRS directions and SV_VOLUME_SWEEP_POINTS point lights per file
/// (environment; the defaults come from the build, see tests/volume/CMakeLists.txt), seed
/// SV_VOLUME_SWEEP_SEED (default 1). The same seed gives the same lights and probes.
/// Faces the solver left unfinished are listed (they are the linkrods.step work-bound faces of
/// issue 18); reversed faces fail the test.
#include <BRepBndLib.hxx>
#include <Bnd_Box.hxx>
#include <STEPControl_Reader.hxx>
#include <TopoDS_Shape.hxx>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "shared_step_dir.h"
#include "occ_bridge/step_reader.h"
#include "shadowvol/casting.h"
#include "shadowvol/contours.h"
#include "shadow_oracle.h"

namespace sv::test {
namespace {

namespace fs = std::filesystem;

/// Probe parameters per face (fractions (j + 1/2)/n of its range), distances along the rulings
/// (relative to the diagonal) and offsets off the face (relative to the diagonal; each capped
/// at kOffsetPerLength of the piece's length, floored at kMinOffsetRel).
constexpr int kParamsPerFace = 12;
constexpr double kRulingDistances[] = {0.02, 0.2};
constexpr double kOffsetsRel[] = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
constexpr double kOffsetPerLength = 0.02;
/// Silhouettes: hits count only within this fraction of the piece's length (in 3D and seen
/// from the light) of the contour point probed.
constexpr double kWindowPerLength = 0.25;
constexpr double kMinOffsetRel = 1e-10;
/// Offsets stay this many times above the contour's measured distance to the exact silhouette
/// (Contour::maxDistance; 0 on edges): closer, the probe would test the fitting error, not the
/// orientation. The projected length is measured on this many chords.
constexpr double kOffsetOverError = 10;
constexpr int kProjectedChords = 64;
/// Point lights: half around the box (at this many diagonals from its centre, seeded in
/// [kAroundMin, kAroundMax]), half inside it, away from the faces by kPointClearRel of the
/// diagonal and outside every solid (ReadOptions::probes).
constexpr double kAroundMin = 0.7, kAroundMax = 1.5, kPointClearRel = 1e-3;
/// Per-face time budget of the solver (ms) in the sweep (the CLI's --face-timeout default is 60 s).
constexpr double kFaceBudgetMs = 20000;

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

/// n directions on the unit sphere (Fibonacci points), rotated by a seeded random rotation.
std::vector<glm::dvec3> fibonacciSphere(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  // A random rotation from a random unit quaternion (Shoemake).
  const double u1 = U(rng), u2 = 2 * M_PI * U(rng), u3 = 2 * M_PI * U(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double qx = a * std::sin(u2), qy = a * std::cos(u2), qz = b * std::sin(u3), qw = b * std::cos(u3);
  auto rot = [&](const glm::dvec3& p) {
    const glm::dvec3 q(qx, qy, qz);
    return p + 2.0 * glm::cross(q, glm::cross(q, p) + qw * p);
  };
  std::vector<glm::dvec3> out;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2.0 * i + 1) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
    out.push_back(rot(glm::dvec3(r * std::cos(golden * i), r * std::sin(golden * i), z)));
  }
  return out;
}

struct SweepFile {
  fs::path path;
  TopoDS_Shape shape;  ///< read by STEPControl_Reader: the oracle's shape
  Model model;
  std::unique_ptr<RayCaster> caster;  ///< the oracle's ray caster over the model
  std::vector<Light> lights;
  std::string skipped;  ///< why the file is not swept (no shape, ...)
};

/// Read the file twice — the oracle's shape with plain STEPControl_Reader, the model with the
/// bridge — and choose its lights: `dirs` directions, `points` point lights (half around the
/// box, half inside it and outside the solids).
SweepFile prepare(const fs::path& path, int dirs, int points, std::uint64_t seed) {
  SweepFile f;
  f.path = path;
  STEPControl_Reader reader;
  if (reader.ReadFile(path.c_str()) != IFSelect_RetDone || reader.TransferRoots() == 0 || reader.OneShape().IsNull()) {
    f.skipped = "OpenCASCADE transfers no shape";
    return f;
  }
  f.shape = reader.OneShape();
  Bnd_Box bb;
  BRepBndLib::Add(f.shape, bb);
  double x0, y0, z0, x1, y1, z1;
  bb.Get(x0, y0, z0, x1, y1, z1);
  const glm::dvec3 lo(x0, y0, z0), hi(x1, y1, z1), centre = 0.5 * (lo + hi);
  const double diag = glm::length(hi - lo);
  std::mt19937_64 rng(seed ^ std::hash<std::string>{}(path.filename().string()));
  std::uniform_real_distribution<double> U(0, 1);
  for (const glm::dvec3& d : fibonacciSphere(dirs, rng)) f.lights.push_back(Light::directional(d));
  // Point-light candidates: around the box, then inside it (several candidates per light wanted
  // inside, since some fall in a solid or near a face).
  const int around = points / 2, inside = points - around;
  std::vector<glm::dvec3> candidates;
  for (const glm::dvec3& d : fibonacciSphere(around, rng))
    candidates.push_back(centre + (kAroundMin + (kAroundMax - kAroundMin) * U(rng)) * diag * d);
  for (int k = 0; k < 8 * inside; ++k)
    candidates.push_back(lo + glm::dvec3(U(rng), U(rng), U(rng)) * (hi - lo));
  occ::ReadOptions ro;
  ro.probes = candidates;
  ro.probeOnRel = kPointClearRel;
  ro.threads = 2;
  const occ::ReadResult r = occ::readStep(path.string(), ro);
  if (!occ::hasModel(r.status)) {
    f.skipped = r.message;
    return f;
  }
  f.model = r.model;
  f.caster = std::make_unique<RayCaster>(f.model);
  int takenInside = 0;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (r.probes[k] != occ::Placement::Outside) continue;
    if (k >= static_cast<size_t>(around) && takenInside++ >= inside) break;
    f.lights.push_back(Light::point(candidates[k]));
  }
  return f;
}

std::string lightText(const Light& l) {
  std::ostringstream s;
  s.precision(17);
  s << (l.kind == Light::Kind::Directional ? "dir:" : "point:") << l.v.x << "," << l.v.y << "," << l.v.z;
  return s.str();
}

/// The oracle's verdicts for one shadow face.
struct FaceVerdict {
  /// Probe points (t, ruling distance) by the verdict of their smallest deciding offset, and
  /// those whose larger offsets said otherwise (`mixed`).
  int right = 0, wrong = 0, mixed = 0;
  int probes = 0;                       ///< ray pairs cast
  bool tooSmall = false;                ///< no offset fits between the contour's error and its size
  std::string firstWrong;
};

/// The contour's length seen from the light: its chords projected on the plane across the
/// light's direction (V at each chord's midpoint). A piece running nearly along the light (next
/// to a cusp of the silhouette seen from the light) is short in projection however long in 3D.
double projectedLength(const Contour& c, const Light& light) {
  double len = 0;
  glm::dvec3 prev = c.xyz.eval(c.xyz.firstParam());
  for (int k = 1; k <= kProjectedChords; ++k) {
    const glm::dvec3 p = c.xyz.eval(c.xyz.firstParam() + (c.xyz.lastParam() - c.xyz.firstParam()) * k / kProjectedChords);
    const glm::dvec3 V = glm::normalize(lightDirectionAt(light, 0.5 * (p + prev))), d = p - prev;
    len += glm::length(d - glm::dot(d, V) * V);
    prev = p;
  }
  return len;
}

/// Probe one shadow face S of contour c (see the file comment). The offsets must stay below a
/// fiftieth of the piece's length and of its length seen from the light, and above both
/// kMinOffsetRel and the contour's own error (times kOffsetOverError); when no offset fits, the
/// face cannot be checked at all (`tooSmall`).
FaceVerdict probeFace(ExactShadowOracle& oracle, const BSplineSurface& S, const Contour& c, const Light& light, double diag) {
  FaceVerdict v;
  const double size = std::min(c.length, projectedLength(c, light));
  const double cap = kOffsetPerLength * size, window = kWindowPerLength * size;
  const double floor = std::max(kMinOffsetRel * diag, kOffsetOverError * c.maxDistance);
  if (cap < floor) {
    v.tooSmall = true;
    return v;
  }
  for (int j = 0; j < kParamsPerFace; ++j) {
    const double ft = (j + 0.5) / kParamsPerFace, t = S.u0() + ft * (S.u1() - S.u0());
    const double ruling = glm::length(S.eval(t, 1.0) - S.eval(t, 0.0));
    for (double fd : kRulingDistances) {
      const SurfaceDerivs D = S.derivs(t, std::min(1.0, fd * diag / ruling));
      const glm::dvec3 C = S.eval(t, 0.0);  // the contour point
      const glm::dvec3 n = glm::cross(D.Su, D.Sv);
      if (!(glm::length(n) > 0)) continue;
      const glm::dvec3 N = glm::normalize(n);
      // The verdicts of the two smallest offsets that decide (+1 right, −1 wrong); larger
      // offsets that said otherwise make the point `mixed`.
      int verdict = 0, previous = 0;
      bool changed = false;
      std::string why;
      for (double rel : kOffsetsRel) {
        const double eps = std::max(floor, std::min(rel * diag, cap));
        ++v.probes;
        // Silhouettes: only the hits near the contour point count. Far ones are the same on both
        // sides, and a fold's pair of hits further away than the window has left the piece's
        // neighbourhood (its ends, the face's boundary), where the local rule no longer holds.
        // Edges (a crease, a free boundary) decide to first order: every hit counts (a face
        // nearly along the light meets the ray far from the edge).
        const double r = c.kind == ContourKind::Silhouette ? window : INFINITY;
        oracle.shadowed(D.S - eps * N);
        const int hitsIn = oracle.hitsWithin(C, r);
        oracle.shadowed(D.S + eps * N);
        const int hitsOut = oracle.hitsWithin(C, r);
        // Bounding here when the sheet count changes across the face by its occlusion count
        // (other surfaces, junctions and cusps nearby decide nothing).
        if (std::abs(hitsIn - hitsOut) != c.occlusion) continue;
        const int now = hitsIn > hitsOut ? 1 : -1;
        changed = changed || (verdict != 0 && now != verdict);
        previous = verdict;
        verdict = now;
        if (now < 0)
          why = "t " + std::to_string(ft) + ", ruling distance " + std::to_string(fd) + ", offset " +
                std::to_string(eps / diag) + " (hits inside " + std::to_string(hitsIn) + ", outside " +
                std::to_string(hitsOut) + ")";
      }
      if (previous != 0 && previous != verdict) verdict = 0;  // the most local two disagree
      if (verdict > 0) ++v.right;
      if (verdict < 0) ++v.wrong;
      if (changed) ++v.mixed;
      if (verdict < 0 && v.firstWrong.empty()) v.firstWrong = why;
    }
  }
  return v;
}

struct SweepTotals {
  long lights = 0, faces = 0, tooSmall = 0, undecided = 0, probes = 0, decided = 0, reversed = 0, suspect = 0, unfinished = 0, castFailed = 0;
  std::vector<std::string> reversedList, suspectList, unfinishedList;
};

void sweepLight(const SweepFile& f, int li, SweepTotals& tot) {
  const Light& light = f.lights[li];
  ContourOptions opt;
  opt.interior.threads = 2;
  opt.interior.face.timeBudgetMs = kFaceBudgetMs;
  const LightContours lc = modelContours(f.model, light, opt);
  const std::string where = f.path.filename().string() + " light " + std::to_string(li + 1) + " " + lightText(light);
  ++tot.lights;
  for (size_t fi = 0; fi < lc.interior.faces.size(); ++fi) {
    const FaceSilhouettes& fs = lc.interior.faces[fi];
    if (fs.finished) continue;
    ++tot.unfinished;
    tot.unfinishedList.push_back(where + ": face " + std::to_string(f.model.faces[fi].sourceIndex + 1) + ": " + fs.message);
  }
  ExactShadowOracle oracle(*f.caster, light);
  const double diag = f.model.box.diagonal(), L = castLength(f.model.box);
  for (size_t k = 0; k < lc.contours.size(); ++k) {
    const Contour& c = lc.contours[k];
    const CastResult cast = castContour(c.xyz, light, L);
    if (!cast.ok) {
      ++tot.castFailed;
      continue;
    }
    const FaceVerdict v = probeFace(oracle, cast.surface, c, light, diag);
    ++tot.faces;
    if (v.tooSmall) {
      ++tot.tooSmall;
      continue;
    }
    tot.probes += v.probes;
    tot.decided += v.right + v.wrong;
    if (v.right + v.wrong == 0) ++tot.undecided;
    if (v.wrong == 0) continue;
    std::ostringstream s;
    s << where << ": shadow face " << k + 1 << " (" << toString(c.kind) << " of face "
      << f.model.faces[c.sourceFace].sourceIndex + 1;
    if (c.sourceEdge >= 0) s << ", edge " << c.sourceEdge + 1 << " [" << c.ta << ", " << c.tb << "]";
    s << ", length " << c.length / diag << " of the diagonal, against_face_normal " << c.againstFaceNormal
      << "): probe points right " << v.right << ", wrong " << v.wrong << " (" << v.mixed
      << " changing with the offset); last wrong at "
      << v.firstWrong;
    if (v.wrong > v.right) {
      std::printf("[ reversed ] %s\n", s.str().c_str());
      ++tot.reversed;
      tot.reversedList.push_back(s.str());
    } else {
      ++tot.suspect;
      tot.suspectList.push_back(s.str());
    }
  }
}

std::vector<fs::path> sweepFiles() {
  std::vector<fs::path> files;
  auto add = [&](const fs::path& dir) {
    std::vector<fs::path> here;
    for (const auto& e : fs::directory_iterator(dir)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext == ".step" || ext == ".stp") here.push_back(e.path());
    }
    std::sort(here.begin(), here.end());
    files.insert(files.end(), here.begin(), here.end());
  };
  add(SV_SAMPLES_DIR);
  if (const std::string missing = sharedStepMissing(); missing.empty()) add(sharedStepDir());
  else std::printf("[ sweep    ] %s: the real parts are not swept\n", missing.c_str());
  // SV_VOLUME_SWEEP_FILE=a,b keeps only the files whose name contains one of the substrings.
  if (const char* only = std::getenv("SV_VOLUME_SWEEP_FILE"); only && *only) {
    std::vector<std::string> keep;
    std::stringstream list(only);
    for (std::string k; std::getline(list, k, ',');)
      if (!k.empty()) keep.push_back(k);
    files.erase(std::remove_if(files.begin(), files.end(),
                               [&](const fs::path& p) {
                                 return std::none_of(keep.begin(), keep.end(), [&](const std::string& k) {
                                   return p.filename().string().find(k) != std::string::npos;
                                 });
                               }),
                files.end());
  }
  return files;
}

TEST(VolumeOrientationSweep, EveryShadowFaceFacesOutOfItsShadow) {
  const int dirs = envInt("SV_VOLUME_SWEEP_DIRS", SV_VOLUME_SWEEP_DIRS_DEFAULT);
  const int points = envInt("SV_VOLUME_SWEEP_POINTS", SV_VOLUME_SWEEP_POINTS_DEFAULT);
  const int seed = envInt("SV_VOLUME_SWEEP_SEED", 1);
  std::printf("[ sweep    ] seed %d: %d directions and %d point lights per file\n", seed, dirs, points);
  SweepTotals tot;
  const auto t0 = std::chrono::steady_clock::now();
  for (const fs::path& p : sweepFiles()) {
    const auto tf = std::chrono::steady_clock::now();
    const SweepFile f = prepare(p, dirs, points, static_cast<std::uint64_t>(seed));
    if (!f.skipped.empty()) {
      std::printf("[ sweep    ] %s skipped: %s\n", p.filename().c_str(), f.skipped.c_str());
      continue;
    }
    const long rev0 = tot.reversed, faces0 = tot.faces, unf0 = tot.unfinished;
    for (int li = 0; li < static_cast<int>(f.lights.size()); ++li) sweepLight(f, li, tot);
    std::printf("[ sweep    ] %s: %zu lights, %ld shadow faces, %ld reversed, %ld unfinished face-lights, %.1f s\n",
                p.filename().c_str(), f.lights.size(), tot.faces - faces0, tot.reversed - rev0, tot.unfinished - unf0,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - tf).count());
    std::fflush(stdout);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ sweep    ] total: %ld lights, %ld shadow faces, %ld probe pairs, %ld probe points decided, "
              "%ld too small to probe, %ld with no probe point decided, %ld reversed, %ld with a minority of wrong probe points, %ld unfinished face-lights, "
              "%ld not cast; %.1f s\n",
              tot.lights, tot.faces, tot.probes, tot.decided, tot.tooSmall, tot.undecided, tot.reversed, tot.suspect, tot.unfinished, tot.castFailed, secs);
  for (const std::string& s : tot.suspectList) std::printf("[ minority ] %s\n", s.c_str());
  for (const std::string& s : tot.unfinishedList) std::printf("[ unfinish ] %s\n", s.c_str());
  for (const std::string& s : tot.reversedList) ADD_FAILURE() << "reversed: " << s;
  EXPECT_EQ(tot.reversed, 0);
  EXPECT_EQ(tot.castFailed, 0);
  EXPECT_GT(tot.decided, 0) << "no probe decided anything";
}

}  // namespace
}  // namespace sv::test

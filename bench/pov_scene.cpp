/// \file pov_scene.cpp
/// `sv_pov_scene MODEL.step [VOLUME.step] -o SCENE.pov --light dir:X,Y,Z|point:X,Y,Z --eye X,Y,Z
/// --target X,Y,Z [--up X,Y,Z] [--fov DEG] [--size WxH] [--ruling FRACTION]
/// [--main-light normal|shadowless|none]`: a POV-Ray scene of a model
/// (and of the shadow surfaces `shadowvol volume` wrote), for pictures and as the external
/// ray-traced reference of shadows. Faces are tessellated on a fine parameter grid, trimmed
/// triangles dropped; shadow surfaces are drawn translucent, coloured by kind, their rulings cut
/// at FRACTION of the model's diagonal (default 0.35) so the picture shows where they start.
/// POV-Ray is left-handed; `right -x·aspect` makes the camera right-handed like the model.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "occ_bridge/step_reader.h"
#include "shadowvol/knots.h"
#include "shadowvol/trim.h"

namespace {

using namespace sv;

/// Grid cells per Bézier span of a face, and the least per direction.
constexpr int kCellsPerSpan = 12;
constexpr int kMinCells = 48;

bool parse3(const std::string& s, glm::dvec3& v) {
  return std::sscanf(s.c_str(), "%lf,%lf,%lf", &v.x, &v.y, &v.z) == 3;
}

std::string pov(const glm::dvec3& p) {
  char b[128];
  std::snprintf(b, sizeof b, "<%.9g,%.9g,%.9g>", p.x, p.y, p.z);
  return b;
}

/// One face as a POV mesh2: a (u, v) grid over the domain, triangles kept where the trimmed
/// face holds their centroid. vMax < 1 cuts the second parameter (shadow surfaces' rulings).
void writeFace(std::ostream& out, const Face& face, const TrimRegion& trim, double vFraction, const std::string& texture) {
  const BSplineSurface& s = face.surface;
  const int nu = std::max(kMinCells, kCellsPerSpan * static_cast<int>(distinctKnots(s.knotsU).size() - 1));
  const int nv = std::max(kMinCells, kCellsPerSpan * static_cast<int>(distinctKnots(s.knotsV).size() - 1));
  auto uAt = [&](int i) { return s.u0() + (s.u1() - s.u0()) * i / nu; };
  auto vAt = [&](int j) { return s.v0() + (s.v1() - s.v0()) * vFraction * j / nv; };
  std::ostringstream verts, norms, faces;
  int nf = 0;
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j) {
      const SurfaceDerivs D = s.derivs(uAt(i), vAt(j));
      glm::dvec3 n = glm::cross(D.Su, D.Sv);
      const double l = glm::length(n);
      n = l > 0 ? n / l * (face.reversed ? -1.0 : 1.0) : glm::dvec3(0, 0, 1);
      verts << pov(D.S) << ",";
      norms << pov(n) << ",";
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = i * (nv + 1) + j, b = a + nv + 1;
      const glm::dvec2 c((uAt(i) + uAt(i + 1)) / 2, (vAt(j) + vAt(j + 1)) / 2);
      if (!trim.inside(c)) continue;
      faces << "<" << a << "," << b << "," << b + 1 << ">,<" << a << "," << b + 1 << "," << a + 1 << ">,";
      nf += 2;
    }
  if (nf == 0) return;
  const int nvtx = (nu + 1) * (nv + 1);
  out << "mesh2 { vertex_vectors { " << nvtx << "," << verts.str() << " }\n normal_vectors { " << nvtx << ","
      << norms.str() << " }\n face_indices { " << nf << "," << faces.str() << " }\n " << texture << " }\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string model, volume, output, light, mainLight = "normal";
  int width = 500, height = 350;
  glm::dvec3 eye(0), target(0), up(0, 0, 1);
  double fov = 40, ruling = 0.35;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "sv_pov_scene: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    bool ok = true;
    if (a == "-o") output = next();
    else if (a == "--light") light = next();
    else if (a == "--eye") ok = parse3(next(), eye);
    else if (a == "--target") ok = parse3(next(), target);
    else if (a == "--up") ok = parse3(next(), up);
    else if (a == "--fov") fov = std::atof(next().c_str());
    else if (a == "--ruling") ruling = std::atof(next().c_str());
    else if (a == "--main-light") mainLight = next();
    else if (a == "--size") ok = std::sscanf(next().c_str(), "%dx%d", &width, &height) == 2;
    else if (model.empty()) model = a;
    else if (volume.empty()) volume = a;
    else ok = false;
    if (!ok) {
      std::cerr << "sv_pov_scene: bad argument '" << a << "'\n";
      return 2;
    }
  }
  glm::dvec3 dir;
  const bool point = light.rfind("point:", 0) == 0;
  const bool parsed = point ? parse3(light.substr(6), dir) : light.rfind("dir:", 0) == 0 && parse3(light.substr(4), dir);
  if (model.empty() || output.empty() || !parsed || (!point && glm::length(dir) == 0) ||
      (mainLight != "normal" && mainLight != "shadowless" && mainLight != "none")) {
    std::cerr << "usage: sv_pov_scene MODEL.step [VOLUME.step] -o SCENE.pov --light dir:X,Y,Z|point:X,Y,Z --eye X,Y,Z "
                 "--target X,Y,Z [--up X,Y,Z] [--fov DEG] [--size WxH] [--ruling FRACTION] "
                 "[--main-light normal|shadowless|none]\n";
    return 2;
  }
  const occ::ReadResult m = occ::readStep(model);
  if (!occ::hasModel(m.status)) {
    std::cerr << "sv_pov_scene: " << m.message << "\n";
    return 3;
  }
  std::ofstream out(output);
  const double diag = m.model.box.diagonal();
  // Camera: vertical field of view fov; POV's angle is the horizontal one.
  const double aspect = static_cast<double>(width) / height;
  const double hfov = 2 * std::atan(std::tan(fov * M_PI / 360) * aspect) * 180 / M_PI;
  out << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\nbackground { rgb <1,1,1> }\n";
  out << "camera { perspective location " << pov(eye) << " sky " << pov(up) << " look_at " << pov(target)
      << " right -x*" << aspect << " angle " << hfov << " }\n";
  // The main light; "shadowless" and "none" variants give the references of a shadow mask.
  const std::string flags = mainLight == "shadowless" ? " shadowless" : "";
  if (mainLight != "none") {
    if (point) out << "light_source { " << pov(dir) << " rgb <1,1,1>" << flags << " }\n";
    else out << "light_source { " << pov(-glm::normalize(dir) * (1e3 * diag)) << " rgb <1,1,1>" << flags << " parallel point_at <0,0,0> }\n";
  }
  out << "light_source { " << pov(eye) << " rgb <0.25,0.25,0.25> shadowless }\n";
  out << "union {\n";
  for (const Face& f : m.model.faces) {
    const TrimRegion trim(f, m.model);
    std::string colour = "<0.82,0.82,0.80>";
    if (f.color) colour = pov(glm::dvec3((*f.color)[0], (*f.color)[1], (*f.color)[2]));
    writeFace(out, f, trim, 1.0, "texture { pigment { rgb " + colour + " } finish { ambient 0.08 diffuse 0.9 specular 0.2 } }");
  }
  if (!volume.empty()) {
    const occ::ReadResult v = occ::readStep(volume);
    if (!occ::hasModel(v.status)) {
      std::cerr << "sv_pov_scene: " << v.message << "\n";
      return 3;
    }
    for (const Face& f : v.model.faces) {
      const double len = glm::length(f.surface.eval(f.surface.u0(), f.surface.v1()) - f.surface.eval(f.surface.u0(), f.surface.v0()));
      const double frac = std::min(1.0, ruling * diag / std::max(len, 1e-300));
      // Coloured by kind, read from the face's name ("light 1 shared_edge count 2 ...").
      std::string colour = "<0.2,0.45,0.9>";                                             // silhouette
      if (f.name.find("shared_edge") != std::string::npos) colour = "<0.95,0.55,0.1>";  // shared edge
      if (f.name.find("boundary") != std::string::npos) colour = "<0.2,0.75,0.3>";      // boundary
      writeFace(out, f, TrimRegion(f.surface), frac,
                "texture { pigment { rgbf <" + colour.substr(1, colour.size() - 2) + ",0.55> } finish { ambient 0.4 diffuse 0.4 } } no_shadow");
    }
  }
  out << "}\n";
  return out ? 0 : 5;
}

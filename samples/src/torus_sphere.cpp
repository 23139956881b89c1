#include "build_checks.h"
#include "sv_samples/sample_shapes.h"

#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <gp.hxx>
#include <gp_Ax2.hxx>
#include <gp_Pnt.hxx>

namespace sv::samples {
namespace {

constexpr double kTorusMajorRadius = 2.0;   // R: radius of the tube's centre circle
constexpr double kTorusMinorRadius = 0.5;   // r: radius of the tube
constexpr double kTorusCentreZ = 1.5;       // floats kTorusCentreZ - r = 1 above the slab
constexpr double kSphereRadius = 0.8;
const gp_Pnt kSphereCentre(3.4, 0.6, 2.2);  // beside the torus, 0.3 clear of it

}  // namespace

TopoDS_Shape makeTorus() {
  // Analytic on purpose: the file holds a TOROIDAL_SURFACE; the bridge converts it to NURBS.
  BRepPrimAPI_MakeTorus torus(gp_Ax2(gp_Pnt(0.0, 0.0, kTorusCentreZ), gp::DZ()), kTorusMajorRadius,
                              kTorusMinorRadius);
  torus.Build();
  detail::requireDone(torus.IsDone(), "torus: BRepPrimAPI_MakeTorus");
  return torus.Solid();
}

TopoDS_Shape makeSphere() {
  // Analytic on purpose: the file holds a SPHERICAL_SURFACE.
  BRepPrimAPI_MakeSphere sphere(kSphereCentre, kSphereRadius);
  sphere.Build();
  detail::requireDone(sphere.IsDone(), "sphere: BRepPrimAPI_MakeSphere");
  return sphere.Solid();
}

}  // namespace sv::samples

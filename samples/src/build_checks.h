#pragma once
// Checks shared by the sample builders (internal to sv_samples_gen).

#include <Geom_BSplineCurve.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopAbs_ShapeEnum.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Solid.hxx>

#include <stdexcept>
#include <string>

namespace sv::samples::detail {

/// Throw std::runtime_error("<what> failed") unless `done`.
inline void requireDone(bool done, const std::string& what) {
  if (!done) throw std::runtime_error(what + " failed");
}

/// The only solid inside `shape` (a solid, or a compound holding exactly one solid).
inline TopoDS_Solid singleSolid(const TopoDS_Shape& shape, const std::string& what) {
  TopoDS_Solid solid;
  int count = 0;
  for (TopExp_Explorer it(shape, TopAbs_SOLID); it.More(); it.Next()) {
    solid = TopoDS::Solid(it.Current());
    ++count;
  }
  if (count != 1) {
    throw std::runtime_error(what + ": expected one solid, got " + std::to_string(count));
  }
  return solid;
}

/// Throw unless every one of kProfileCheckSamples + 1 evenly spaced samples of `curve` lies
/// within kMaxInterpolationDeviation of the polyline through `points` (the curve's data).
void requireCloseToPolyline(const Handle(Geom_BSplineCurve)& curve, const Handle(TColgp_HArray1OfPnt)& points,
                            const std::string& what);

/// Throw unless BRepCheck_Analyzer finds `shape` valid.
void requireValid(const TopoDS_Shape& shape, const std::string& what);

}  // namespace sv::samples::detail

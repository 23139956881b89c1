/// \file instance_step.cpp
/// `sv_instance_step IN.step OUT.step --grid N` or
/// `sv_instance_step IN.step OUT.step --row K X,Y,Z DX,DY,DZ`: scenes for the scaling benchmarks.
/// --grid N: N copies of the model on a square grid in the xy plane (spacing 1.25 × the model's
/// box in x and y), so the face count is N × the model's.
/// --row K: the model where it is, plus K copies translated to (X,Y,Z) + j·(DX,DY,DZ), j = 0..K−1
/// (e.g. beside the view, for shadow surfaces outside it).
/// Copies are real geometry (BRepBuilderAPI_Transform with copy), written with STEPControl_Writer.
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRep_Builder.hxx>
#include <Bnd_Box.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <TopoDS_Compound.hxx>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "occ_bridge/step_reader.h"
#include "step_loading.h"

namespace {
bool parse3(const char* s, gp_Vec& v) {
  double x, y, z;
  if (std::sscanf(s, "%lf,%lf,%lf", &x, &y, &z) != 3) return false;
  v = gp_Vec(x, y, z);
  return true;
}
int usage() {
  std::cerr << "usage: sv_instance_step IN.step OUT.step --grid N | --row K X,Y,Z DX,DY,DZ\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) return usage();
  const std::string in = argv[1], out = argv[2], mode = argv[3];
  const int n = std::atoi(argv[4]);
  gp_Vec origin, step;
  if ((mode != "--grid" && mode != "--row") || n < (mode == "--grid" ? 1 : 0)) return usage();
  if (mode == "--row" && (argc < 7 || !parse3(argv[5], origin) || !parse3(argv[6], step))) return usage();
  const sv::occ::detail::LoadedStep loaded = sv::occ::detail::loadStep(in, sv::occ::ReadOptions{});
  if (loaded.status != sv::occ::ReadStatus::Ok || loaded.shape.IsNull()) {
    std::cerr << "sv_instance_step: " << loaded.message << "\n";
    return 3;
  }
  try {
    OCC_CATCH_SIGNALS
    Bnd_Box box;
    BRepBndLib::Add(loaded.shape, box);
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    BRep_Builder b;
    TopoDS_Compound all;
    b.MakeCompound(all);
    auto addCopy = [&](const gp_Vec& t) {
      gp_Trsf tr;
      tr.SetTranslation(t);
      b.Add(all, BRepBuilderAPI_Transform(loaded.shape, tr, true).Shape());
    };
    if (mode == "--grid") {
      // Copies on a square grid, row by row
      const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
      for (int k = 0; k < n; ++k) addCopy(gp_Vec(1.25 * (x1 - x0) * (k % side), 1.25 * (y1 - y0) * (k / side), 0));
    } else {
      // The model in place, then the row
      b.Add(all, loaded.shape);
      for (int j = 0; j < n; ++j) addCopy(origin + j * step);
    }
    STEPControl_Writer w;
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    if (w.Transfer(all, STEPControl_AsIs) != IFSelect_RetDone || w.Write(out.c_str()) != IFSelect_RetDone) {
      std::cerr << "sv_instance_step: " << out << ": could not write\n";
      return 5;
    }
  } catch (const Standard_Failure& e) {
    std::cerr << "sv_instance_step: " << e.GetMessageString() << "\n";
    return 1;
  }
  return 0;
}

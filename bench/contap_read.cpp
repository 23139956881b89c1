/// \file contap_read.cpp
/// The baseline of the accessibility benchmark (bench/access_bench.py): what OpenCASCADE alone
/// takes to read a STEP file and find the contours of a direction on every face —
/// STEPControl_Reader (read, transfer) and Contap_Contour::Perform per face, as
/// ../shared/ANCHORS.md measures it. Whole process; prints the stage times (ms) as one JSON line.
/// Usage: sv_contap_read PART.step X,Y,Z
#include <Adaptor2d_Curve2d.hxx>
#include <BRepTopAdaptor_Tool.hxx>
#include <BRepTopAdaptor_TopolTool.hxx>
#include <Contap_Contour.hxx>
#include <Precision.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Vec.hxx>

#include <chrono>
#include <cstdio>
#include <string>

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: sv_contap_read PART.step X,Y,Z\n");
    return 2;
  }
  double x = 0, y = 0, z = 0;
  if (std::sscanf(argv[2], "%lf,%lf,%lf", &x, &y, &z) != 3) {
    std::fprintf(stderr, "sv_contap_read: '%s': expected X,Y,Z\n", argv[2]);
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  STEPControl_Reader reader;
  if (reader.ReadFile(argv[1]) != IFSelect_RetDone) {
    std::fprintf(stderr, "sv_contap_read: %s: not read\n", argv[1]);
    return 3;
  }
  reader.TransferRoots();
  const TopoDS_Shape shape = reader.OneShape();
  const double readMs = msSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  int faces = 0, lines = 0, failed = 0;
  const gp_Vec V(x, y, z);
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next(), ++faces) {
    try {
      TopoDS_Face f = TopoDS::Face(ex.Current());
      f.Orientation(TopAbs_FORWARD);
      BRepTopAdaptor_Tool tool(f, Precision::PConfusion());
      Contap_Contour contour;
      contour.Perform(tool.GetSurface(), tool.GetTopolTool(), V);
      if (contour.IsDone()) lines += contour.NbLines();
      else ++failed;
    } catch (const Standard_Failure&) {
      ++failed;
    }
  }
  std::printf("{\"read_ms\": %.3f, \"contap_ms\": %.3f, \"faces\": %d, \"lines\": %d, \"failed\": %d}\n", readMs,
              msSince(t1), faces, lines, failed);
  return 0;
}

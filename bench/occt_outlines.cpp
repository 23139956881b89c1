/// \file occt_outlines.cpp
#include "occt_outlines.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <HLRAlgo_Projector.hxx>
#include <HLRBRep_Algo.hxx>
#include <HLRBRep_HLRToShape.hxx>
#include <HLRBRep_PolyAlgo.hxx>
#include <HLRBRep_PolyHLRToShape.hxx>
#include <Poly_Triangulation.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <chrono>

namespace svbench {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// Sample every edge of a 2D drawing (edges with 3D curves in the projector's z = 0 plane).
void sampleEdges(const TopoDS_Shape& drawing, int samplesPerEdge, OutlineRun& out) {
  if (drawing.IsNull()) return;
  for (TopExp_Explorer ex(drawing, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& e = TopoDS::Edge(ex.Current());
    if (BRep_Tool::Degenerated(e)) continue;
    ++out.edges;
    BRepAdaptor_Curve c(e);
    const double t0 = c.FirstParameter(), t1 = c.LastParameter();
    for (int k = 0; k < samplesPerEdge; ++k) {
      const gp_Pnt p = c.Value(t0 + (t1 - t0) * k / std::max(1, samplesPerEdge - 1));
      out.points.emplace_back(p.X(), p.Y());
    }
  }
}
}  // namespace

gp_Ax2 projectionFrame(const glm::dvec3& V) { return gp_Ax2(gp::Origin(), gp_Dir(V.x, V.y, V.z)); }

OutlineRun hlrExactOutlines(const TopoDS_Shape& shape, const glm::dvec3& V, int samplesPerEdge) {
  OutlineRun out;
  try {
    OCC_CATCH_SIGNALS
    const auto t0 = Clock::now();
    Handle(HLRBRep_Algo) hlr = new HLRBRep_Algo();
    hlr->Add(shape);
    hlr->Projector(HLRAlgo_Projector(projectionFrame(V)));
    hlr->Update();
    hlr->Hide();
    HLRBRep_HLRToShape toShape(hlr);
    const TopoDS_Shape vis = toShape.OutLineVCompound(), hid = toShape.OutLineHCompound();
    out.ms = msSince(t0);
    sampleEdges(vis, samplesPerEdge, out);
    sampleEdges(hid, samplesPerEdge, out);
    out.ok = true;
  } catch (const Standard_Failure& e) {
    out.error = e.GetMessageString();
  }
  return out;
}

OutlineRun hlrPolyOutlines(const TopoDS_Shape& shape, const glm::dvec3& V, double deflection, int samplesPerEdge) {
  OutlineRun out;
  try {
    OCC_CATCH_SIGNALS
    BRepTools::Clean(shape);
    const auto t0 = Clock::now();
    BRepMesh_IncrementalMesh mesh(shape, deflection, false, 0.5, false);
    out.meshMs = msSince(t0);
    Handle(HLRBRep_PolyAlgo) algo = new HLRBRep_PolyAlgo(shape);
    algo->Projector(HLRAlgo_Projector(projectionFrame(V)));
    algo->Update();
    HLRBRep_PolyHLRToShape toShape;
    toShape.Update(algo);
    const TopoDS_Shape vis = toShape.OutLineVCompound(), hid = toShape.OutLineHCompound();
    out.ms = msSince(t0);
    sampleEdges(vis, samplesPerEdge, out);
    sampleEdges(hid, samplesPerEdge, out);
    for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
      TopLoc_Location loc;
      const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(TopoDS::Face(ex.Current()), loc);
      if (!tri.IsNull()) out.triangles += tri->NbTriangles();
    }
    out.ok = true;
  } catch (const Standard_Failure& e) {
    out.error = e.GetMessageString();
  }
  return out;
}

}  // namespace svbench

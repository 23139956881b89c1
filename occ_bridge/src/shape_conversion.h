#pragma once
/// \file shape_conversion.h
/// OpenCASCADE shape → the project's model (private to the bridge; the tests use
/// convertFace as the OpenCASCADE-side oracle for the converted surfaces).
#include <Geom_BSplineSurface.hxx>
#include <TopTools_DataMapOfShapeShape.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <memory>
#include <string>
#include <vector>

#include "shadowvol/model.h"
#include "elementary_reparam.h"
#include "geom_conversion.h"
#include "step_loading.h"

namespace sv::occ::detail {

/// One face converted to a B-spline face by BRepBuilderAPI_NurbsConvert.
struct ConvertedFace {
  TopoDS_Face original;                  ///< as explored in the shape
  TopoDS_Face converted;                 ///< converted copy, FORWARD
  bool reversed = false;                 ///< the face's outward normal is −(Su × Sv) of surface
  Handle(Geom_BSplineSurface) surface;   ///< clamped surface of `converted`, model space
  double periodU = 0, periodV = 0;       ///< periods of the converted surface before clamping (0: none)
  TopTools_DataMapOfShapeShape origin;   ///< converted edge → original edge (IsSame keys)
  SurfaceType originalType = SurfaceType::Other;
  bool byProjection = false;             ///< fallback: `converted` is the original face, pcurves are projected
  bool direct = false;                   ///< convertFaceDirect: `converted` is the original face, pcurves converted exactly
  /// convertFaceDirect of an elementary surface: the original (u, v) → the B-spline's.
  std::shared_ptr<const ElementaryReparam> reparam;
  UVBox originalBox{};                   ///< with byProjection: the original surface's uv box of the face
  double size = 0;                       ///< diagonal of the face's box (scale of its tolerances)
  std::string error;                     ///< why the conversion failed; empty on success
};

/// The surface type of the face as read (BRepAdaptor_Surface::GetType).
SurfaceType surfaceTypeOf(const TopoDS_Face& face);

/// Convert one face on its own: its FORWARD copy goes through BRepBuilderAPI_NurbsConvert, so
/// the surface, the pcurves and the 3D curves of `converted` share one parameterisation.
/// Never throws; failures are in ConvertedFace::error.
ConvertedFace convertFace(const TopoDS_Face& face);

/// True when the face's own surface is a B-spline, Bezier or plane surface, or a cylinder, cone,
/// sphere or torus: convertFaceDirect then converts it without BRepBuilderAPI_NurbsConvert.
bool convertsDirectly(const TopoDS_Face& face);

/// The direct conversion (ConvertedFace::direct) of a face convertsDirectly accepts: the
/// surface is the face's own (B-spline or Bezier: kept, only periodic or unclamped knots
/// converted; plane: trimmed to the face's uv bounds, whose B-spline is an affine map of the
/// plane's (u, v)), so the face's pcurves stay valid and are converted exactly (exactBSpline)
/// by convertShape. The same surface as convertFace's (NurbsConvert keeps B-spline and Bezier
/// surfaces and converts a plane the same way) without its re-approximated pcurves and
/// tolerance checks. An elementary surface becomes the B-spline NurbsConvert makes of it
/// (BRepTools_NurbsConvertModification::NewSurface, step for step) — or, where NurbsConvert
/// misplaces the seam (a full-period cylinder or cone off the period's origin), the fallback's
/// re-origined B-spline (convertFaceByProjection) — with the exact map of the face's (u, v) onto
/// it (ConvertedFace::reparam) through which convertShape fits its pcurves.
/// Never throws; failures are in ConvertedFace::error.
ConvertedFace convertFaceDirect(const TopoDS_Face& face);

/// The fallback conversion (byProjection): the original surface trimmed to the face's uv box
/// (periodic elementary surfaces re-origined so that the box starts at u = 0, which keeps the
/// B-spline's seam on the face's), converted by GeomConvert; convertShape projects the 3D
/// curves onto it for the pcurves. Does not handle faces with degenerate edges.
ConvertedFace convertFaceByProjection(const TopoDS_Face& face);

/// Convert every face of the shape in TopExp_Explorer(shape, TopAbs_FACE) order (faces that
/// fail go to Model::problems). B-spline, Bezier and plane faces go through convertFaceDirect,
/// the others through convertFace; a face whose method fails or whose pcurves miss their 3D
/// curves is retried after all others with the remaining methods (convertFace, then
/// convertFaceByProjection). OCCT 7.6's NurbsConvert does this on
/// cylinders and cones spanning a full period from u0 off the period's origin (GeomConvert
/// segments the periodic B-spline at u0 in B-spline parameter, not angle, moving its seam off
/// the face's): such faces go to convertFaceByProjection directly, with convertFace as their
/// retry. Edges come from TopExp::MapShapesAndAncestors(shape, EDGE, FACE) (Model::edges[i] is
/// the map's (i+1)-th key); also solid and shell counts and the bounding box. Never throws.
///
/// Faces are converted and built on up to `threads` threads (0 = all hardware threads), each
/// on its own, then committed in explorer order; a face whose edges an earlier face committed
/// with other 3D curves is rebuilt against them, so the model is the same for every thread count.
/// `direct` false: no face goes through convertFaceDirect (the conversion before it, which the
/// tests compare it with). `methods`, if given, receives per explorer face the method that made
/// it ("direct", "NurbsConvert", "fallback"; "" for a face in Model::problems).
Model convertShape(const TopoDS_Shape& shape, const FaceAttributeMap& attributes, bool optimalBox, int threads = 1,
                   bool direct = true, std::vector<std::string>* methods = nullptr);

}  // namespace sv::occ::detail

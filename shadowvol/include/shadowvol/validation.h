#pragma once
/// \file validation.h
/// What the solver accepts, checked at its entry points (faceSilhouettes, surfaceSilhouettes,
/// modelSilhouettes, modelContours): input outside these limits is reported, never solved.
/// Each check returns an empty string when the input is fine, else one line saying what is
/// wrong. Limits are the named constants of tolerances.h (sv::tol::kMax...).
#include <string>
#include <vector>

#include "shadowvol/model.h"
#include "shadowvol/normal_field.h"

namespace sv {

/// A surface: pole count nu·nv, clamped knot vectors (non-decreasing, finite, interior
/// multiplicity ≤ degree), degrees in [1, tol::kMaxDegree], a domain wider than
/// tol::kMinDomainWidth, knots and coordinates within tol::kMaxCoordinate, weights > 0 with
/// max/min ≤ tol::kMaxWeightRatio.
std::string surfaceProblem(const BSplineSurface& s);

/// A curve (pcurve or 3D edge curve): the same checks as for a surface, on one knot vector.
template <int Dim>
std::string curveProblem(const BSplineCurve<Dim>& c);

/// A light: finite, within tol::kMaxCoordinate; a direction must not be zero.
std::string lightProblem(const Light& light);

/// One face of a model: its surface, and its loops' co-edges (indices in range, belonging to
/// this face, valid pcurves).
std::string faceProblem(const Face& face, const Model& model);

/// A model's structure: every face's surface, every index (co-edge → edge and face, loop →
/// co-edge, edge → co-edge) in range, every pcurve and edge curve valid, t0 < t1 finite on
/// every edge a face uses, and a finite, non-empty box. One line per problem ("face 3: …", 1-based), at most
/// `maxProblems` of them.
std::vector<std::string> modelProblems(const Model& model, int maxProblems = 10);

}  // namespace sv

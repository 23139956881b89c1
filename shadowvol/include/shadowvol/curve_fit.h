#pragma once
/// \file curve_fit.h
/// Least-squares B-spline fitting with end-point interpolation (NURBS Book §9.4.1), the
/// "data reduction" of the paper's section 3.1 (Lyche 1987): as few poles as meet a tolerance.
#include <vector>

#include "shadowvol/bspline_curve.h"

namespace sv {

/// Knots of degree p with n poles over the parameters t (increasing), by the averaging
/// technique (NURBS Book Eq. 9.68–9.69), so every span holds data (Schoenberg–Whitney).
std::vector<double> averagedKnots(const std::vector<double>& t, int p, int n);

/// Least-squares fit of degree p with the given knots to pts at parameters t; the first and
/// last poles interpolate the first and last points. Requires knots.size() − p − 1 ≤ pts.size().
template <int Dim>
BSplineCurve<Dim> fitLeastSquares(const std::vector<glm::vec<Dim, double>>& pts, const std::vector<double>& t, int p,
                                  const std::vector<double>& knots);

/// The same fit for any point type (e.g. homogeneous dvec4 data of a rational curve), with
/// optional per-point weights rowWeight (empty = all 1) on the squared residuals. Returns the
/// poles; the first and last interpolate the data's ends.
template <class P>
std::vector<P> fitLeastSquaresPoles(const std::vector<P>& pts, const std::vector<double>& t, int p,
                                    const std::vector<double>& knots, const std::vector<double>& rowWeight = {});

/// Cumulative chord-length parameters of pts, scaled to [0, 1].
template <int Dim>
std::vector<double> chordParams(const std::vector<glm::vec<Dim, double>>& pts);

}  // namespace sv

#pragma once
/// \file glm_occt.h
/// The one place where OpenCASCADE points and vectors meet GLM (private to the bridge).
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec.hxx>
#include <gp_Vec2d.hxx>

#include <glm/glm.hpp>

namespace sv::occ::detail {

inline glm::dvec3 toGlm(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
inline glm::dvec3 toGlm(const gp_Vec& v) { return {v.X(), v.Y(), v.Z()}; }
inline glm::dvec2 toGlm(const gp_Pnt2d& p) { return {p.X(), p.Y()}; }
inline glm::dvec2 toGlm(const gp_Vec2d& v) { return {v.X(), v.Y()}; }

inline gp_Pnt toPnt(const glm::dvec3& p) { return gp_Pnt(p.x, p.y, p.z); }
inline gp_Vec toVec(const glm::dvec3& v) { return gp_Vec(v.x, v.y, v.z); }
inline gp_Pnt2d toPnt2d(const glm::dvec2& p) { return gp_Pnt2d(p.x, p.y); }

}  // namespace sv::occ::detail

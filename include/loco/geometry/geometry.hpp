// All of loco/geometry: exact predicates, Delaunay triangulation (dimension 0..3), walking point location and the
// triangulation's verifier.
#ifndef LOCO_GEOMETRY_GEOMETRY_HPP
#define LOCO_GEOMETRY_GEOMETRY_HPP
#include <loco/geometry/location.hpp>
#include <loco/geometry/predicates.hpp>
#include <loco/geometry/triangulation.hpp>
#include <loco/geometry/verify.hpp>
#endif

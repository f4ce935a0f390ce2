// One-tetrahedron complexes for the cell-frame tests (test_cell_frames.cpp and its contracted twin).
#ifndef LOCO_TESTS_GEOMETRY_CELL_FRAME_FIXTURE_HPP
#define LOCO_TESTS_GEOMETRY_CELL_FRAME_FIXTURE_HPP

#include <loco/geometry/detail/cell_complex.hpp>
#include <loco/geometry/predicates.hpp>

#include <array>
#include <utility>

namespace loco_test {

// A complex holding the one tetrahedron (a, b, c, d), positively oriented (swapping a and b if needed).
inline loco::geometry::detail::cell_complex frame_tetra(std::array<double, 3> a, std::array<double, 3> b,
                                                        const std::array<double, 3>& c, const std::array<double, 3>& d) {
    namespace gd = loco::geometry::detail;
    if (loco::geometry::orient3d(a, b, c, d) < 0) std::swap(a, b);
    gd::cell_complex cx;
    cx.pts = {a, b, c, d};
    cx.pts3 = cx.pts;
    cx.input_of_vertex = {0, 1, 2, 3};
    cx.cells.push_back(gd::cell{{0, 1, 2, 3}, {-1, -1, -1, -1}});
    cx.finite = 1;
    return cx;
}

}  // namespace loco_test

#endif

// The answer of triangulation::locate (triangulation.hpp): the cell holding a query, or the nearest point of the
// hull when the query is outside it, with barycentric weights.
#ifndef LOCO_GEOMETRY_LOCATION_HPP
#define LOCO_GEOMETRY_LOCATION_HPP

#include <array>
#include <cstdint>

namespace loco::geometry {

enum class locate_status : std::uint8_t { inside, clamped, rejected };  // rejected = non-finite query, nothing changed

inline const char* to_string(locate_status s) noexcept {
    return s == locate_status::inside ? "inside" : (s == locate_status::clamped ? "clamped" : "rejected");
}

template <class Scalar>
struct location {
    int cell = -1;                                 // finite cell id: pass back as the next query's hint; -1 = none
    std::array<int, 4> vertices{{-1, -1, -1, -1}};  // INPUT point indices of the cell (dimension()+1 used, rest -1)
    std::array<Scalar, 4> weights{};               // barycentric weights, each in [0,1], sum 1 (0 for unused slots)
    std::array<Scalar, 3> point{};                 // the point the weights reconstruct: the query if inside, else
                                                   // the nearest hull point
    locate_status status = locate_status::rejected;
    int steps = 0;                                 // walk steps taken (diagnostics)
};

}  // namespace loco::geometry

#endif

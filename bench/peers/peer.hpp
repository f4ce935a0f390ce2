// The interface both sides of the peer benchmark implement, each in its own translation unit (loco_peer.cpp,
// cgal_peer.cpp): the timed loops live behind it, so a query costs no virtual call, and CGAL's headers are compiled
// once per flag set. Points and queries are double triples; a peer keeps the triangulation of its last build().
#ifndef LOCO_BENCH_PEERS_PEER_HPP
#define LOCO_BENCH_PEERS_PEER_HPP

#include <array>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <time.h>

namespace loco_peers {

using point3 = std::array<double, 3>;

// CPU seconds of the calling thread (POSIX CLOCK_THREAD_CPUTIME_ID; steady_clock where it is missing): time taken
// from the benchmark by other processes on a loaded machine is not counted, as in Google Benchmark's CPU time.
inline double thread_seconds() noexcept {
#ifdef CLOCK_THREAD_CPUTIME_ID
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
#else
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
#endif
}

// One location, for the cross-check (not timed): the cell's input point indices (sorted) and their weights.
struct located {
    bool inside = false;
    std::array<int, 4> vertices{{-1, -1, -1, -1}};
    std::array<double, 4> weights{};
};

class peer {
public:
    virtual ~peer() = default;
    virtual std::string name() const = 0;     // "loco", "CGAL 5.5.1"
    virtual std::string details() const = 0;  // what is measured, in a few words
    // Builds the Delaunay triangulation of pts `times` times in a row (the last one is kept); returns the CPU
    // seconds (thread_seconds) per build.
    virtual double build(const std::vector<point3>& pts, int times) = 0;
    virtual std::size_t cell_count() const = 0;
    virtual located locate_one(const point3& q) const = 0;
    // Locates every query of qs, in order, `passes` times and computes its barycentric weights; hinted: starting from
    // the previous query's cell, else from the peer's own default start. Returns CPU nanoseconds per query; adds a sum
    // of the weights to `sink` (the work cannot be optimised away).
    virtual double locate(const std::vector<point3>& qs, bool hinted, int passes, double& sink) const = 0;
};

std::unique_ptr<peer> make_loco_peer();
std::unique_ptr<peer> make_cgal_peer();

}  // namespace loco_peers

#endif

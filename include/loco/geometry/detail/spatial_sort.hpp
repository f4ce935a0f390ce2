// Insertion order of a Delaunay build (private to loco::geometry): BRIO rounds (Amenta, Choi, Rote, "Incremental
// constructions con BRIO", 2003), each in Hilbert-curve order, so that consecutive insertions are near each other
// (short walks, cache-friendly cells) while each round stays a random sample of the points (bounded expected
// cavity sizes). Also the stable radix sort used for large key sorts.
#ifndef LOCO_GEOMETRY_DETAIL_SPATIAL_SORT_HPP
#define LOCO_GEOMETRY_DETAIL_SPATIAL_SORT_HPP

#include <loco/core/rng.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace loco::geometry::detail {

// Below this many pairs std::sort is used instead of radix_sort.
constexpr std::size_t k_radix_min = 2048;

// Stable LSD radix sort of (key, value) pairs by the low key_bits bits of the key (11-bit digits; a digit that
// is the same for every key is skipped).
inline void radix_sort(std::vector<std::pair<std::uint64_t, int>>& a, int key_bits) {
    constexpr int r = 11;
    constexpr std::uint64_t mask = (std::uint64_t{1} << r) - 1;
    std::vector<std::pair<std::uint64_t, int>> tmp(a.size());
    std::vector<std::size_t> count(std::size_t{1} << r);
    for (int shift = 0; shift < key_bits; shift += r) {
        std::fill(count.begin(), count.end(), std::size_t{0});
        for (const auto& e : a) ++count[static_cast<std::size_t>((e.first >> shift) & mask)];
        if (std::find(count.begin(), count.end(), a.size()) != count.end()) continue;
        std::size_t sum = 0;
        for (auto& c : count) {
            const std::size_t t = c;
            c = sum;
            sum += t;
        }
        for (const auto& e : a) tmp[count[static_cast<std::size_t>((e.first >> shift) & mask)]++] = e;
        a.swap(tmp);
    }
}

// Hilbert index of a point quantized to `bits` <= 16 bits per axis (Skilling, "Programming the Hilbert curve",
// 2004), the inverse-undo loop written without branches.
template <int D>
inline std::uint64_t hilbert_key(std::uint32_t (&x)[D], int bits) noexcept {
    const std::uint32_t m = 1u << (bits - 1);
    for (std::uint32_t q = m; q > 1; q >>= 1) {
        const std::uint32_t p = q - 1;
        for (int i = 0; i < D; ++i) {
            // x[i] & q: x[0] ^= p; else swap the low bits of x[0] and x[i] (t = 0 when i == 0)
            const std::uint32_t set = 0u - ((x[i] & q) != 0 ? 1u : 0u);
            const std::uint32_t t = (x[0] ^ x[i]) & p & ~set;
            x[0] ^= (p & set) | t;
            x[i] ^= t;
        }
    }
    for (int i = 1; i < D; ++i) x[i] ^= x[i - 1];
    std::uint32_t t = 0;
    for (std::uint32_t q = m; q > 1; q >>= 1)
        if (x[D - 1] & q) t ^= q - 1;
    for (int i = 0; i < D; ++i) x[i] ^= t;
    std::uint64_t key = 0;
    for (int b = bits - 1; b >= 0; --b)
        for (int i = 0; i < D; ++i) key = (key << 1) | ((x[i] >> b) & 1u);
    return key;
}

constexpr int k_brio_log = 2;  // BRIO rounds grow by 2^k_brio_log

// The vertices of pts (subspace coordinates, D used) other than the D + 1 of `simplex`, in insertion order:
// vertex order when `spatial_sort` is false; fewer than 256 points: one BRIO round, a random order (cheaper here than
// a curve order, smaller cavities); else BRIO rounds in Hilbert order. Deterministic for a given seed.
template <int D>
inline std::vector<int> brio_order(const std::vector<std::array<double, 3>>& pts, const int* simplex, bool spatial_sort,
                            std::uint64_t seed) {
    const std::size_t nv = pts.size();
    std::vector<int> ord;
    ord.reserve(nv);
    for (std::size_t v = 0; v < nv; ++v) {
        bool in_simplex = false;
        for (int k = 0; k <= D; ++k) in_simplex = in_simplex || simplex[k] == static_cast<int>(v);
        if (!in_simplex) ord.push_back(static_cast<int>(v));
    }
    if (!spatial_sort || ord.size() < 2) return ord;
    if (ord.size() < 256) {
        splitmix64 rng0(seed);
        for (std::size_t i = ord.size() - 1; i > 0; --i) std::swap(ord[i], ord[rng0.below(i + 1)]);
        return ord;
    }
    // Quantization: 2^(D bits) >= 16 * points (at least 4, at most 16 bits per axis): finer keys would only order
    // points that share a cell of that lattice, which are rare and near each other anyway.
    int bits = 4;
    while (bits < 16 && (std::size_t{1} << (D * bits)) < 16 * ord.size()) ++bits;
    const double top = static_cast<double>((1u << bits) - 1);
    double lo[3], sc[3];
    for (int k = 0; k < D; ++k) {
        const std::size_t a = static_cast<std::size_t>(k);
        lo[k] = pts[0][a];
        double hi = lo[k];
        for (const auto& p : pts) lo[k] = std::min(lo[k], p[a]), hi = std::max(hi, p[a]);
        sc[k] = hi > lo[k] ? top / (hi - lo[k]) : 0.0;
    }
    // BRIO: each point joins round `level` = floor(ctz(r) / 2) of a SplitMix64 word r, i.e. with probability
    // (3/4) 4^-level, the last round (level 0) holding about 3/4 of the points, each earlier one 3/4 of the rest,
    // the first (level R, ctz capped at 2R) the rest, where R gives the first round between 64 and 256 points (rounds
    // growing by 4x rather than 2x: fewer, longer Hilbert runs); rounds are inserted from level R down to 0, each in
    // Hilbert order. One sort of (round << 48 | Hilbert key, vertex) pairs (Hilbert keys have 16 D <= 48 bits), keys
    // computed in vertex order.
    int levels = 0;
    while ((ord.size() >> (k_brio_log * levels)) >= 256) ++levels;
    splitmix64 rng(seed);
    std::vector<std::pair<std::uint64_t, int>> keyed(ord.size());
    for (std::size_t i = 0; i < ord.size(); ++i) {
        const auto& p = pts[static_cast<std::size_t>(ord[i])];
        std::uint32_t x[D];
        for (int k = 0; k < D; ++k) {
            const double t = (p[static_cast<std::size_t>(k)] - lo[k]) * sc[k];
            x[k] = static_cast<std::uint32_t>(std::min(top, std::max(0.0, t)));
        }
        int level = 0;
        if (levels > 0) {
            const std::uint64_t r = rng.next() | (std::uint64_t{1} << (k_brio_log * levels));
            int tz = 0;
            while (!((r >> tz) & 1u)) ++tz;
            level = tz / k_brio_log;
        }
        keyed[i] = {(static_cast<std::uint64_t>(levels - level) << 48) | hilbert_key<D>(x, bits), ord[i]};
    }
    if (keyed.size() < k_radix_min) std::sort(keyed.begin(), keyed.end());
    else radix_sort(keyed, 48 + 6);  // ties stay in vertex order, as std::sort of the pairs would leave them
    for (std::size_t i = 0; i < keyed.size(); ++i) ord[i] = keyed[i].second;
    return ord;
}

}  // namespace loco::geometry::detail

#endif

// Frequency-domain blending (paper eqs. 5-6, DESIGN.md §3-4): the blended period T_d = sum_i w_i T_i and the fused
// evaluation pose = sum_i w_i C_i . basis(phi) over the structure-of-arrays tables of a motion_library.
// One sin/cos pair per call (the harmonics by the angle-addition recurrence), then 4 * (2K+1) * stride multiply-adds
// in blocks of motion_library::k_lane columns held in registers. noexcept, no allocation, deterministic.
// Buffers: `out` is caller-owned, at least lib.stride() scalars; the library is only read.
#ifndef LOCO_RUNTIME_BLEND_HPP
#define LOCO_RUNTIME_BLEND_HPP

#include <loco/core/scalar_traits.hpp>
#include <loco/core/span.hpp>
#include <loco/core/strict_fp.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/signal/fourier_series.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>

namespace loco {

// Up to four samples and their weights (the vertices of one control-space cell). Entries past `count` are unused.
template <class Scalar>
struct blend_weights {
    int count = 0;
    std::array<int, 4> samples{{0, 0, 0, 0}};
    std::array<Scalar, 4> weights{{0, 0, 0, 0}};
};

// T_d = sum_i w_i T_i (seconds).
template <class Scalar>
Scalar blended_period(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b) noexcept {
    Scalar t = 0;
    const auto periods = lib.periods();
    for (int i = 0; i < b.count; ++i)
        t += b.weights[static_cast<std::size_t>(i)] * periods[static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)])];
    return t;
}

// Registered phase u = sum_i w_i warp_i(phi) of the blend at time phase phi in [0, 1) (motion_library.hpp, keytime
// registration), in [0, 1). Returns phi itself when the library has no warp (motion_library::registered() false).
// At most 4 scans of max_warp_knots + 1 segments; noexcept, no allocation.
template <class Scalar>
Scalar blended_registered_phase(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b, Scalar phi) noexcept {
    if (!lib.registered()) return phi;
    Scalar u = 0;
    for (int i = 0; i < b.count && i < 4; ++i)
        u += b.weights[static_cast<std::size_t>(i)] * lib.warp(static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)]), phi);
    if (!(u >= Scalar(0))) u = Scalar(0);  // also NaN
    if (!(u < Scalar(1))) u = std::nextafter(Scalar(1), Scalar(0));
    return u;
}

// The samples of a blend that evaluate_blend reads (those with w_i != 0): their tables, the basis, and the gains
// w_i basis_r (computed once per call rather than once per lane group).
template <class Scalar>
struct blend_terms {
    const Scalar* tables[4];  // motion_library::coefficients of each used sample: rows x stride, row-major
    int count = 0;
    std::size_t rows = 0, stride = 0;
    Scalar basis[2 * max_harmonics + 1];
    Scalar gains[4][2 * max_harmonics + 1];  // gains[i][r] = w_i basis[r]: the factor of row r of tables[i]
};

// Four lane blocks of evaluate_blend's main loop from column j0: out[j] = sum over (i, r) of (w_i basis_r) C_i[r][j],
// one chain per column in the order of i then r. The four accumulators are named locals rather than an array
// indexed in a loop: g++ -O2 does not unroll such a loop completely and then keeps the array in memory (a load and
// a store around every add).
template <class Scalar>
EIGEN_ALWAYS_INLINE void blend_group4(const blend_terms<Scalar>& t, std::size_t j0, Scalar* out) noexcept {
    constexpr std::size_t lane = motion_library<Scalar>::k_lane;
    using block = Eigen::Matrix<Scalar, static_cast<int>(lane), 1>;
    using cmap = Eigen::Map<const block>;
    block a0 = block::Zero(), a1 = block::Zero(), a2 = block::Zero(), a3 = block::Zero();
    for (int i = 0; i < t.count; ++i) {
        const Scalar* gain = t.gains[i];
        const Scalar* p = t.tables[i] + j0;
        for (std::size_t r = 0; r < t.rows; ++r, p += t.stride) {
            const Scalar g = gain[r];
            a0.noalias() += g * cmap(p);
            a1.noalias() += g * cmap(p + lane);
            a2.noalias() += g * cmap(p + 2 * lane);
            a3.noalias() += g * cmap(p + 3 * lane);
        }
    }
    Eigen::Map<block>(out + j0) = a0;
    Eigen::Map<block>(out + j0 + lane) = a1;
    Eigen::Map<block>(out + j0 + 2 * lane) = a2;
    Eigen::Map<block>(out + j0 + 3 * lane) = a3;
}

// One lane block from column j0 (the columns after the groups of four): the same sum with four chains over the
// rows of each sample (row r in chain r mod 4).
template <class Scalar>
EIGEN_ALWAYS_INLINE void blend_block(const blend_terms<Scalar>& t, std::size_t j0, Scalar* out) noexcept {
    constexpr std::size_t lane = motion_library<Scalar>::k_lane;
    using block = Eigen::Matrix<Scalar, static_cast<int>(lane), 1>;
    using cmap = Eigen::Map<const block>;
    const std::size_t s = t.stride;
    block a0 = block::Zero(), a1 = block::Zero(), a2 = block::Zero(), a3 = block::Zero();
    for (int i = 0; i < t.count; ++i) {
        const Scalar* gain = t.gains[i];
        const Scalar* p = t.tables[i] + j0;
        std::size_t r = 0;
        for (; r + 4 <= t.rows; r += 4, p += 4 * s) {
            a0.noalias() += gain[r] * cmap(p);
            a1.noalias() += gain[r + 1] * cmap(p + s);
            a2.noalias() += gain[r + 2] * cmap(p + 2 * s);
            a3.noalias() += gain[r + 3] * cmap(p + 3 * s);
        }
        for (; r < t.rows; ++r, p += s) a0.noalias() += gain[r] * cmap(p);
    }
    Eigen::Map<block>(out + j0) = (a0 + a1) + (a2 + a3);
}

// out[j] = sum_i w_i sum_r C_i[r][j] basis_r(phi) for j < lib.stride(); phi is the phase the series are written in
// (the registered phase of a registered library: blended_registered_phase). `out` holds lib.stride() scalars.
// `columns` (rounded up to whole lanes, at most stride) limits the evaluation to the first columns, e.g. 6 for the
// root residual only; those come out bit-identical to a full evaluation's.
template <class Scalar>
void evaluate_blend(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b, Scalar phi, Scalar* out,
                    std::size_t columns = static_cast<std::size_t>(-1)) noexcept {
    constexpr std::size_t lane = motion_library<Scalar>::k_lane;  // `end` is a whole number of lanes
    const int k = lib.harmonics() < max_harmonics ? lib.harmonics() : max_harmonics;
    blend_terms<Scalar> t;
    t.rows = 2 * static_cast<std::size_t>(k) + 1;
    t.stride = lib.stride();
    const std::size_t stride = t.stride;
    const std::size_t end = columns >= stride ? stride : (columns + lane - 1) / lane * lane;
    // The harmonics by the angle-addition recurrence of signal/fourier_series.hpp (one sin/cos pair); row 0 of the
    // library's tables already holds a0/2, so its basis entry is 1 rather than 1/2.
    fourier_basis(phi, static_cast<std::size_t>(k), span<Scalar>(t.basis, t.rows));
    t.basis[0] = Scalar(1);
    for (int i = 0; i < b.count && i < 4; ++i) {
        const Scalar w = b.weights[static_cast<std::size_t>(i)];
        if (w == Scalar(0)) continue;
        t.tables[t.count] = lib.coefficients(static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)]));
        using row = Eigen::Array<Scalar, Eigen::Dynamic, 1>;  // gains[count][r] = w basis[r], r < rows (in packets)
        Eigen::Map<row>(t.gains[t.count], static_cast<Eigen::Index>(t.rows)) =
            w * Eigen::Map<const row>(t.basis, static_cast<Eigen::Index>(t.rows));
        ++t.count;
    }
    // Columns [0, main_end) in groups of 4 lane blocks held in registers (fixed-size Eigen vectors: explicit SIMD
    // packets at any -O level), accumulating (w_i basis_r) * C_i[r] over every (sample, row) pair: 4 (2K+1)
    // multiply-adds per column, four independent accumulator chains so the adds' latency overlaps; the lane blocks
    // after them with four chains each. The split depends on the stride alone, not on `columns`, and a group that
    // `end` cuts is computed whole by the same loop: a partial evaluation (the root residual of controller::advance)
    // runs the very instructions of the full one on its columns, so it gives their bits with any compiler flags
    // (with -march=native a separately compiled shorter group was contracted into multiply-adds differently).
    const std::size_t main_end = stride / (4 * lane) * (4 * lane);
    std::size_t j0 = 0;
    for (; j0 < end && j0 + 4 * lane <= main_end; j0 += 4 * lane) blend_group4(t, j0, out);
    for (; j0 < end; j0 += lane) blend_block(t, j0, out);
}

// sum_i w_i trend_i[j] for the drifting channels only (lib.drifting_channels()), added times dphi into acc[j]
// (dphi: the step's advance of the phase the series are written in, whole cycles included).
template <class Scalar>
void accumulate_trend(const motion_library<Scalar>& lib, const blend_weights<Scalar>& b, Scalar dphi, Scalar* acc) noexcept {
    for (int j : lib.drifting_channels()) {
        Scalar t = 0;
        for (int i = 0; i < b.count; ++i)
            t += b.weights[static_cast<std::size_t>(i)] *
                 lib.trends(static_cast<std::size_t>(b.samples[static_cast<std::size_t>(i)]))[static_cast<std::size_t>(j)];
        acc[static_cast<std::size_t>(j)] += t * dphi;
    }
}

}  // namespace loco

#endif

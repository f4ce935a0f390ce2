// Lane vectors of the foot lock's fast path (runtime/detail/foot_lock_fast.hpp): GNU vector types (g++, clang) of
// the target's register width, element-wise IEEE arithmetic. ?: on them is a blend (both sides are computed), so
// the fast path's lane loops are vector code on SSE2, AVX2 and AVX-512 targets at -O2 as well. Values are held in
// locals and passed by reference only (a vector passed or returned by value would depend on the target's ABI,
// -Wpsabi). LOCO_LANE_VECTORS is defined when they are available (g++ and clang, unless LOCO_NO_LANE_VECTORS);
// without them the foot lock runs its scalar reference path.
#ifndef LOCO_RUNTIME_DETAIL_LANE_VECTORS_HPP
#define LOCO_RUNTIME_DETAIL_LANE_VECTORS_HPP

#if defined(__GNUC__) && !defined(LOCO_NO_LANE_VECTORS)
#define LOCO_LANE_VECTORS 1

#include <Eigen/Core>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace loco {
namespace detail {

// Blocks of the target's vector width (32 bytes with AVX: 8 float or 4 double lanes; else 16 bytes: SSE2, NEON; a
// block wider than the registers would be split element-wise by g++); a lane block of trig_lanes scalars is one or
// more of them.
#if defined(__AVX__)
constexpr std::size_t lane_bytes = 32;
#else
constexpr std::size_t lane_bytes = 16;
#endif
// Double with AVX-512: a row of trig_lanes doubles is one 64-byte register (half the instructions of two 32-byte
// blocks); float rows of 8 lanes are one 32-byte block already.
#if defined(__AVX512F__)
constexpr std::size_t lane_bytes_double = 64;
#else
constexpr std::size_t lane_bytes_double = lane_bytes;
#endif
template <class Scalar>
struct lane_block;
template <>
struct lane_block<float> {
    typedef float type __attribute__((vector_size(lane_bytes)));
    typedef std::int32_t bits __attribute__((vector_size(lane_bytes)));
    static constexpr std::size_t width = lane_bytes / sizeof(float);
};
template <>
struct lane_block<double> {
    typedef double type __attribute__((vector_size(lane_bytes_double)));
    typedef std::int64_t bits __attribute__((vector_size(lane_bytes_double)));
    static constexpr std::size_t width = lane_bytes_double / sizeof(double);
};
#if defined(__AVX512F__) && (defined(__clang__) || __GNUC__ >= 12)
// Float with AVX-512: two 8-lane float blocks side by side in one 64-byte register (wide_block), for the foot
// lock's sin/cos batch of three rows (rows 0 and 1 in one): the same lane-wise arithmetic in two thirds of the
// instructions (float lane blocks stay 8 lanes, the rows' width).
#define LOCO_WIDE_FLOAT 1
typedef float wide_block __attribute__((vector_size(64)));
#endif
// Helpers take and give lane blocks by reference only (a vector passed or returned by value would depend on the
// target's ABI, -Wpsabi).
template <class V, class Scalar>
EIGEN_ALWAYS_INLINE void lane_load(V& v, const Scalar* p) noexcept {
    std::memcpy(&v, p, sizeof(V));
}
template <class V, class Scalar>
EIGEN_ALWAYS_INLINE void lane_store(Scalar* p, const V& v) noexcept {
    std::memcpy(p, &v, sizeof(V));
}
// The lane helpers below take any GNU vector V of Scalar (a lane block, or float's 16-lane wide_block).
// r = |v| by clearing the sign bits (as std::abs).
template <class Scalar, class V>
EIGEN_ALWAYS_INLINE void lane_abs(V& r, const V& v) noexcept {
    using B = decltype(V{} < V{});
    const V zero{};
    const B sign = (B)(-zero);  // -0: only the sign bits set
    r = (V)((B)v & ~sign);
}
// Whether any lane of a mask (of a lane block, or a wide_block) is set.
template <class Scalar, class B>
EIGEN_ALWAYS_INLINE bool lane_any(const B& m) noexcept {
#if defined(__AVX__)
    if constexpr (sizeof(B) == 32) return _mm256_testz_si256((__m256i)m, (__m256i)m) == 0;
#endif
#if defined(__AVX512F__)
    if constexpr (sizeof(B) == 64) return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0;
#endif
#if defined(__SSE4_1__)
    if constexpr (sizeof(B) == 16) return _mm_testz_si128((__m128i)m, (__m128i)m) == 0;
#endif
    std::uint64_t w[sizeof(B) / sizeof(std::uint64_t)];
    std::memcpy(w, &m, sizeof(B));
    std::uint64_t any = 0;
    for (const std::uint64_t u : w) any |= u;
    return any != 0;
}

// The two legs side by side (the foot lock's paired path): lane 0 the left leg, lane 1 the right one, in a 16-byte vector (float: lanes 2 and 3 repeat 0 and 1, so that every lane holds a leg's value).
template <class Scalar>
struct leg_pair;
template <>
struct leg_pair<float> {
    typedef float type __attribute__((vector_size(16)));
};
template <>
struct leg_pair<double> {
    typedef double type __attribute__((vector_size(16)));
};
template <class Scalar>
using pair_v = typename leg_pair<Scalar>::type;
template <class Scalar>
using pair_mask = decltype(pair_v<Scalar>{} < pair_v<Scalar>{});
// v = (p[0], p[1]) in lanes 0 and 1 (and repeated).
// One load: float, the 8 bytes of p[0], p[1] as one double broadcast to both halves (movddup); double, 16 bytes.
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_load(pair_v<Scalar>& v, const Scalar* p) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float)) {
        typedef double two_double __attribute__((vector_size(16)));
        double t;
        std::memcpy(&t, p, sizeof(double));
        const two_double b = {t, t};
        std::memcpy(&v, &b, sizeof(v));
    } else {
        std::memcpy(&v, p, sizeof(v));
    }
}
// v = (a, b), built in registers (two scalars just stored and read back as one vector would stall the load).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_load(pair_v<Scalar>& v, Scalar a, Scalar b) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float))
        v = pair_v<Scalar>{a, b, a, b};
    else
        v = pair_v<Scalar>{a, b};
}
// x read with a load of its own: the compiler may not merge it with its neighbours into one wider load (which, over
// fields just written one by one, would wait for those stores to reach the cache instead of taking their values).
template <class T>
EIGEN_ALWAYS_INLINE T separate_load(const T& x) noexcept {
    return *static_cast<const volatile T*>(&x);
}
// v = (x, x).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_splat(pair_v<Scalar>& v, Scalar x) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float))
        v = pair_v<Scalar>{x, x, x, x};
    else
        v = pair_v<Scalar>{x, x};
}
// v = the pair_width scalars at p (a table stored with its lanes already repeated).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_load_full(pair_v<Scalar>& v, const Scalar* p) noexcept {
    std::memcpy(&v, p, sizeof(v));
}
// r = sqrt(v) lane-wise (correctly rounded, as std::sqrt).
template <class Scalar>
EIGEN_ALWAYS_INLINE void pair_sqrt(pair_v<Scalar>& r, const pair_v<Scalar>& v) noexcept {
#if defined(__SSE2__)
    if constexpr (sizeof(Scalar) == sizeof(float))
        r = (pair_v<Scalar>)_mm_sqrt_ps((__m128)v);
    else
        r = (pair_v<Scalar>)_mm_sqrt_pd((__m128d)v);
#else
    pair_load<Scalar>(r, std::sqrt(v[0]), std::sqrt(v[1]));
#endif
}
// Whether lane 0 or 1 of a mask is set (float: lanes 2 and 3, the repeats, are not looked at unless AllLanes: they
// then hold a second matrix's lanes, euler_args_packed).
template <class Scalar, bool AllLanes = false>
EIGEN_ALWAYS_INLINE bool pair_any(const pair_mask<Scalar>& m) noexcept {
#if defined(__SSE4_1__)
    if constexpr (sizeof(Scalar) == sizeof(float) && !AllLanes) {
        const __m128i low = _mm_set_epi32(0, 0, -1, -1);
        return _mm_testz_si128((__m128i)m, low) == 0;
    } else {
        return _mm_testz_si128((__m128i)m, (__m128i)m) == 0;
    }
#else
    if constexpr (AllLanes && sizeof(Scalar) == sizeof(float)) return (m[0] | m[1] | m[2] | m[3]) != 0;
    return (m[0] | m[1]) != 0;
#endif
}
#if defined(__AVX__) && (defined(__clang__) || __GNUC__ >= 12)
// One matrix column of both legs in one register, lanes (row 0 left, row 0 right, row 1 left, row 1 right, row 2
// left, row 2 right, -, -), for foot_lock_fast::col_fk: float with AVX (32 bytes), double with AVX-512 (64 bytes).
#define LOCO_COL_FK 1
template <class Scalar>
struct col_block;
template <>
struct col_block<float> {
    typedef float type __attribute__((vector_size(32)));
    static constexpr bool available = true;
};
template <>
struct col_block<double> {
    typedef double type __attribute__((vector_size(64)));
#if defined(__AVX512F__) && defined(__AVX512DQ__)
    static constexpr bool available = true;
#else
    static constexpr bool available = false;  // two registers (or no 128-bit broadcast): no gain over the pairs
#endif
};
// v = (p[0], p[1]) in every pair of lanes: a cosine or sine of both legs from the sin/cos batch, or an offset
// component of both legs from a pair_width table (whose first two lanes are left, right).
// One broadcast load (vbroadcastsd, vbroadcastf64x2: no shuffle).
template <class Scalar>
EIGEN_ALWAYS_INLINE void col_broadcast(typename col_block<Scalar>::type& v, const Scalar* p) noexcept {
    if constexpr (sizeof(Scalar) == sizeof(float)) {
        v = (typename col_block<Scalar>::type)_mm256_broadcast_sd(reinterpret_cast<const double*>(p));
    } else {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
        v = (typename col_block<Scalar>::type)_mm512_maskz_broadcast_f64x2(0xff, _mm_loadu_pd(reinterpret_cast<const double*>(p)));
#else
        v = typename col_block<Scalar>::type{} + p[0];  // not used (col_block<double>::available is false)
#endif
    }
}
#endif

}  // namespace detail
}  // namespace loco

#endif
#endif

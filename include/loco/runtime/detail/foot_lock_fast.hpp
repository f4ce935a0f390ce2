// The foot lock's fast per-frame path (runtime/foot_lock.hpp runs it where lane vectors exist, LOCO_LANE_VECTORS;
// its scalar reference path is the specification this path is tested against, tests/runtime/test_foot_lock*.cpp).
// What it computes, per frame, is the reference's: the world rotations and positions of both legs' chains, then
// after the lock's state machine the two-bone IK and the new Euler angles of hip, knee and ankle. How:
//   - the sines and cosines of the chains' rotation channels in one batch (detail::fast_sincos, lane_sincos), laid
//     out as the Euler batch's rows (lane 2 joint + leg) and, without joints above the hip, built in registers;
//   - when both legs have the same chain (paired()), their forward kinematics and IK side by side in the two lanes
//     of a 16-byte vector (detail::pair_v; column-wise with AVX), the same operations in the same order as one leg
//     at a time; a frame in which a solving leg meets a degenerate case of the IK takes the per-leg path;
//   - the IK deltas as rotation matrices from two vectors (detail/foot_lock_ik.hpp), and the nine Euler angles of
//     both legs as one lane batch of polynomial atan2 (detail/foot_lock_euler.hpp);
//   - the stance test on a flat table of the library's stance intervals (both feet in the lanes of a vector).
#ifndef LOCO_RUNTIME_DETAIL_FOOT_LOCK_FAST_HPP
#define LOCO_RUNTIME_DETAIL_FOOT_LOCK_FAST_HPP

#include <loco/runtime/detail/lane_vectors.hpp>

#if defined(LOCO_LANE_VECTORS)

#include <loco/core/scalar_traits.hpp>
#include <loco/runtime/blend.hpp>
#include <loco/runtime/detail/foot_lock_euler.hpp>
#include <loco/runtime/detail/foot_lock_ik.hpp>
#include <loco/runtime/detail/lane_math.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

namespace loco {
namespace detail {

// Points: the foot lock's leg_points (hip, knee, ankle, toe, heel: vec3 each); MaxChain: joints from the root to the
// ankle at most.
template <class Scalar, class Points, int MaxChain>
class foot_lock_fast {
public:
    using vec3 = typename scalar_traits<Scalar>::vec3;
    using mat3 = typename scalar_traits<Scalar>::mat3;
    using leg_points = Points;
    static constexpr int max_chain = MaxChain;

private:
    struct chain_joint : foot_chain_joint<Scalar> {
        // Where rotation channel i of this joint of leg si sits in the sin/cos batch: lane + lane_stride i + si
        // (assign_lanes(): hip, knee, ankle and one joint above the hip in the rows of the Euler batch, others after
        // them).
        std::size_t lane = 0, lane_stride = 0;
    };
    struct leg {
        std::array<chain_joint, max_chain> joints{};
        int count = 0;
        int hip = 0, knee = 0, ankle = 0;  // indices into joints
        vec3 toe_offset = vec3::Zero();
        int toe_position_dof[3] = {-1, -1, -1};
        vec3 heel_offset = vec3::Zero();
        bool fixed_lengths = true;          // thigh and shin have no position channels: lengths below
        two_bone_lengths<Scalar> lengths;   // |knee offset|, |ankle offset| (m)
    };

    static constexpr std::size_t lanes_up(std::size_t n) noexcept {
        return (n + detail::trig_lanes - 1) / detail::trig_lanes * detail::trig_lanes;
    }
    // The sin/cos batch of a frame, both legs' chain rotation channels: rows q = 0, 1, 2 of detail::euler_slot lanes,
    // in which joint slot k (0 hip, 1 knee, 2 ankle, 3 the first joint above the hip with rotation channels) of leg si
    // is lane 2 k + si, the Euler batch's own layout (so that its animated angles, sines and cosines are read in
    // place); further joints above the hip after the rows, three angles of both legs interleaved (6 lanes each).
    static constexpr std::size_t row_lanes = 3 * detail::euler_slot;
    static constexpr std::size_t max_lanes = lanes_up(row_lanes + 6 * (max_chain - 5));
    static_assert(detail::euler_slot >= 8, "four joint slots of two legs in a row of the Euler batch");

    // Per-leg work of one frame.
    struct leg_frame {
        mat3 R[max_chain];
        vec3 P[max_chain];
        leg_points p;
        bool active = false;  // locked or releasing at the start of the frame, or about to lock
        bool solve = false;   // IK and channel write this frame
    };

    // ---- The paired path: both legs in the two lanes of detail::pair_v (lane 0 left, lane 1 right) ---------------
    // The same operations in the same order as the per-leg path (chain_fk_fast + points, detail::lock_leg_ik,
    // leg_euler_args), lane-wise: bit-identical results where the compiler contracts no multiply-add (tested).
    using pv = detail::pair_v<Scalar>;
    using pmask = detail::pair_mask<Scalar>;
    // What the IK and the new local rotations read: the world rotations of the hip's parent, hip, knee and ankle (q =
    // 0 to 3), the world positions of hip, knee, ankle, toe and heel point (j = 0 to 4), both legs, in the layout of
    // col_fk: column c of rotation q in R[q][c], lanes (row 0 left, row 0 right, row 1 left, row 1 right, row 2 left,
    // row 2 right, -, -), position j in P[j] likewise (x, y, z for the rows). rot() and pos() load one entry's pair.
    struct pair_frame {
        alignas(64) Scalar R[4][3][8];
        alignas(64) Scalar P[5][8];
        void rot(pv& v, int q, int e) const noexcept { detail::pair_load<Scalar>(v, &R[q][e / 3][2 * (e % 3)]); }
        void pos(pv& v, int j, int i) const noexcept { detail::pair_load<Scalar>(v, &P[j][2 * i]); }
        // Float: (rotation q0's entry e, rotation q1's entry e) in lanes (0, 1), (2, 3), two 8-byte loads.
        void rot_pair(pv& v, int q0, int q1, int e) const noexcept {
            static_assert(sizeof(Scalar) == sizeof(float), "float's four-lane pairs");
            std::memcpy(&v, &R[q0][e / 3][2 * (e % 3)], 2 * sizeof(Scalar));
            std::memcpy(reinterpret_cast<char*>(&v) + 2 * sizeof(Scalar), &R[q1][e / 3][2 * (e % 3)], 2 * sizeof(Scalar));
        }
        void set_rot(int q, const pv* m) noexcept {
            for (int e = 0; e < 9; ++e) std::memcpy(&R[q][e / 3][2 * (e % 3)], &m[e], 2 * sizeof(Scalar));
        }
        void set_pos(int j, const pv* p) noexcept {
            for (int i = 0; i < 3; ++i) std::memcpy(&P[j][2 * i], &p[i], 2 * sizeof(Scalar));
        }
    };

public:
    // A frame's work, held by the caller: per leg (leg_frame: its chain's world rotations and positions, its points
    // p), the sin/cos batch, the paired path's lanes (pair_frame).
    using leg_frame_type = leg_frame;
    using pair_frame_type = pair_frame;
    struct batch {  // the channels of the batch, their sines and cosines (cache-line aligned lane rows)
        alignas(64) Scalar ang[max_lanes];
        alignas(64) Scalar sn[max_lanes];
        alignas(64) Scalar cs[max_lanes];
    };
    using lengths = two_bone_lengths<Scalar>;

    // From the legs create() found (Leg: the foot lock's chain description, the same fields as leg above, without
    // the lane layout) and the library (its stance intervals); threshold: options.contact_threshold.
    template <class Leg>
    void build(const std::array<Leg, 2>& legs, const motion_library<Scalar>& lib, Scalar threshold,
               const std::vector<char>& steady) {
        m_threshold = threshold;
        m_stance_steady.assign(std::max<std::size_t>(lib.sample_count(), 1), 0);
        for (std::size_t i = 0; i < steady.size() && i < lib.sample_count(); ++i) m_stance_steady[i] = steady[i];
        for (std::size_t si = 0; si < 2; ++si) {
            const Leg& from = legs[si];
            leg& L = m_legs[si];
            L.count = from.count;
            L.hip = from.hip;
            L.knee = from.knee;
            L.ankle = from.ankle;
            L.toe_offset = from.toe_offset;
            L.heel_offset = from.heel_offset;
            L.fixed_lengths = from.fixed_lengths;
            for (int a = 0; a < 3; ++a) L.toe_position_dof[a] = from.toe_position_dof[a];
            for (std::size_t k = 0; k < static_cast<std::size_t>(from.count); ++k)
                static_cast<foot_chain_joint<Scalar>&>(L.joints[k]) = from.joints[k];
            L.lengths = two_bone_lengths<Scalar>::from_squares(L.joints[static_cast<std::size_t>(L.knee)].offset.squaredNorm(),
                                                               L.joints[static_cast<std::size_t>(L.ankle)].offset.squaredNorm());
        }
        assign_lanes();
        m_paired = pairable();
        {
            const leg& L = m_legs[0];
            const int o = L.joints[static_cast<std::size_t>(L.hip)].order_code;
            m_leg_order = L.joints[static_cast<std::size_t>(L.knee)].order_code == o &&
                                  L.joints[static_cast<std::size_t>(L.ankle)].order_code == o
                              ? o
                              : -1;
        }
        if (m_paired)
            for (std::size_t si = 0; si < 2; ++si) {
                const leg& L = m_legs[si];
                for (int k = 0; k < L.count; ++k)
                    for (int a = 0; a < 3; ++a)
                        for (std::size_t l = si; l < pair_width; l += 2)
                            m_pair_offset[static_cast<std::size_t>(k)][a][l] = L.joints[static_cast<std::size_t>(k)].offset[a];
                for (int a = 0; a < 3; ++a) {
                    for (std::size_t l = si; l < pair_width; l += 2) {
                        m_pair_toe[a][l] = L.toe_offset[a];
                        m_pair_heel[a][l] = L.heel_offset[a];
                    }
                }
                for (std::size_t l = si; l < pair_width; l += 2) {
                    m_pair_len[0][l] = L.lengths.l1;
                    m_pair_len[1][l] = L.lengths.l2;
                    m_pair_len[2][l] = L.lengths.l1s;
                    m_pair_len[3][l] = L.lengths.l2s;
                    m_pair_len[4][l] = std::abs(L.lengths.l1 - L.lengths.l2);
                    m_pair_len[5][l] = Scalar(1) / L.lengths.l1s;  // rotation_between's 1 / nn, as it computes it
                    m_pair_len[6][l] = Scalar(1) / L.lengths.l2s;
                }
            }
        std::size_t slots = 1;
        for (std::size_t i = 0; i < lib.sample_count(); ++i)
            for (const auto& foot : lib.sample(i).contacts) slots = std::max(slots, foot.size());
        m_stance_slots = slots;
        m_stance_rows = lib.sample_count();
        // At least one row (stance_lanes reads row 0 for a missing sample); unused slots stay empty ([2, 2)).
        constexpr std::size_t pw = pair_width;
        m_stance_pairs.assign(std::max<std::size_t>(lib.sample_count(), 1) * 2 * pw * slots, Scalar(2));
        for (std::size_t i = 0; i < lib.sample_count(); ++i)
            for (std::size_t f = 0; f < 2; ++f)
                for (std::size_t k = 0; k < lib.sample(i).contacts[f].size(); ++k) {
                    const phase_interval<Scalar>& iv = lib.sample(i).contacts[f][k];
                    for (std::size_t l = f; l < pw; l += 2) {
                        m_stance_pairs[(i * slots + k) * 2 * pw + l] = iv.start;
                        m_stance_pairs[(i * slots + k) * 2 * pw + pw + l] = iv.end;
                    }
                }
    }

    // Thigh and shin lengths of leg si (m), measured on its points p where position channels change them.
    EIGEN_ALWAYS_INLINE lengths leg_lengths(std::size_t si, const leg_points& p) const noexcept {
        const leg& L = m_legs[si];
        return L.fixed_lengths ? L.lengths
                               : two_bone_lengths<Scalar>::from_squares((p.knee - p.hip).squaredNorm(),
                                                                        (p.ankle - p.knee).squaredNorm());
    }

    // Whether both legs have the same chain structure (the paired path).
    bool paired() const noexcept { return m_paired; }

    // loco::gait_stance() of both feet, the same sums in the same order: both feet side by side (lane 0 left, 1
    // right), four samples always (a missing, invalid or steady one with weight 0, its row 0 read), no branch; a
    // weight not counted adds +0, which leaves every sum as gait_stance's (the sums start at +0).
    void stance_both(const blend_weights<Scalar>& b, Scalar phi, bool* stance) const noexcept {
        if (m_stance_slots == 1)
            stance_lanes<1>(b, phi, stance);
        else
            stance_lanes<0>(b, phi, stance);
    }

    // The frame's sin/cos batch (both legs, active or not) and forward kinematics: of both legs on the paired path
    // (unless PerLeg), else of the active ones; their points in lf[si].p. Returns whether the frame is on the paired
    // path.
    template <bool PerLeg>
    EIGEN_ALWAYS_INLINE bool forward(leg_frame (&lf)[2], batch& bt, pair_frame& pf, const root_transform<Scalar>& root,
                                     const Scalar* ch, const int (&active)[2]) const noexcept {
        lf[0].active = active[0] != 0;
        lf[1].active = active[1] != 0;
        const bool paired = !PerLeg && m_paired;
        Scalar* ang = bt.ang;
        Scalar* sn = bt.sn;
        Scalar* cs = bt.cs;
        if (!batch_in_registers(ch, ang, sn, cs)) sincos_batch(ch, ang, sn, cs);
        const mat3 root_rotation = detail::quaternion_matrix(root.rotation);
        if (paired) {
            pair_fk(root_rotation, root.position, cs, sn, pf);
            for (std::size_t si = 0; si < 2; ++si) pair_points(pf, si, lf[si].p);
        }
        if (!paired) fk_legs(lf, root_rotation, root.position, ch, cs, sn);
        return paired;
    }

    // The IK of the legs that solve (d: their ankle corrections x, y, z, reach: their ankle targets' limit from the
    // hip), their new local rotations of hip, knee and ankle (A^T B each) -> the atan2 arguments of their Euler
    // angles, one joint lane each (lane 2 joint + leg), with the animated angles (the first rows of the sin/cos
    // batch) as the branch reference, one batch for both legs; the new angles written to ch. Returns whether the IK
    // ran side by side (the paired path; not when PairedFallback, which takes the per-leg IK after the paired
    // forward kinematics).
    template <bool PairedFallback>
    EIGEN_ALWAYS_INLINE bool solve(leg_frame (&lf)[2], const batch& bt, const pair_frame& pf, bool paired,
                                   const int (&solve)[2], const Scalar (&d)[2][3], const Scalar (&reach)[2],
                                   const lengths (&len)[2], Scalar* ch) const noexcept {
        constexpr std::size_t L8 = detail::euler_slot;
        const Scalar* ang = bt.ang;
        const Scalar* sn = bt.sn;
        const Scalar* cs = bt.cs;
        lf[0].solve = solve[0] != 0;
        lf[1].solve = solve[1] != 0;
        Scalar out[3 * L8];
        bool solved = false;
        if (paired) {
            const bool solve_pair[2] = {lf[0].solve, lf[1].solve};
            detail::pair_euler_args<Scalar> e;
            solved = !PairedFallback && pair_solve(pf, d, reach, solve_pair, e);
            if (solved) {
                // The Euler batch from the pairs in registers (its rows built by shuffles, not read back from
                // scalar stores), the animated angles from the sin/cos batch.
                using LV = typename detail::lane_block<Scalar>::type;
                constexpr std::size_t W = detail::lane_block<Scalar>::width, B = L8 / W;
                LV ry[3][B], rx[3][B];
                for (std::size_t q = 0; q < 3; ++q) {
#if defined(__clang__) || __GNUC__ >= 12
                    if constexpr (sizeof(Scalar) == sizeof(float)) {
                        if (e.packed) {
                            detail::packed_row<Scalar>(e.y[0][q], e.y[2][q], ry[q]);
                            detail::packed_row<Scalar>(e.x[0][q], e.x[2][q], rx[q]);
                            continue;
                        }
                    }
#endif
                    detail::pair_row<Scalar>(e.y[0][q], e.y[1][q], e.y[2][q], ry[q]);
                    detail::pair_row<Scalar>(e.x[0][q], e.x[1][q], e.x[2][q], rx[q]);
                }
                for (std::size_t o = 0; o < B; ++o) {
                    LV yy[3], xx[3], nn[3], ss[3], cc[3], oo[3];
                    for (std::size_t q = 0; q < 3; ++q) {
                        yy[q] = ry[q][o];
                        xx[q] = rx[q][o];
                        detail::lane_load(nn[q], ang + q * L8 + o * W);
                        detail::lane_load(ss[q], sn + q * L8 + o * W);
                        detail::lane_load(cc[q], cs + q * L8 + o * W);
                    }
                    detail::euler_nearest_block<Scalar>(yy, xx, nn, ss, cc, oo);
#if defined(__clang__) || __GNUC__ >= 12
                    if constexpr (B == 1) {
                        if (m_leg_base[0] >= 0 && m_leg_base[1] >= 0) {  // the new angles from registers (else through `out`)
                            if (lf[0].solve) detail::write_leg_row<Scalar, 0>(oo, ch + m_leg_base[0]);
                            if (lf[1].solve) detail::write_leg_row<Scalar, 1>(oo, ch + m_leg_base[1]);
                            return true;
                        }
                    }
#endif
                    for (std::size_t q = 0; q < 3; ++q) detail::lane_store(out + q * L8 + o * W, oo[q]);
                }
            } else {
                for (std::size_t si = 0; si < 2; ++si)
                    if (lf[si].solve) unpair(pf, si, lf[si]);
            }
        }
        if (!solved) solve_legs(lf, d, reach, len, ang, sn, cs, out);
        for (std::size_t si = 0; si < 2; ++si) {
            if (!lf[si].solve) continue;
            for (std::size_t j = 0; j < 9; ++j) ch[static_cast<std::size_t>(m_main_dof[si][j])] = out[(j % 3) * L8 + 2 * (j / 3) + si];
        }
        return solved;
    }

private:
    // chain_joint::lane of every joint, m_main_dof, the pre-hip gather list and the batch size.
    void assign_lanes() noexcept {
        std::size_t lanes = row_lanes;
        m_extra_count = 0;
        for (std::size_t si = 0; si < 2; ++si) {
            leg& L = m_legs[si];
            std::size_t extra = 0;
            bool slot3 = false;
            for (int k = 1; k < L.count; ++k) {
                chain_joint& c = L.joints[static_cast<std::size_t>(k)];
                if (k >= L.hip) {
                    c.lane = 2 * static_cast<std::size_t>(k - L.hip);
                    c.lane_stride = detail::euler_slot;
                    for (std::size_t q = 0; q < 3; ++q)
                        m_main_dof[si][3 * static_cast<std::size_t>(k - L.hip) + q] = c.dof[q];
                    continue;
                }
                if (c.rotations == 0) continue;
                if (!slot3) {
                    c.lane = 6;
                    c.lane_stride = detail::euler_slot;
                    slot3 = true;
                } else {
                    c.lane = row_lanes + 6 * extra++;
                    c.lane_stride = 2;
                }
                for (int i = 0; i < c.rotations; ++i) {
                    m_extra_lane[m_extra_count] = c.lane + c.lane_stride * static_cast<std::size_t>(i) + si;
                    m_extra_dof[m_extra_count++] = c.dof[i];
                }
            }
            lanes = std::max(lanes, row_lanes + 6 * extra);
        }
        m_angle_lanes = lanes_up(lanes);
        m_leg_base[0] = m_leg_base[1] = -1;
        for (std::size_t si = 0; si < 2; ++si) {
            bool contiguous = m_main_dof[si][0] >= 0;
            for (std::size_t j = 1; j < 9; ++j) contiguous = contiguous && m_main_dof[si][j] == m_main_dof[si][0] + static_cast<int>(j);
            if (contiguous) m_leg_base[si] = m_main_dof[si][0];
        }
    }

    // The condition for the paired path (m_paired).
    bool pairable() const noexcept {
        const leg& a = m_legs[0];
        const leg& b = m_legs[1];
        if (a.count != b.count || !a.fixed_lengths || !b.fixed_lengths) return false;
        for (int k = 1; k < a.count; ++k) {
            const chain_joint& x = a.joints[static_cast<std::size_t>(k)];
            const chain_joint& y = b.joints[static_cast<std::size_t>(k)];
            if (x.has_position || y.has_position || x.rotations != y.rotations) return false;
            for (int i = 0; i < x.rotations; ++i)
                if (x.axis[i] != y.axis[i]) return false;
        }
        const Scalar tiny = scalar_traits<Scalar>::length_tolerance();
        for (const leg* L : {&a, &b}) {
            for (int i = 0; i < 3; ++i)
                if (L->toe_position_dof[i] >= 0) return false;
            if (!(L->lengths.l1 > tiny) || !(L->lengths.l2 > tiny) || !std::isfinite(L->lengths.l1s + L->lengths.l2s))
                return false;
        }
        return true;
    }

    static vec3 local_translation(const chain_joint& c, const Scalar* ch) noexcept {
        vec3 t = c.offset;
        for (int a = 0; a < 3; ++a)
            if (c.position_dof[a] >= 0) t[a] = ch[static_cast<std::size_t>(c.position_dof[a])];
        return t;
    }
    static vec3 toe_translation(const leg& L, const Scalar* ch) noexcept {
        vec3 t = L.toe_offset;
        for (int a = 0; a < 3; ++a)
            if (L.toe_position_dof[a] >= 0) t[a] = ch[static_cast<std::size_t>(L.toe_position_dof[a])];
        return t;
    }
    leg_points points(const leg& L, const Scalar* ch, const mat3* R, const vec3* P) const noexcept {
        leg_points p;
        p.hip = P[L.hip];
        p.knee = P[L.knee];
        p.ankle = P[L.ankle];
        p.toe = P[L.ankle] + detail::mv3(R[L.ankle], toe_translation(L, ch));
        p.heel = P[L.ankle] + detail::mv3(R[L.ankle], L.heel_offset);
        return p;
    }


    // stance_both with lane vectors; Slots: m_stance_slots when known at compile time, 0 for any.
    template <std::size_t Slots>
    void stance_lanes(const blend_weights<Scalar>& b, Scalar phi, bool* stance) const noexcept {
        using V = detail::pair_v<Scalar>;
        using M = detail::pair_mask<Scalar>;
        const std::size_t n = m_stance_rows, slots = Slots ? Slots : m_stance_slots;
        V ph;
        detail::pair_splat<Scalar>(ph, phi);
        V sum{};
        Scalar total = 0;  // the weight on stepping samples
        for (std::size_t k = 0; k < 4; ++k) {
            const int sample = b.samples[k];
            bool ok = (static_cast<int>(k) < b.count) & (static_cast<std::size_t>(sample) < n);  // sample >= 0 too
            ok = ok && !m_stance_steady[ok ? static_cast<std::size_t>(sample) : 0];
            V w;
            detail::pair_splat<Scalar>(w, ok ? b.weights[k] : Scalar(0));
            total += ok ? b.weights[k] : Scalar(0);
            constexpr std::size_t pw = pair_width;
            const Scalar* iv = m_stance_pairs.data() + (ok ? static_cast<std::size_t>(sample) : 0) * 2 * pw * slots;
            M in{};
            for (std::size_t q = 0; q < slots; ++q) {
                V s, e;
                detail::pair_load_full<Scalar>(s, iv + 2 * pw * q);
                detail::pair_load_full<Scalar>(e, iv + 2 * pw * q + pw);
                const M ge = ph >= s, lt = ph < e, ordered = s <= e;  // phase_interval::contains, lane-wise
                in |= (ordered & ge & lt) | (~ordered & (ge | lt));
            }
            sum += in ? w : V{};
        }
        const bool stands = !(total >= gait_weight_min<Scalar>);
        stance[0] = stands || sum[0] >= m_threshold * total;
        stance[1] = stands || sum[1] >= m_threshold * total;
    }

    // R <- R R_axis(angle) from the angle's cosine and sine (post_rotate_axis of skeleton/kinematics.hpp), with the
    // two mixed columns known at compile time.
    // On a local copy m (column-major, 9 scalars) that the compiler keeps in registers.
    // T: Scalar, or detail::pair_v (both legs, the paired path).
    template <int Axis, class T>
    EIGEN_ALWAYS_INLINE static void post_rotate_fixed(T* m, const T& c, const T& s) noexcept {
        constexpr int i = (Axis + 1) % 3, k = (Axis + 2) % 3;
        for (int e = 0; e < 3; ++e) {
            const T a = m[3 * i + e], b = m[3 * k + e];
            m[3 * i + e] = c * a + s * b;
            m[3 * k + e] = c * b - s * a;
        }
    }
    template <int A, int B, int C, class T>
    EIGEN_ALWAYS_INLINE static void post_rotate3(T* m, const T* c, const T* s) noexcept {
        post_rotate_fixed<A>(m, c[0], s[0]);
        post_rotate_fixed<B>(m, c[1], s[1]);
        post_rotate_fixed<C>(m, c[2], s[2]);
    }
    // m <- m R_c: joint c's elementary rotations from their cosines co and sines si (one switch on the axis order).
    template <class T>
    EIGEN_ALWAYS_INLINE static void rotate_joint(const chain_joint& c, T* m, const T* co, const T* si) noexcept {
        switch (c.order_code) {
            case 5: post_rotate3<0, 1, 2>(m, co, si); break;
            case 7: post_rotate3<0, 2, 1>(m, co, si); break;
            case 11: post_rotate3<1, 0, 2>(m, co, si); break;
            case 15: post_rotate3<1, 2, 0>(m, co, si); break;
            case 19: post_rotate3<2, 0, 1>(m, co, si); break;
            case 21: post_rotate3<2, 1, 0>(m, co, si); break;
            default:
                for (int i = 0; i < c.rotations; ++i) {
                    if (c.axis[i] == 0)
                        post_rotate_fixed<0>(m, co[i], si[i]);
                    else if (c.axis[i] == 1)
                        post_rotate_fixed<1>(m, co[i], si[i]);
                    else
                        post_rotate_fixed<2>(m, co[i], si[i]);
                }
        }
    }
    // chain_fk of leg si from the cosines and sines of the sin/cos batch (cs, sn; chain_joint::lane): the world
    // rotation is carried in nine local scalars (registers) from joint to joint, each joint's three elementary
    // rotations applied with their axes known at compile time (one switch on the joint's axis order).
    void chain_fk_fast(const leg& L, std::size_t si, const mat3& r0, const vec3& p0, const Scalar* ch, const Scalar* cs,
                       const Scalar* sn, mat3* R, vec3* P) const noexcept {
        Scalar m[9];
        for (int e = 0; e < 9; ++e) m[e] = r0.data()[e];
        Scalar px = p0.x(), py = p0.y(), pz = p0.z();
        R[0] = r0;
        P[0] = p0;
        for (int k = 1; k < L.count; ++k) {
            const chain_joint& c = L.joints[static_cast<std::size_t>(k)];
            const vec3 t = c.has_position ? local_translation(c, ch) : c.offset;
            px += m[0] * t.x() + m[3] * t.y() + m[6] * t.z();
            py += m[1] * t.x() + m[4] * t.y() + m[7] * t.z();
            pz += m[2] * t.x() + m[5] * t.y() + m[8] * t.z();
            Scalar co[3] = {1, 1, 1}, sv[3] = {0, 0, 0};
            for (int i = 0; i < c.rotations; ++i) {
                const std::size_t at = c.lane + c.lane_stride * static_cast<std::size_t>(i) + si;
                co[i] = cs[at];
                sv[i] = sn[at];
            }
            rotate_joint(c, m, co, sv);
            for (int e = 0; e < 9; ++e) R[k].data()[e] = m[e];
            P[k] = vec3(px, py, pz);
        }
    }

    // The sin/cos batch when it is the rows alone (no joint above the hip with rotation channels): its lane blocks
    // built in registers from the channels (no scalar stores read back as vectors), the same arithmetic as

    // detail::fast_sincos. Returns false, having computed nothing that is used, where it does not apply (or with an
    // angle outside fast_sincos' range: the caller's batch then takes the C library for that block, as always).
    bool batch_in_registers(const Scalar* ch, Scalar* ang, Scalar* sn, Scalar* cs) const noexcept {
        if (m_extra_count != 0) return false;
        using LV = typename detail::lane_block<Scalar>::type;
        using LB = typename detail::lane_block<Scalar>::bits;
        constexpr std::size_t W = detail::lane_block<Scalar>::width, L8 = detail::euler_slot;
        // (Scalar loads, lane inserts: the step has just written the channels with scalar stores, which a wider
        // load would wait for.)
        LV v[row_lanes / W];
        for (std::size_t o = 0; o < row_lanes; o += W) {
            LV x{};  // lanes 6 and 7 of a row: no joint (slot 3 is empty)
            for (std::size_t l = 0; l < W; ++l) {
                const std::size_t lane = o + l, j = lane % L8, q = lane / L8;
                if (j < 6) x[l] = ch[static_cast<std::size_t>(m_main_dof[j & 1][3 * (j >> 1) + q])];
            }
            v[o / W] = x;
        }
        LB out{};
        for (std::size_t o = 0; o < row_lanes; o += W) {
            LV a;
            detail::lane_abs<Scalar>(a, v[o / W]);
            out |= ~(a <= Scalar(detail::fast_trig_limit));
        }
        for (std::size_t o = 0; o < row_lanes; o += W) detail::lane_store(ang + o, v[o / W]);
        if (detail::lane_any<Scalar>(out)) return false;
#if defined(LOCO_WIDE_FLOAT)
        if constexpr (sizeof(Scalar) == sizeof(float) && W == 8 && row_lanes == 24) {  // rows 0, 1 in one wide_block
            const detail::wide_block w01 =
                __builtin_shufflevector(v[0], v[1], 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
            detail::wide_block s01, c01;
            detail::lane_sincos<Scalar>(w01, s01, c01);
            detail::lane_store(sn, s01);
            detail::lane_store(cs, c01);
            LV so, co;
            detail::lane_sincos<Scalar>(v[2], so, co);
            detail::lane_store(sn + 16, so);
            detail::lane_store(cs + 16, co);
            return true;
        }
#endif
        for (std::size_t o = 0; o < row_lanes; o += W) {
            LV so, co;
            detail::lane_sincos<Scalar>(v[o / W], so, co);
            detail::lane_store(sn + o, so);
            detail::lane_store(cs + o, co);
        }
        return true;
    }

    // The frame's parts off the paired path, out of line so that the paired frame's code stays compact: the sin/cos
    // batch through memory (joints above the hip with rotation channels, or an angle out of batch_in_registers'
    // range), the per-leg forward kinematics and the per-leg IK, Euler arguments and batch.
    EIGEN_DONT_INLINE void sincos_batch(const Scalar* ch, Scalar* ang, Scalar* sn, Scalar* cs) const noexcept {
        constexpr std::size_t L8 = detail::euler_slot;
        for (std::size_t i = 0; i < m_angle_lanes; ++i) ang[i] = Scalar(0);
        for (std::size_t si = 0; si < 2; ++si)
            for (std::size_t j = 0; j < 9; ++j)
                ang[(j % 3) * L8 + 2 * (j / 3) + si] = ch[static_cast<std::size_t>(m_main_dof[si][j])];
        for (std::size_t e = 0; e < m_extra_count; ++e) ang[m_extra_lane[e]] = ch[static_cast<std::size_t>(m_extra_dof[e])];
        detail::fast_sincos<Scalar>(ang, sn, cs, m_angle_lanes);
    }
    EIGEN_DONT_INLINE void fk_legs(leg_frame* lf, const mat3& r0, const vec3& p0, const Scalar* ch, const Scalar* cs,
                                   const Scalar* sn) const noexcept {
        for (std::size_t si = 0; si < 2; ++si) {
            leg_frame& w = lf[si];
            if (!w.active) continue;
            const leg& L = m_legs[si];
            chain_fk_fast(L, si, r0, p0, ch, cs, sn, w.R, w.P);
            w.p = points(L, ch, w.R, w.P);
        }
    }
    EIGEN_DONT_INLINE void solve_legs(const leg_frame* lf, const Scalar (&d)[2][3], const Scalar (&reach)[2],
                                      const detail::two_bone_lengths<Scalar> (&len)[2], const Scalar* ang,
                                      const Scalar* sn, const Scalar* cs, Scalar* out) const noexcept {
        constexpr std::size_t L8 = detail::euler_slot;
        Scalar ey[3 * L8], ex[3 * L8];
        for (std::size_t i = 0; i < 3 * L8; ++i) {
            ey[i] = Scalar(0);
            ex[i] = Scalar(1);
        }
        detail::two_bone_rotations<Scalar> iks[2];
        for (std::size_t si = 0; si < 2; ++si)
            if (lf[si].solve) {
                const leg_points& p = lf[si].p;
                iks[si] = detail::lock_leg_ik<Scalar>(p.hip, p.knee, p.ankle, p.toe, d[si], reach[si], len[si]);
            }
        for (std::size_t si = 0; si < 2; ++si)
            if (lf[si].solve) leg_euler_args(m_legs[si], lf[si].R, iks[si], si, ey, ex);
        detail::euler_nearest_batch<Scalar>(ey, ex, ang, sn, cs, out);
    }

    // The atan2 arguments of the new local rotations of hip, knee and ankle of leg si into lanes 2 k + si.
    static void leg_euler_args(const leg& L, const mat3* R, const detail::two_bone_rotations<Scalar>& ik, std::size_t si,
                               Scalar* ey, Scalar* ex) noexcept {
        const mat3 thigh = detail::mul3(ik.root_delta, R[L.hip]);
        const mat3 tk = detail::mul3(ik.root_delta, R[L.knee]);
        mat3 shin;
        for (int j = 0; j < 3; ++j) shin.col(j) = ik.apply_mid(vec3(tk.col(j)));
        const mat3* a3[3] = {&R[L.hip - 1], &thigh, &shin};
        const mat3* b3[3] = {&thigh, &shin, &R[L.ankle]};
        const int idx[3] = {L.hip, L.knee, L.ankle};
        for (std::size_t k = 0; k < 3; ++k)
            detail::euler_args<Scalar>(L.joints[static_cast<std::size_t>(idx[k])].order_code, *a3[k], *b3[k], ey, ex,
                                       2 * k + si);
    }

    // chain_fk_fast and points() of both legs (the same axis orders, offsets side by side: m_pair_offset): the joints
    // above the hip one by one, then hip, knee and ankle unrolled, their shared axis order (m_leg_order) a template
    // argument where they have one (no switch per joint).
    void pair_fk(const mat3& r0, const vec3& p0, const Scalar* cs, const Scalar* sn, pair_frame& w) const noexcept {
        if (m_leg_order < 0) {
            pair_fk_order<-1>(r0, p0, cs, sn, w);
            return;
        }
        detail::with_axis_order(m_leg_order, [&](auto i, auto j, auto k) {  // a Tait-Bryan code (create())
            pair_fk_order<9 * decltype(i)::value + 3 * decltype(j)::value + decltype(k)::value>(r0, p0, cs, sn, w);
        });
    }
    // Order: the order code of hip, knee and ankle, or -1 (each joint's own, rotate_joint).
    template <int Order>
    void pair_fk_order(const mat3& r0, const vec3& p0, const Scalar* cs, const Scalar* sn, pair_frame& w) const noexcept {
        const leg& L = m_legs[0];
#if defined(LOCO_COL_FK)
        if constexpr (Order >= 0 && detail::col_block<Scalar>::available) {
            if (L.hip == 1) {
                col_fk<Order>(r0, p0, cs, sn, w);
                return;
            }
        }
#endif
        pv m[9], p[3];
        for (int e = 0; e < 9; ++e) detail::pair_splat<Scalar>(m[e], r0.data()[e]);
        for (int i = 0; i < 3; ++i) detail::pair_splat<Scalar>(p[i], p0[i]);
        const auto H = static_cast<std::size_t>(L.hip);
        if (H > 1) pair_above_hip(cs, sn, m, p);
        w.set_rot(0, m);
        for (std::size_t j = 0; j < 3; ++j) {
            pair_joint<Order>(H + j, cs, sn, m, p);
            w.set_rot(static_cast<int>(j) + 1, m);
            w.set_pos(static_cast<int>(j), p);
        }
        pv t[3], o[3], q[3];
        for (std::size_t i = 0; i < 3; ++i) detail::pair_load_full<Scalar>(t[i], m_pair_toe[i]);
        detail::pair_mv<Scalar>(m, t, o);
        for (std::size_t i = 0; i < 3; ++i) q[i] = p[i] + o[i];
        w.set_pos(3, q);
        for (std::size_t i = 0; i < 3; ++i) detail::pair_load_full<Scalar>(t[i], m_pair_heel[i]);
        detail::pair_mv<Scalar>(m, t, o);
        for (std::size_t i = 0; i < 3; ++i) q[i] = p[i] + o[i];
        w.set_pos(4, q);
    }
#if defined(LOCO_COL_FK)
    // pair_fk_order for a chain whose hip is the root's child, both legs in the lanes of col_block vectors, one matrix
    // column (three rows of two legs) in each: an elementary rotation is two multiplies and two multiply-adds on
    // two columns instead of twelve on the six pairs it changes, the same lane-wise arithmetic (pair_joint,
    // post_rotate_fixed); the columns and positions stored as they are (pair_frame's layout).
    template <int Order>
    void col_fk(const mat3& r0, const vec3& p0, const Scalar* cs, const Scalar* sn, pair_frame& w) const noexcept {
        using C = typename detail::col_block<Scalar>::type;
        const std::size_t H = static_cast<std::size_t>(m_legs[0].hip);
        const Scalar* R = r0.data();
        C col[3], pos, t[3], co[3], si[3];
        for (int j = 0; j < 3; ++j)
            col[j] = C{R[3 * j], R[3 * j], R[3 * j + 1], R[3 * j + 1], R[3 * j + 2], R[3 * j + 2], 0, 0};
        pos = C{p0[0], p0[0], p0[1], p0[1], p0[2], p0[2], 0, 0};
        for (int j = 0; j < 3; ++j) detail::lane_store(w.R[0][j], col[j]);
        for (std::size_t j = 0; j < 3; ++j) {
            const chain_joint& c = m_legs[0].joints[H + j];
            for (std::size_t a = 0; a < 3; ++a) detail::col_broadcast<Scalar>(t[a], m_pair_offset[H + j][a]);
            pos += col[0] * t[0] + col[1] * t[1] + col[2] * t[2];
            for (std::size_t i = 0; i < 3; ++i) {
                detail::col_broadcast<Scalar>(co[i], cs + c.lane + c.lane_stride * i);
                detail::col_broadcast<Scalar>(si[i], sn + c.lane + c.lane_stride * i);
            }
            col_rotate<Order / 9>(col, co[0], si[0]);
            col_rotate<Order / 3 % 3>(col, co[1], si[1]);
            col_rotate<Order % 3>(col, co[2], si[2]);
            for (std::size_t q = 0; q < 3; ++q) detail::lane_store(w.R[j + 1][q], col[q]);
            detail::lane_store(w.P[j], pos);
        }
        for (std::size_t a = 0; a < 3; ++a) detail::col_broadcast<Scalar>(t[a], m_pair_toe[a]);
        detail::lane_store(w.P[3], C(pos + (col[0] * t[0] + col[1] * t[1] + col[2] * t[2])));
        for (std::size_t a = 0; a < 3; ++a) detail::col_broadcast<Scalar>(t[a], m_pair_heel[a]);
        detail::lane_store(w.P[4], C(pos + (col[0] * t[0] + col[1] * t[1] + col[2] * t[2])));
    }
    // post_rotate_fixed on columns: m <- m R_axis(angle), columns (Axis + 1) % 3 and (Axis + 2) % 3 mixed.
    template <int Axis, class C>
    EIGEN_ALWAYS_INLINE static void col_rotate(C* m, const C& c, const C& s) noexcept {
        constexpr int i = (Axis + 1) % 3, k = (Axis + 2) % 3;
        const C a = m[i], b = m[k];
        m[i] = c * a + s * b;
        m[k] = c * b - s * a;
    }
#endif
    // The joints between the root and the hip (not inlined: the usual chain has none).
    EIGEN_DONT_INLINE void pair_above_hip(const Scalar* cs, const Scalar* sn, pv* m, pv* p) const noexcept {
        const auto H = static_cast<std::size_t>(m_legs[0].hip);
        for (std::size_t k = 1; k < H; ++k) pair_joint<-1>(k, cs, sn, m, p);
    }
    // Chain joint k of both legs: p += m offset, m <- m R_k (Order: its order code, or -1: rotate_joint).
    template <int Order>
    EIGEN_ALWAYS_INLINE void pair_joint(std::size_t k, const Scalar* cs, const Scalar* sn, pv* m, pv* p) const noexcept {
        const chain_joint& c = m_legs[0].joints[k];
        pv t[3];
        for (std::size_t i = 0; i < 3; ++i) detail::pair_load_full<Scalar>(t[i], m_pair_offset[k][i]);
        p[0] += m[0] * t[0] + m[3] * t[1] + m[6] * t[2];
        p[1] += m[1] * t[0] + m[4] * t[1] + m[7] * t[2];
        p[2] += m[2] * t[0] + m[5] * t[1] + m[8] * t[2];
        if constexpr (Order >= 0) {
            pv co[3], si[3];
            for (std::size_t i = 0; i < 3; ++i) {
                detail::pair_load<Scalar>(co[i], cs + c.lane + c.lane_stride * i);
                detail::pair_load<Scalar>(si[i], sn + c.lane + c.lane_stride * i);
            }
            post_rotate3<Order / 9, Order / 3 % 3, Order % 3>(m, co, si);
        } else {
            pv co[3] = {pv{} + Scalar(1), pv{} + Scalar(1), pv{} + Scalar(1)}, si[3] = {pv{}, pv{}, pv{}};
            for (int i = 0; i < c.rotations; ++i) {
                detail::pair_load<Scalar>(co[i], cs + c.lane + c.lane_stride * static_cast<std::size_t>(i));
                detail::pair_load<Scalar>(si[i], sn + c.lane + c.lane_stride * static_cast<std::size_t>(i));
            }
            rotate_joint(c, m, co, si);
        }
    }
    static void pair_points(const pair_frame& w, std::size_t si, leg_points& p) noexcept {
        for (int i = 0; i < 3; ++i) {
            const std::size_t l = 2 * static_cast<std::size_t>(i) + si;
            p.hip[i] = w.P[0][l];
            p.knee[i] = w.P[1][l];
            p.ankle[i] = w.P[2][l];
            p.toe[i] = w.P[3][l];
            p.heel[i] = w.P[4][l];
        }
    }
    // Leg si of the pair as the per-leg path's frame (its fallback): the rotations leg_euler_args reads.
    void unpair(const pair_frame& w, std::size_t si, leg_frame& f) const noexcept {
        const int first = m_legs[0].hip - 1;
        for (std::size_t q = 0; q < 4; ++q)
            for (int e = 0; e < 9; ++e)
                f.R[static_cast<std::size_t>(first) + q].data()[e] = w.R[q][e / 3][2 * static_cast<std::size_t>(e % 3) + si];
    }
    // detail::lock_leg_ik and leg_euler_args of both legs (d: update_state's corrections, zero for a leg that does not
    // solve; its lanes are computed and not used).
    // Returns false, having written nothing that is used, when a solving leg meets a degenerate case of
    // place_two_bone (no bend plane) or rotation_between (opposite directions): the caller then takes the per-leg
    // path. (build() admitted the pair only with bone lengths above place_two_bone's tolerance.)
    EIGEN_ALWAYS_INLINE bool pair_solve(const pair_frame& w, const Scalar (&d)[2][3], const Scalar (&reach)[2],
                                        const bool (&solve)[2], detail::pair_euler_args<Scalar>& e) const noexcept {
        // (The rotations are loaded where they are used, not all at once: 36 pairs would not stay in registers.)
        pv hip[3], knee[3], ank[3], toe[3];
        for (int i = 0; i < 3; ++i) {
            w.pos(hip[i], 0, i);
            w.pos(knee[i], 1, i);
            w.pos(ank[i], 2, i);
            w.pos(toe[i], 3, i);
        }
        pv dx, dy, dz, rch, lens[7];
        // Float: d with a load per entry. The state machine has just written them one by one; one 16-byte load over
        // the four could not take their values from those stores and would wait for them to reach the cache. Double's
        // pairs are 16 bytes apart: plain loads.
        if constexpr (sizeof(Scalar) == sizeof(float)) {
            detail::pair_load<Scalar>(dx, detail::separate_load(d[0][0]), detail::separate_load(d[1][0]));
            detail::pair_load<Scalar>(dy, detail::separate_load(d[0][1]), detail::separate_load(d[1][1]));
            detail::pair_load<Scalar>(dz, detail::separate_load(d[0][2]), detail::separate_load(d[1][2]));
        } else {
            detail::pair_load<Scalar>(dx, d[0][0], d[1][0]);
            detail::pair_load<Scalar>(dy, d[0][1], d[1][1]);
            detail::pair_load<Scalar>(dz, d[0][2], d[1][2]);
        }
        detail::pair_load<Scalar>(rch, reach[0], reach[1]);
        for (std::size_t i = 0; i < 7; ++i) detail::pair_load_full<Scalar>(lens[i], m_pair_len[i]);
        pmask live;
        for (std::size_t l = 0; l < sizeof(pv) / sizeof(Scalar); ++l) live[l] = solve[l & 1] ? -1 : 0;
        pv D1[9];
        detail::pair_terms<Scalar> T2;
        pmask bad;
        detail::lock_leg_ik_pair<Scalar>(bad, hip, knee, ank, toe, dx, dy, dz, rch, lens, D1, T2);
        if (detail::pair_any<Scalar>(bad & live)) return false;
        // leg_euler_args.
#if defined(__clang__) || __GNUC__ >= 12
        if constexpr (sizeof(Scalar) == sizeof(float)) {
            if (m_leg_order >= 0) {
                // Float: the pair vectors' idle lanes 2, 3 carry a second matrix (the same lane-wise arithmetic):
                // C = D1 [R1 | R2] = [thigh | knee before the knee delta], S = T2 C = [* | shin], then hip and knee
                // in one euler_args call (euler_args_packed).
                pv B[9], C[9], S[9], X[9], Y[9], R3[9];
                for (int q = 0; q < 9; ++q) w.rot_pair(B[q], 1, 2, q);
                detail::pair_mul<Scalar>(D1, B, C);
                for (std::size_t j = 0; j < 3; ++j) detail::pair_between_apply<Scalar>(T2, C + 3 * j, S + 3 * j);
                for (int q = 0; q < 9; ++q) {
                    pv r0;
                    w.rot(r0, 0, q);
                    X[q] = __builtin_shufflevector(r0, C[q], 0, 1, 4, 5);
                    Y[q] = __builtin_shufflevector(C[q], S[q], 0, 1, 6, 7);
                    w.rot(R3[q], 3, q);
                }
                detail::euler_args_packed<Scalar>(m_leg_order, X, Y, S, R3, e);
                e.packed = true;
                return true;
            }
        }
#endif
        pair_euler(w, D1, T2, e);
        return true;
    }
    // pair_solve's new local rotations and Euler arguments, one joint per pair (double; float when hip, knee and
    // ankle have different axis orders), out of line: float's usual frame takes the packed path above.
    EIGEN_DONT_INLINE void pair_euler(const pair_frame& w, const pv* D1, const detail::pair_terms<Scalar>& T2,
                                      detail::pair_euler_args<Scalar>& e) const noexcept {
        const leg& L = m_legs[0];
        pv R[4][9];
        for (int q = 0; q < 4; ++q)
            for (int k = 0; k < 9; ++k) w.rot(R[q][k], q, k);
        const auto H = static_cast<std::size_t>(L.hip), K = static_cast<std::size_t>(L.knee),
                   A = static_cast<std::size_t>(L.ankle);
        pv thigh[9], shin[9], tk[9];
        detail::pair_mul<Scalar>(D1, R[1], thigh);
        detail::pair_mul<Scalar>(D1, R[2], tk);
        for (std::size_t j = 0; j < 3; ++j) detail::pair_between_apply<Scalar>(T2, tk + 3 * j, shin + 3 * j);
        if (m_leg_order >= 0) {  // one switch for the three joints
            detail::euler_args_pair3<Scalar>(m_leg_order, R[0], thigh, shin, R[3], e);
        } else {
            detail::euler_args_pair<Scalar>(L.joints[H].order_code, R[0], thigh, e.y[0], e.x[0]);
            detail::euler_args_pair<Scalar>(L.joints[K].order_code, thigh, shin, e.y[1], e.x[1]);
            detail::euler_args_pair<Scalar>(L.joints[A].order_code, shin, R[3], e.y[2], e.x[2]);
        }
    }
    // The sin/cos batch (assign_lanes): its size (a multiple of detail::trig_lanes, >= row_lanes), the DOFs of the
    // rotation channels of hip, knee and ankle of each leg ([si][3 joint + q], joint 0 hip, 1 knee, 2 ankle; also
    // where the new angles are written), and the channels of the joints above the hip (lane, DOF).
    std::size_t m_angle_lanes = row_lanes;
    int m_main_dof[2][9] = {};
    // m_main_dof[si][0] where leg si's nine channels are consecutive (m_main_dof[si][j] = base + j; the usual BVH
    // layout), else -1: the paired path then writes the new angles from registers (write_leg_row).
    int m_leg_base[2] = {-1, -1};
    std::size_t m_extra_count = 0;
    std::size_t m_extra_lane[2 * 3 * max_chain] = {};
    int m_extra_dof[2 * 3 * max_chain] = {};
    Scalar m_threshold = Scalar(0.5);  // options.contact_threshold
    std::array<leg, 2> m_legs{};
    // The library's stance intervals, flat (one contiguous block per sample, read by stance_both() every frame): per
    // sample and slot k (m_stance_slots per foot), pair_width starts (left, right repeated), then pair_width ends;
    // unused slots are empty ([2, 2) contains no phase).
    std::size_t m_stance_slots = 0;
    std::size_t m_stance_rows = 0;  // the library's sample count
    std::vector<Scalar> m_stance_pairs;
    std::vector<char> m_stance_steady;  // per sample (at least one row): loco::steady_sample, not counted
    // The paired path: both legs with the same chain (joint count, rotation axes per joint, no position
    // channels in it or at the toe, bone lengths above place_two_bone's tolerance); their constants side by side,
    // [..][0] left, [..][1] right.
    bool m_paired = false;
    int m_leg_order = -1;    // the order code shared by hip, knee and ankle (the same on both legs when paired), else -1
    // (pair_width lanes each: left, right repeated, so that one 16-byte load gives detail::pair_v.)
    static constexpr std::size_t pair_width = 16 / sizeof(Scalar);
    alignas(16) Scalar m_pair_offset[max_chain][3][pair_width] = {};  // chain joint k's offset from its parent, per axis
    alignas(16) Scalar m_pair_toe[3][pair_width] = {};
    alignas(16) Scalar m_pair_heel[3][pair_width] = {};
    // l1, l2, l1^2, l2^2, |l1 - l2| (two_bone_lengths, place_two_bone's dmin), 1 / l1^2, 1 / l2^2
    alignas(16) Scalar m_pair_len[7][pair_width] = {};
};

}  // namespace detail
}  // namespace loco

#endif
#endif

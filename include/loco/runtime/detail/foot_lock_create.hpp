// Offline set-up of loco::foot_lock (runtime/foot_lock.hpp): create(), which finds and checks the legs, and the
// samples' toe clearance table. Included at the end of foot_lock.hpp; not a header to include alone.
#ifndef LOCO_RUNTIME_DETAIL_FOOT_LOCK_CREATE_HPP
#define LOCO_RUNTIME_DETAIL_FOOT_LOCK_CREATE_HPP

#include <loco/runtime/foot_lock.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace loco {

template <class Scalar>
result<foot_lock<Scalar>> foot_lock<Scalar>::create(const motion_library<Scalar>& lib, const foot_lock_options<Scalar>& options,
                                                    const semantic_map* map) {
    const skeleton& s = lib.skeleton().hierarchy;
    if (s.joint_count() == 0)
        return make_error(error_code::invalid_argument,
                          "foot lock: the library has no skeleton hierarchy (library_skeleton::hierarchy is empty)");
    if (!(options.contact_threshold > Scalar(0) && options.contact_threshold <= Scalar(1)) ||
        !(options.release_time >= Scalar(0)) || !(options.max_correction > Scalar(0)) ||
        !(options.max_reach > Scalar(0) && options.max_reach <= Scalar(1)) || !(options.support_hysteresis >= Scalar(0)) ||
        !(options.sole_depth >= Scalar(0) && options.sole_depth < Scalar(0.2)) ||
        !(options.swing_clearance >= Scalar(0) && options.swing_clearance < Scalar(0.2)) || !(options.swing_speed > Scalar(0)) ||
        !(options.max_raise >= Scalar(0)) ||
        !(options.raise_reach >= Scalar(0) && options.raise_reach <= Scalar(1)))
        return make_error(error_code::invalid_argument,
                          "foot lock: options out of range (contact_threshold in (0, 1], release_time >= 0, "
                          "max_correction > 0, max_reach in (0, 1], support_hysteresis >= 0, sole_depth in [0, 0.2), "
                          "swing_clearance in [0, 0.2), swing_speed > 0, max_raise >= 0, raise_reach in [0, 1])");
    const semantic_map m = map ? *map : auto_semantic_map(s);
    foot_lock fl;
    fl.m_lib = &lib;
    fl.m_serial = detail::next_foot_lock_serial();
    fl.m_options = options;
    fl.m_dofs = lib.dof_count();
    // The chains start at the library's motion root (the pelvis, whose world transform the step writes), not at
    // the file's root: joints above the pelvis (carriers) are not part of a leg.
    const int root = lib.data().root_joint;
    for (int side = 0; side < 2; ++side) {
        const semantic_role roles[4] = {
            side == 0 ? semantic_role::left_hip : semantic_role::right_hip,
            side == 0 ? semantic_role::left_knee : semantic_role::right_knee,
            side == 0 ? semantic_role::left_ankle : semantic_role::right_ankle,
            side == 0 ? semantic_role::left_toe : semantic_role::right_toe};
        int j4[4];
        for (int k = 0; k < 4; ++k) {
            if (!m.has(roles[k]))
                return make_error(error_code::not_found, std::string("foot lock: no joint for the semantic role '") +
                                                             to_string(roles[k]) + "'");
            j4[k] = m.joint(roles[k]);
        }
        for (int k = 1; k < 4; ++k)
            if (s.parent(j4[k]) != j4[k - 1])
                return make_error(error_code::unsupported, "foot lock: '" + s.name(j4[k]) + "' is not a child of '" +
                                                               s.name(j4[k - 1]) + "' (two-bone leg needed)");
        for (int k = 0; k < 3; ++k) {
            if (s.rotation_count(j4[k]) != 3)
                return make_error(error_code::unsupported,
                                  "foot lock: joint '" + s.name(j4[k]) + "' needs three rotation channels");
            const int a0 = s.rotation_axis(j4[k], 0), a1 = s.rotation_axis(j4[k], 1), a2 = s.rotation_axis(j4[k], 2);
            if (a0 == a1 || a1 == a2 || a0 == a2)
                return make_error(error_code::unsupported, "foot lock: joint '" + s.name(j4[k]) +
                                                               "' needs three different rotation axes (Tait-Bryan order)");
        }
        // Path root -> ankle.
        int path[64];
        int n = 0;
        for (int j = j4[2]; j >= 0 && n < 64; j = s.parent(j)) {
            path[n++] = j;
            if (j == root) break;
        }
        if (n < 4)
            return make_error(error_code::unsupported,
                              "foot lock: the hip '" + s.name(j4[0]) + "' needs a parent joint (the pelvis)");
        if (path[n - 1] != root)
            return make_error(error_code::unsupported, "foot lock: '" + s.name(j4[2]) + "' is not below the pelvis '" +
                                                           s.name(root) + "'");
        if (n > max_chain)
            return make_error(error_code::unsupported, "foot lock: the chain from the pelvis to '" + s.name(j4[2]) +
                                                           "' is longer than " + std::to_string(max_chain) + " joints");
        leg& L = fl.m_legs[static_cast<std::size_t>(side)];
        L.count = n;
        for (int k = 0; k < n; ++k) {
            const int j = path[n - 1 - k];
            chain_joint& c = L.joints[static_cast<std::size_t>(k)];
            c.offset = s.offset(j).template cast<Scalar>();
            for (int a = 0; a < 3; ++a) {
                c.position_dof[a] = s.position_dof(j, a);
                c.has_position = c.has_position || c.position_dof[a] >= 0;
            }
            c.rotations = s.rotation_count(j);
            for (int i = 0; i < c.rotations; ++i) {
                c.axis[i] = s.rotation_axis(j, i);
                c.dof[i] = s.rotation_dof(j, i);
            }
            if (c.rotations == 3) c.order_code = 9 * c.axis[0] + 3 * c.axis[1] + c.axis[2];
        }
        L.hip = n - 3;
        L.knee = n - 2;
        L.ankle = n - 1;
        const chain_joint& kj = L.joints[static_cast<std::size_t>(L.knee)];
        const chain_joint& aj = L.joints[static_cast<std::size_t>(L.ankle)];
        L.fixed_lengths = !kj.has_position && !aj.has_position;
        L.thigh = std::sqrt(kj.offset.squaredNorm());
        L.shin = std::sqrt(aj.offset.squaredNorm());
        L.toe_offset = s.offset(j4[3]).template cast<Scalar>();
        for (int a = 0; a < 3; ++a) L.toe_position_dof[a] = s.position_dof(j4[3], a);
        L.heel_offset = heel_proxy_offset(s, j4[3], static_cast<double>(options.sole_depth)).template cast<Scalar>();
    }

    fl.m_steady.resize(lib.sample_count());
    for (std::size_t i = 0; i < lib.sample_count(); ++i) fl.m_steady[i] = steady_sample(lib.sample(i)) ? 1 : 0;
    fl.build_clearance();
#if defined(LOCO_LANE_VECTORS)
    fl.m_fast.build(fl.m_legs, lib, options.contact_threshold, fl.m_steady);
#endif
    return fl;
}

template <class Scalar>
void foot_lock<Scalar>::build_clearance() {
    using T = scalar_traits<Scalar>;
    const motion_library<Scalar>& lib = *m_lib;
    const std::size_t row = static_cast<std::size_t>(clearance_bins);
    m_clearance.assign(lib.sample_count() * 2 * row, Scalar(0));
    std::vector<Scalar> val(lib.stride(), Scalar(0)), trend(lib.stride(), Scalar(0)), dofs(lib.dof_count(), Scalar(0));
    const auto map = lib.joint_dof_map();
    const auto& bq = lib.data().base_rotation;
    const typename T::quat base(bq[0], bq[1], bq[2], bq[3]);
    Scalar z[2][clearance_bins];
    for (std::size_t i = 0; i < lib.sample_count(); ++i) {
        blend_weights<Scalar> b;
        b.count = 1;
        b.samples[0] = static_cast<int>(i);
        b.weights[0] = Scalar(1);
        std::fill(trend.begin(), trend.end(), Scalar(0));
        accumulate_trend(lib, b, Scalar(1), trend.data());
        for (int k = 0; k < clearance_bins; ++k) {
            const Scalar u = Scalar(k) / Scalar(clearance_bins);
            evaluate_blend(lib, b, u, val.data());
            for (std::size_t c = 0; c < lib.channel_count(); ++c) val[c] += trend[c] * u;
            for (std::size_t j = 0; j < map.size(); ++j) dofs[static_cast<std::size_t>(map[j])] = val[root_residual_channels + j];
            const root_transform<Scalar> root = compose_root(ground_pose<Scalar>{}, val.data(), base);
            for (int side = 0; side < 2; ++side)
                z[side][k] = foot_points(side, root, span<const Scalar>(dofs.data(), dofs.size())).toe.z();
        }
        for (std::size_t f = 0; f < 2; ++f) {
            Scalar level = std::numeric_limits<Scalar>::infinity(), lowest = level;
            for (int k = 0; k < clearance_bins; ++k) {
                const Scalar u = Scalar(k) / Scalar(clearance_bins);
                bool in = false;
                for (const auto& iv : lib.sample(i).contacts[f]) in = in || iv.contains(u);
                if (in && z[f][k] < level) level = z[f][k];
                if (z[f][k] < lowest) lowest = z[f][k];
            }
            if (!std::isfinite(level)) level = lowest;
            Scalar* c = m_clearance.data() + (i * 2 + f) * row;
            for (int k = 0; k < clearance_bins; ++k) c[k] = z[f][k] > level ? z[f][k] - level : Scalar(0);
        }
    }
}

}  // namespace loco

#endif

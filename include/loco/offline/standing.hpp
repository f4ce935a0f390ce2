// A standing sample derived from a library's walking samples, for libraries whose clips never stand still (most
// motion capture: walks start and end off camera). Offline: allocates, returns loco::result.
//
// derive_standing_sample(data) appends one sample "standing (derived)" to a motion_library_data whose samples have
// their skeleton hierarchy, semantic legs and foot contacts. The sample is a constant pose (every harmonic row 0,
// trends 0): velocities (0, 0, 0), both feet in contact for the whole cycle ([0, 1 - ulp)), the identity warp, and
// the period of its source cycles (below). Its pose:
//   sources    the slowest forward cycles: not backward, v_forward >= min_speed, |omega| <= max_turn and
//              |v_lateral| <= max_lateral (when none is that straight, the slowest forward cycles of any turn rate),
//              those at most (1 + speed_band) times the slowest one's speed, at most max_sources (a cycle and its
//              mirror have the same speed, so a mirrored library contributes pairs and the pose is symmetric);
//   upper body the sources' mean pose: every channel's DC term a0/2 (the oscillating harmonics zeroed), the root
//              residual included (pelvis offset from the shoulders, pitch, yaw and roll means);
//   legs       each leg (every DOF of the hip joint's subtree) as it is at the middle of that foot's stance (the
//              midpoint of its longest contact interval, registered phase), averaged over the sources: at
//              mid-stance the leg carries the body with the foot flat on the ground under the hip, so both legs
//              in that pose give a double support;
//   feet       then the pelvis height and each leg's hip, knee and ankle rotation channels are fitted (damped
//              Gauss-Newton, numerical Jacobian, pulled towards the mid-stance values) so that each ankle is at its
//              mid-stance height, at its mid-stance forward offset from the mid-hip point (mean of both feet),
//              half the step width to its side of the mid-hip point, and with the foot at its mid-stance world
//              orientation (toe-out kept). Step width: the hip joints' lateral spacing (the feet under the hips),
//              but at most the widest the sources' ankles are apart sideways over their cycles and at least their
//              mid-stance width (walking puts the feet near the midline; standing on it would cross the feet).
// Period: the mean period of the sources. The pose does not depend on the phase, so the period only sets how fast
// the phase runs while standing; equal to the slowest walk's, the blended period T_d stays constant while a stop
// blends the slowest walk into the standing sample, so the phase rate does not jump at a stop or a start.
// The report gives the fit: the ankle and toe height errors against their mid-stance heights, the step width, the
// torso tilt (mid-hip to mid-shoulder against the vertical) and the sources used.
#ifndef LOCO_OFFLINE_STANDING_HPP
#define LOCO_OFFLINE_STANDING_HPP

#include <loco/core/result.hpp>
#include <loco/core/span.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace loco::offline {

struct standing_options {
    double min_speed = 0.05;     // m/s: slowest v_forward of a source cycle
    double max_turn = 0.35;      // rad/s
    double max_lateral = 0.15;   // m/s
    double speed_band = 0.2;     // sources: speed <= (1 + speed_band) * the slowest one's
    std::size_t max_sources = 8;
    int iterations = 40;         // of the fit
};

struct standing_report {
    std::vector<std::string> sources;  // names of the source samples
    double period = 0;                 // s
    double step_width = 0;             // m, lateral distance between the ankles
    double hip_width = 0;              // m, lateral distance between the hip joints
    double walk_width = 0;             // m, largest lateral distance between the ankles in the source cycles
    std::array<double, 2> ankle_height_error{{0, 0}};  // m, |ankle z - its mid-stance z| (left, right)
    std::array<double, 2> toe_height_error{{0, 0}};    // m, same for the toe joints (0 without toe joints)
    double torso_tilt_deg = 0;         // mid-hip -> mid-shoulder against the vertical
};

namespace detail {

// World transforms (loco world, the walker at the origin facing +x) of every joint at or below the pelvis, for a
// library row `row` (channel_count values: residual 0..5, joints 6..). Joints above the pelvis are left identity.
struct standing_fk {
    const skeleton* sk = nullptr;
    int pelvis = 0;
    Eigen::Quaterniond base = Eigen::Quaterniond::Identity();
    std::vector<int> dof_of_channel;  // skeleton DOF of each joint channel (index c - 6)
    std::vector<char> below;          // joint is the pelvis or below it

    void operator()(const std::vector<double>& row, std::vector<Eigen::Isometry3d>& world) const {
        std::vector<double> dofs(static_cast<std::size_t>(sk->dof_count()), 0.0);
        for (std::size_t c = 0; c < dof_of_channel.size(); ++c)
            dofs[static_cast<std::size_t>(dof_of_channel[c])] = row[root_residual_channels + c];
        const span<const double> r(dofs);
        const root_transform<double> root = compose_root<double>(ground_pose<double>{}, row.data(), base);
        world.assign(static_cast<std::size_t>(sk->joint_count()), Eigen::Isometry3d::Identity());
        // Parents come before their children in a skeleton; a pass per depth level covers any order.
        std::vector<char> done(world.size(), 0);
        for (bool progress = true; progress;) {
            progress = false;
            for (int j = 0; j < sk->joint_count(); ++j) {
                const std::size_t ju = static_cast<std::size_t>(j);
                if (done[ju] || !below[ju]) continue;
                Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
                if (j == pelvis) {
                    w.translation() = root.position;
                    w.linear() = root.rotation.toRotationMatrix();
                } else {
                    const std::size_t p = static_cast<std::size_t>(sk->parent(j));
                    if (!done[p]) continue;
                    Eigen::Isometry3d l = Eigen::Isometry3d::Identity();
                    l.translation() = joint_local_translation<double>(*sk, j, r);
                    l.linear() = joint_local_rotation<double>(*sk, j, r);
                    w = world[p] * l;
                }
                world[ju] = w;
                done[ju] = 1;
                progress = true;
            }
        }
    }
};

// Rotation vector of a rotation matrix (axis * angle).
inline Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r) {
    const Eigen::AngleAxisd a(r);
    return a.angle() * a.axis();
}

}  // namespace detail

// Appends the derived standing sample to `d` (header comment). On an error `d` is unchanged and the message says why
// no standing sample could be derived (no forward cycle, no skeleton hierarchy, missing leg joints).
template <class Scalar>
result<standing_report> derive_standing_sample(motion_library_data<Scalar>& d, const standing_options& opt = {}) {
    auto fail = [](const std::string& m) { return make_error(error_code::invalid_argument, "standing sample: " + m); };
    const skeleton& sk = d.skeleton.hierarchy;
    if (sk.joint_count() == 0) return fail("the library has no skeleton hierarchy");
    const semantic_map map = auto_semantic_map(sk);
    const semantic_role hip_role[2] = {semantic_role::left_hip, semantic_role::right_hip};
    const semantic_role knee_role[2] = {semantic_role::left_knee, semantic_role::right_knee};
    const semantic_role ankle_role[2] = {semantic_role::left_ankle, semantic_role::right_ankle};
    const semantic_role toe_role[2] = {semantic_role::left_toe, semantic_role::right_toe};
    std::array<int, 2> hip{}, knee{}, ankle{}, toe{};
    for (std::size_t f = 0; f < 2; ++f) {
        hip[f] = map.joint(hip_role[f]);
        knee[f] = map.joint(knee_role[f]);
        ankle[f] = map.joint(ankle_role[f]);
        toe[f] = map.joint(toe_role[f]);
        if (hip[f] < 0 || knee[f] < 0 || ankle[f] < 0) return fail("the skeleton's hip, knee and ankle joints are not all known");
    }
    const int ls = map.joint(semantic_role::left_shoulder), rs = map.joint(semantic_role::right_shoulder);

    const std::size_t C = d.channels.size(), K = static_cast<std::size_t>(d.harmonics), R = 2 * K + 1;
    const std::size_t S = d.samples.size();
    // Sources.
    auto is_walk = [&](const sample_info<Scalar>& s) {
        return !s.backward && static_cast<double>(s.v_forward) >= opt.min_speed && !s.contacts[0].empty() && !s.contacts[1].empty();
    };
    std::vector<std::size_t> cand;
    for (std::size_t i = 0; i < S; ++i) {
        const auto& s = d.samples[i];
        if (is_walk(s) && std::abs(static_cast<double>(s.omega)) <= opt.max_turn &&
            std::abs(static_cast<double>(s.v_lateral)) <= opt.max_lateral)
            cand.push_back(i);
    }
    if (cand.empty())
        for (std::size_t i = 0; i < S; ++i)
            if (is_walk(d.samples[i])) cand.push_back(i);
    if (cand.empty()) return fail("no forward walking cycle to derive it from");
    std::stable_sort(cand.begin(), cand.end(), [&](std::size_t a, std::size_t b) { return d.samples[a].v < d.samples[b].v; });
    const double vmin = static_cast<double>(d.samples[cand[0]].v);
    std::vector<std::size_t> src;
    for (std::size_t i : cand)
        if (src.size() < std::max<std::size_t>(opt.max_sources, 1) && static_cast<double>(d.samples[i].v) <= (1 + opt.speed_band) * vmin)
            src.push_back(i);

    detail::standing_fk fk;
    fk.sk = &sk;
    fk.pelvis = d.root_joint;
    fk.base = Eigen::Quaterniond(static_cast<double>(d.base_rotation[0]), static_cast<double>(d.base_rotation[1]),
                                 static_cast<double>(d.base_rotation[2]), static_cast<double>(d.base_rotation[3])).normalized();
    fk.below.assign(static_cast<std::size_t>(sk.joint_count()), 0);
    for (int j = 0; j < sk.joint_count(); ++j) {
        int a = j;
        while (a >= 0 && a != d.root_joint) a = sk.parent(a);
        fk.below[static_cast<std::size_t>(j)] = a == d.root_joint;
    }
    std::vector<int> channel_of_dof(static_cast<std::size_t>(sk.dof_count()), -1);
    for (std::size_t c = root_residual_channels; c < C; ++c) {
        fk.dof_of_channel.push_back(d.channels[c].skeleton_dof);
        channel_of_dof[static_cast<std::size_t>(d.channels[c].skeleton_dof)] = static_cast<int>(c);
    }
    // Channels of each leg (the hip's subtree) and the fitted ones (hip, knee, ankle rotations).
    std::array<std::vector<std::size_t>, 2> leg, fit;
    for (std::size_t f = 0; f < 2; ++f)
        for (int j = 0; j < sk.joint_count(); ++j) {
            int a = j;
            while (a >= 0 && a != hip[f]) a = sk.parent(a);
            if (a != hip[f]) continue;
            for (int i = 0; i < sk.channel_count(j); ++i) {
                const int c = channel_of_dof[static_cast<std::size_t>(sk.first_dof(j) + i)];
                if (c < 0) continue;
                leg[f].push_back(static_cast<std::size_t>(c));
                if ((j == hip[f] || j == knee[f] || j == ankle[f]) && !is_position(sk.channels(j)[static_cast<std::size_t>(i)]))
                    fit[f].push_back(static_cast<std::size_t>(c));
            }
        }

    auto eval = [&](std::size_t s, double u) {
        std::vector<double> row(C, 0.0);
        const double w = 6.28318530717958647692 * u;
        for (std::size_t c = 0; c < C; ++c) {
            const Scalar* co = d.coefficients.data() + s * R * C + c;
            double v = static_cast<double>(co[0]);
            for (std::size_t k = 1; k <= K; ++k)
                v += static_cast<double>(co[(2 * k - 1) * C]) * std::cos(static_cast<double>(k) * w) +
                     static_cast<double>(co[(2 * k) * C]) * std::sin(static_cast<double>(k) * w);
            row[c] = v + static_cast<double>(d.trends[s * C + c]) * u;
        }
        return row;
    };
    auto mid_stance = [](const std::vector<phase_interval<Scalar>>& iv) {
        double best = -1, mid = 0;
        for (const auto& p : iv) {
            const double a = static_cast<double>(p.start), b = static_cast<double>(p.end);
            const double len = b >= a ? b - a : b + 1 - a;
            if (len > best) {
                best = len;
                mid = a + len / 2;
                if (mid >= 1) mid -= 1;
            }
        }
        return mid;
    };
    auto mid_hip = [&](const std::vector<Eigen::Isometry3d>& w) {
        return Eigen::Vector3d(0.5 * (w[static_cast<std::size_t>(hip[0])].translation() + w[static_cast<std::size_t>(hip[1])].translation()));
    };

    // Mean pose (DC terms) and, per foot, the mid-stance leg channels, ankle offset from the mid-hip point, ankle and
    // toe heights, foot orientation (quaternion mean) and pelvis height.
    std::vector<double> pose(C, 0.0);
    std::array<std::vector<double>, 2> leg_mean{{std::vector<double>(C, 0.0), std::vector<double>(C, 0.0)}};
    std::array<Eigen::Vector3d, 2> offset{{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
    std::array<double, 2> toe_z{{0, 0}};
    std::array<Eigen::Vector4d, 2> qsum{{Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()}};
    double up = 0, period = 0;
    const double n = static_cast<double>(src.size());
    std::vector<Eigen::Isometry3d> world;
    standing_report rep;
    for (std::size_t s : src) {
        rep.sources.push_back(d.samples[s].name);
        period += static_cast<double>(d.samples[s].period) / n;
        for (std::size_t c = 0; c < C; ++c) pose[c] += static_cast<double>(d.coefficients[s * R * C + c]) / n;
        for (std::size_t f = 0; f < 2; ++f) {
            const std::vector<double> row = eval(s, mid_stance(d.samples[s].contacts[f]));
            fk(row, world);
            for (std::size_t c : leg[f]) leg_mean[f][c] += row[c] / n;
            const Eigen::Vector3d a = world[static_cast<std::size_t>(ankle[f])].translation();
            Eigen::Vector3d o = a - mid_hip(world);
            o.z() = a.z();  // the ankle height itself
            offset[f] += o / n;
            if (toe[f] >= 0) toe_z[f] += world[static_cast<std::size_t>(toe[f])].translation().z() / n;
            Eigen::Quaterniond q(world[static_cast<std::size_t>(ankle[f])].linear());
            if (qsum[f].dot(q.coeffs()) < 0) q.coeffs() *= -1;
            qsum[f] += q.coeffs();
            up += row[2] / (2 * n);
        }
    }
    std::array<Eigen::Quaterniond, 2> foot_rot;
    for (std::size_t f = 0; f < 2; ++f) {
        foot_rot[f].coeffs() = qsum[f].normalized();
        for (std::size_t c : leg[f]) pose[c] = leg_mean[f][c];
    }
    pose[2] = up;
    fk(pose, world);
    const Eigen::Vector3d h0 = mid_hip(world);
    // Step width: the hip joints' lateral spacing (feet under the hips), but no wider than the sources' ankles ever
    // are apart sideways while walking, nor narrower than at mid-stance.
    double walk_width = 0;
    {
        std::vector<Eigen::Isometry3d> w;
        for (std::size_t s : src)
            for (int k = 0; k < 32; ++k) {
                fk(eval(s, k / 32.0), w);
                walk_width = std::max(walk_width, std::abs(w[static_cast<std::size_t>(ankle[0])].translation().y() -
                                                           w[static_cast<std::size_t>(ankle[1])].translation().y()));
            }
    }
    const double side = offset[0].y() - offset[1].y() >= 0 ? 1.0 : -1.0;
    const double hip_width = std::abs(world[static_cast<std::size_t>(hip[0])].translation().y() -
                                      world[static_cast<std::size_t>(hip[1])].translation().y());
    const double width = side * std::max(std::abs(offset[0].y() - offset[1].y()), std::min(hip_width, walk_width));
    rep.hip_width = hip_width;
    rep.walk_width = walk_width;
    const double forward = 0.5 * (offset[0].x() + offset[1].x());
    std::array<Eigen::Vector3d, 2> target;
    for (std::size_t f = 0; f < 2; ++f)
        target[f] = Eigen::Vector3d(h0.x() + forward, h0.y() + (f == 0 ? 0.5 : -0.5) * width, offset[f].z());
    rep.step_width = std::abs(width);
    rep.period = period;

    // Fit: unknowns x = [pelvis up, fitted channels of both legs]; residuals = ankle position (per 5 mm), foot
    // orientation (per 0.02 rad), and the pull towards the start (per 0.2 rad, per 5 cm for the height).
    std::vector<std::size_t> unknown{2};
    for (std::size_t f = 0; f < 2; ++f) unknown.insert(unknown.end(), fit[f].begin(), fit[f].end());
    const std::size_t U = unknown.size(), E = 12 + U;
    std::vector<double> start(U);
    for (std::size_t k = 0; k < U; ++k) start[k] = pose[unknown[k]];
    auto residuals = [&](const std::vector<double>& row) {
        std::vector<Eigen::Isometry3d> w;
        fk(row, w);
        Eigen::VectorXd e(static_cast<Eigen::Index>(E));
        for (std::size_t f = 0; f < 2; ++f) {
            const Eigen::Isometry3d& a = w[static_cast<std::size_t>(ankle[f])];
            e.segment<3>(static_cast<Eigen::Index>(6 * f)) = (a.translation() - target[f]) / 0.005;
            e.segment<3>(static_cast<Eigen::Index>(6 * f + 3)) =
                detail::rotation_log(foot_rot[f].toRotationMatrix().transpose() * a.linear()) / 0.02;
        }
        for (std::size_t k = 0; k < U; ++k)
            e[static_cast<Eigen::Index>(12 + k)] = (row[unknown[k]] - start[k]) / (k == 0 ? 0.05 : 0.2);
        return e;
    };
    double lambda = 1e-3;
    Eigen::VectorXd e = residuals(pose);
    for (int it = 0; it < opt.iterations; ++it) {
        Eigen::MatrixXd J(static_cast<Eigen::Index>(E), static_cast<Eigen::Index>(U));
        for (std::size_t k = 0; k < U; ++k) {  // central differences: the fit then moves with the data, not with
            std::vector<double> p = pose, m = pose;  // the rounding of a one-sided difference
            const double h = 1e-5;
            p[unknown[k]] += h;
            m[unknown[k]] -= h;
            J.col(static_cast<Eigen::Index>(k)) = (residuals(p) - residuals(m)) / (2 * h);
        }
        const Eigen::MatrixXd A = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * e;
        bool improved = false;
        for (int tries = 0; tries < 10 && !improved; ++tries) {
            Eigen::MatrixXd Ad = A;
            Ad.diagonal() *= 1 + lambda;
            const Eigen::VectorXd dx = Ad.partialPivLu().solve(-g);
            std::vector<double> p = pose;
            for (std::size_t k = 0; k < U; ++k) p[unknown[k]] += dx[static_cast<Eigen::Index>(k)];
            const Eigen::VectorXd e2 = residuals(p);
            if (e2.squaredNorm() < e.squaredNorm()) {
                pose = p;
                e = e2;
                lambda = std::max(lambda / 10, 1e-9);
                improved = true;
            } else {
                lambda *= 10;
            }
        }
        if (!improved) break;
    }

    fk(pose, world);
    for (std::size_t f = 0; f < 2; ++f) {
        rep.ankle_height_error[f] = std::abs(world[static_cast<std::size_t>(ankle[f])].translation().z() - offset[f].z());
        if (toe[f] >= 0) rep.toe_height_error[f] = std::abs(world[static_cast<std::size_t>(toe[f])].translation().z() - toe_z[f]);
    }
    if (ls >= 0 && rs >= 0 && fk.below[static_cast<std::size_t>(ls)] && fk.below[static_cast<std::size_t>(rs)]) {
        const Eigen::Vector3d v = 0.5 * (world[static_cast<std::size_t>(ls)].translation() + world[static_cast<std::size_t>(rs)].translation()) -
                                  mid_hip(world);
        rep.torso_tilt_deg = std::atan2(std::hypot(v.x(), v.y()), v.z()) * 180 / 3.14159265358979323846;
    }

    sample_info<Scalar> si;
    si.name = "standing (derived)";
    si.period = static_cast<Scalar>(period);
    const Scalar almost_one = std::nextafter(Scalar(1), Scalar(0));
    for (auto& foot : si.contacts) foot.push_back({Scalar(0), almost_one});
    d.samples.push_back(si);
    for (std::size_t r = 0; r < R; ++r)
        for (std::size_t c = 0; c < C; ++c) d.coefficients.push_back(r == 0 ? static_cast<Scalar>(pose[c]) : Scalar(0));
    for (std::size_t c = 0; c < C; ++c) d.trends.push_back(Scalar(0));
    return rep;
}

// Whether some sample of `d` stands: all three velocities within `tolerance` (m/s, rad/s) of 0.
template <class Scalar>
bool has_standing_sample(const motion_library_data<Scalar>& d, double tolerance = 1e-3) {
    for (const auto& s : d.samples)
        if (std::abs(static_cast<double>(s.v)) <= tolerance && std::abs(static_cast<double>(s.omega)) <= tolerance &&
            std::abs(static_cast<double>(s.v_lateral)) <= tolerance && std::abs(static_cast<double>(s.v_forward)) <= tolerance)
            return true;
    return false;
}

}  // namespace loco::offline

#endif

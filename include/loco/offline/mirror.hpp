// Left/right mirror of a motion clip: the sagittal reflection of the motion on the SAME skeleton (same joints,
// offsets and channels), so that a library gets each cycle's mirror as an extra sample (a left turn becomes a right
// turn: omega and v_lateral change sign). Offline only: allocates, returns loco::result with errors naming the joint.
//
// The pairs (mirror_map): which joint the mirror of each joint is. From, in this order of precedence:
//   1. a user's list of "left right" name pairs (read_mirror_pairs: a text file, one pair a line, '#' comments);
//   2. the semantic map's pairs (skeleton/semantic.hpp: shoulders, hips, knees, ankles, toes);
//   3. name rules: "Left"/"Right" anywhere in the name (LeftUpLeg, mixamorig:RightHand), a separated side letter as
//      suffix or prefix (UpperLeg_L, Hand.R, L_Thigh), a side letter before a capital (LHipJoint, RThumb) or before
//      a lower-case name (lfemur, rhumerus: CMU ASF style). A candidate counts only if that joint exists.
// Joints left over map to themselves (pelvis, spine, head). A joint whose name says Left/Right (or a separated side
// letter) without a partner is an error naming it, as is a pair whose parents are not mirrors of each other.
//
// The reflection (derived here; DESIGN.md 3: never by negating Euler channels). Forward kinematics gives every joint
// j a world rotation W_j = W_p R_j and position p_j = p_p + W_p t_j (kinematics.hpp; t_j = offset with position
// channels replacing components; a root's parent frame is F = file_to_world). Let M = diag(1, -1, 1), the
// reflection across the world plane y = 0 (any world vertical plane would do: the velocities are measured relative
// to the body), and pi(j) the partner of j. Give every joint a reflection L_j of its own local frame
// (orthogonal, det -1) with L_pi(j) = L_j^T, and define the mirrored pose by
//     W'_j = M W_pi(j) L_j      (a proper rotation: det M det L = +1),
//     R'_j = L_p^T R_pi(j) L_j   (p = parent(j); for a root L_p = F^T M F),
//     t'_j = L_p^T t_pi(j)       (written into j's position channels; without them t'_j is j's own offset).
// Then p'_j = M p_pi(j) for every joint (the mirror image of the partner's position) exactly when the offsets of
// j's children c satisfy L_j o_c = o_pi(c), and mirroring twice gives R''_j = L_p^T L_pi(p)^T R_j L_pi(j) L_j = R_j.
// So L_j is the body's sagittal reflection seen from j's frame: L_j = Rest_pi(j)^T M Rest_j for world rotations
// Rest of a left/right symmetric pose facing +x. Such a pose is not in the file (Bandai's rest pose is not a T-pose:
// its joint orientations are in the channels), so L_j is found as follows:
//   - joints above the pelvis (carrier roots on the ground) and roots: L_j = F^T M F, the world reflection;
//   - an estimate L0_j from the clip's mean pose seen from the body: the mean over the frames of H_f^T W_j(f), with
//     H_f the heading frame (x forward, y left, z up) of the hips for the pelvis and legs, of the shoulders for the
//     chest and everything above it, and of their bisector for the spine between (so that a torso twisted on the
//     pelvis, as in diagonal steps, still looks symmetric);
//   - made exact with the offsets: a joint on the sagittal plane reflects across a plane with normal n, parallel to
//     o_c - o_pi(c) for a pair of children, else perpendicular to its children on the plane (n from L0 otherwise;
//     a joint with no child or end site off its origin, e.g. a head, takes its parent's normal turned by its own
//     mean local rotation instead of L0's, which would add the twist of the joints between it and the chest);
//     a paired joint maps its children's offsets onto its partner's children's (orthogonal Procrustes with det -1;
//     with one child, the shortest rotation applied to L0; with none, L0);
//   - snapped to the nearest signed permutation matrix (or axis normal) that satisfies the same offsets, when one is
//     within k_mirror_snap_deg: exporters' local axes are axis-aligned (CMU, Bandai's Maya-style mirrored frames),
//     so the reflection is then exact and the same for every clip of the skeleton. (A paired joint with one bone
//     keeps that bone exactly on its partner's: on a slightly asymmetric skeleton the snapped reflection is turned
//     by the small angle between the two bones.) With local frames that are not
//     axis-aligned, what the offsets leave free (the twist of a joint about its only bone, the plane of the spine)
//     comes from the mean pose: within a degree on a straight walk, about 10 degrees on a curve with drift.
// Offsets that do not mirror (|L_p^T o_pi(j) - o_j| > tolerance on an axis without a position channel) are an error
// naming the joint: the skeleton is not left/right symmetric, or a pair is wrong. (When no reflection fits a joint's
// offsets, the nearest axis-aligned one is kept so that the message names the pair that does not mirror.)
// Angles: R'_j is decomposed in j's own rotation order, on the Euler solution and 2 pi branch nearest the previous
// mirrored frame (the first frame: nearest j's own values), so the mirrored channels are continuous. A joint with
// fewer than three rotation channels must be able to hold its mirrored rotation (else an error naming it).
//
// In a library (loco build), the mirrored clip is analysed as a clip of its own: its cycles start at its own left
// toe-offs, which are the original's right toe-offs, so a mirrored cycle is the mirror of the original's window from
// a right toe-off to the next, half a cycle after the original's cycle. Over one window the mirror measures exactly
// the opposite omega and v_lateral; on a clip whose velocities change (veers, 90-degree turns), the mirrored
// samples are therefore not the mirror images of the original samples' velocity points.
#ifndef LOCO_OFFLINE_MIRROR_HPP
#define LOCO_OFFLINE_MIRROR_HPP

#include <loco/core/angle.hpp>
#include <loco/core/result.hpp>
#include <loco/core/span.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>
#include <loco/skeleton/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace loco::offline {

// Largest angle (degrees) between the estimated reflection of a joint and an axis-aligned one for the snap.
constexpr double k_mirror_snap_deg = 45.0;

// One user-given pair of joint names; line = 1-based line in the pair file (0 when not from a file).
struct mirror_pair {
    std::string left, right;
    int line = 0;
};

struct mirror_map {
    std::vector<int> partner;  // partner[j]: the joint that j's mirror image is; j itself on the sagittal plane
    double tolerance = 0.03;   // m: largest offset mismatch accepted after the reflection (see the header)
    std::size_t pair_count() const noexcept {
        std::size_t n = 0;
        for (std::size_t j = 0; j < partner.size(); ++j)
            if (partner[j] > static_cast<int>(j)) ++n;
        return n;
    }
};

// Reads "left right" joint name pairs, one a line; '#' starts a comment; blank lines are skipped. A line with
// left == right declares a joint on the sagittal plane (one that the name rules would pair otherwise).
inline result<std::vector<mirror_pair>> read_mirror_pairs(const std::string& path) {
    std::ifstream in(path);
    if (!in) return make_error(error_code::io_error, "cannot open the mirror map", path);
    std::vector<mirror_pair> out;
    std::string line;
    int no = 0;
    while (std::getline(in, line)) {
        ++no;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        std::istringstream ss(line);
        std::vector<std::string> tok;
        std::string t;
        while (ss >> t) tok.push_back(t);
        if (tok.empty()) continue;
        if (tok.size() != 2)
            return make_error(error_code::parse_error,
                              "expected two joint names (left right), found " + std::to_string(tok.size()), path, no);
        out.push_back(mirror_pair{tok[0], tok[1], no});
    }
    return out;
}

namespace detail {

// Candidate partner names of `name` by the name rules (header comment). strong: the rule is a Left/Right word or a
// separated side letter (a joint so named must have a partner).
struct mirror_candidate {
    std::string name;
    bool strong;
};
inline std::vector<mirror_candidate> mirror_name_candidates(const std::string& full) {
    std::vector<mirror_candidate> out;
    const auto colon = full.rfind(':');
    const std::string ns = colon == std::string::npos ? std::string() : full.substr(0, colon + 1);
    const std::string s = colon == std::string::npos ? full : full.substr(colon + 1);
    if (s.empty()) return out;
    static const char* const words[][2] = {{"Left", "Right"}, {"left", "right"}, {"LEFT", "RIGHT"}};
    for (const auto& w : words)
        for (int side = 0; side < 2; ++side) {
            const std::string a = w[side], b = w[1 - side];
            const auto at = s.find(a);
            if (at != std::string::npos) out.push_back({ns + s.substr(0, at) + b + s.substr(at + a.size()), true});
        }
    auto swap_letter = [](char c) -> char {
        switch (c) {
            case 'L': return 'R';
            case 'R': return 'L';
            case 'l': return 'r';
            case 'r': return 'l';
            default: return 0;
        }
    };
    auto is_sep = [](char c) { return c == '_' || c == '.' || c == '-' || c == ' '; };
    const std::size_t n = s.size();
    if (n >= 3 && is_sep(s[n - 2]) && swap_letter(s[n - 1])) {
        std::string t = s;
        t[n - 1] = swap_letter(s[n - 1]);
        out.push_back({ns + t, true});
    }
    if (n >= 3 && swap_letter(s[0]) && is_sep(s[1])) {
        std::string t = s;
        t[0] = swap_letter(s[0]);
        out.push_back({ns + t, true});
    }
    if (n >= 2 && swap_letter(s[0]) && !is_sep(s[1])) {
        const bool upper = s[0] == 'L' || s[0] == 'R';
        const bool next_upper = std::isupper(static_cast<unsigned char>(s[1])) != 0;
        const bool next_lower = std::islower(static_cast<unsigned char>(s[1])) != 0;
        if ((upper && next_upper) || (!upper && next_lower)) {
            std::string t = s;
            t[0] = swap_letter(s[0]);
            out.push_back({ns + t, false});
        }
    }
    return out;
}

inline std::string mirror_joint_list(const skeleton& s, int a, int b) {
    return "'" + s.name(a) + "' and '" + s.name(b) + "'";
}

}  // namespace detail

// The pairs of a skeleton (header comment). `pairs` override everything; `source` names their file in errors.
inline result<mirror_map> make_mirror_map(const skeleton& s, const std::vector<mirror_pair>& pairs = {},
                                          const std::string& source = {}) {
    const int n = s.joint_count();
    mirror_map m;
    m.partner.assign(static_cast<std::size_t>(n), -1);
    auto at = [&](int j) -> int& { return m.partner[static_cast<std::size_t>(j)]; };
    for (const mirror_pair& p : pairs) {
        const int a = s.find_joint(p.left), b = s.find_joint(p.right);
        if (a < 0 || b < 0)
            return make_error(error_code::not_found,
                              "mirror map: no joint named '" + (a < 0 ? p.left : p.right) + "' in the skeleton",
                              source, p.line);
        if (at(a) >= 0 || at(b) >= 0)
            return make_error(error_code::invalid_argument,
                              "mirror map: joint '" + (at(a) >= 0 ? p.left : p.right) + "' is paired twice", source,
                              p.line);
        at(a) = b;
        at(b) = a;
    }
    const semantic_map sem = auto_semantic_map(s);
    const std::pair<semantic_role, semantic_role> roles[] = {
        {semantic_role::left_shoulder, semantic_role::right_shoulder}, {semantic_role::left_hip, semantic_role::right_hip},
        {semantic_role::left_knee, semantic_role::right_knee},         {semantic_role::left_ankle, semantic_role::right_ankle},
        {semantic_role::left_toe, semantic_role::right_toe}};
    for (const auto& r : roles) {
        const int a = sem.joint(r.first), b = sem.joint(r.second);
        if (a >= 0 && b >= 0 && a != b && at(a) < 0 && at(b) < 0) {
            at(a) = b;
            at(b) = a;
        }
    }
    for (int j = 0; j < n; ++j) {
        if (at(j) >= 0) continue;
        bool strong = false;
        for (const auto& c : detail::mirror_name_candidates(s.name(j))) {
            strong = strong || c.strong;
            const int k = s.find_joint(c.name);
            if (k >= 0 && k != j && at(k) < 0) {
                at(j) = k;
                at(k) = j;
                break;
            }
        }
        if (at(j) < 0 && strong)
            return make_error(error_code::not_found,
                              "mirror: joint '" + s.name(j) +
                                  "' is a left or right joint by its name but has no partner (no joint of the mirrored "
                                  "name is free); give the pair in a mirror map file (left right per line)",
                              source);
    }
    for (int j = 0; j < n; ++j)
        if (at(j) < 0) at(j) = j;
    for (int j = 0; j < n; ++j) {
        const int p = s.parent(j), k = at(j);
        const int pk = s.parent(k);
        const int want = p < 0 ? -1 : at(p);
        if (pk != want)
            return make_error(error_code::mismatch,
                              "mirror: joints " + detail::mirror_joint_list(s, j, k) +
                                  " are paired but their parents (" + (p < 0 ? std::string("none") : s.name(p)) +
                                  ", " + (pk < 0 ? std::string("none") : s.name(pk)) + ") are not mirrors of each other",
                              source);
    }
    return m;
}

// The reflections of the mirror (header comment): world = M, local[j] = L_j, root_parent = F^T M F.
struct mirror_reflections {
    Eigen::Matrix3d world = Eigen::Vector3d(1, -1, 1).asDiagonal();
    Eigen::Matrix3d root_parent = Eigen::Matrix3d::Identity();
    std::vector<Eigen::Matrix3d> local;
    const Eigen::Matrix3d& parent_of(const skeleton& s, int j) const {
        const int p = s.parent(j);
        return p < 0 ? root_parent : local[static_cast<std::size_t>(p)];
    }
};

namespace detail {

// Rotation angle (rad) of the proper rotation a^T b for two orthogonal matrices of equal determinant.
inline double mirror_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    const double c = ((a.transpose() * b).trace() - 1) / 2;
    return std::acos(std::max(-1.0, std::min(1.0, c)));
}

// Orthogonal L with det -1 minimising sum |L a_i - b_i|^2 (Kabsch with the sign fixed).
inline Eigen::Matrix3d mirror_procrustes(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < a.size(); ++i) h += b[i] * a[i].transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = -(svd.matrixU() * svd.matrixV().transpose()).determinant();
    return svd.matrixU() * d * svd.matrixV().transpose();
}

// Number of independent directions among the vectors (0..3), angles below ~3 degrees counted as parallel.
inline int mirror_rank(const std::vector<Eigen::Vector3d>& a) {
    if (a.empty()) return 0;
    double best = 0;
    std::size_t bi = 0, bk = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t k = i + 1; k < a.size(); ++k) {
            const double c = a[i].normalized().cross(a[k].normalized()).norm();
            if (c > best) {
                best = c;
                bi = i;
                bk = k;
            }
        }
    if (best < 0.05) return 1;
    const Eigen::Vector3d nrm = a[bi].normalized().cross(a[bk].normalized()).normalized();
    for (const auto& v : a)
        if (std::abs(nrm.dot(v.normalized())) > 0.05) return 3;
    return 2;
}

// The 24 signed permutation matrices with determinant -1.
inline std::vector<Eigen::Matrix3d> mirror_signed_permutations() {
    std::vector<Eigen::Matrix3d> out;
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& p : perms)
        for (int signs = 0; signs < 8; ++signs) {
            Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
            for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
            if (m.determinant() < 0) out.push_back(m);
        }
    return out;
}

// Children of j (joint indices).
inline std::vector<int> mirror_children(const skeleton& s, int j) {
    std::vector<int> c;
    for (int k = j + 1; k < s.joint_count(); ++k)
        if (s.parent(k) == j) c.push_back(k);
    return c;
}

inline double mirror_max_residual(const Eigen::Matrix3d& l, const std::vector<Eigen::Vector3d>& a,
                                  const std::vector<Eigen::Vector3d>& b) {
    double r = 0;
    for (std::size_t i = 0; i < a.size(); ++i) r = std::max(r, (l * a[i] - b[i]).norm());
    return r;
}

// Writes rotation r into joint j's rotation channels of `row`, on the solution nearest `near` (the values of those
// channels, same order). False when j's channels cannot hold r (fewer than three channels).
inline bool mirror_put_rotation(const skeleton& s, int j, const Eigen::Matrix3d& r, span<const double> near,
                                span<double> row) {
    const int m = s.rotation_count(j);
    if (m == 0) return (r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6;
    char order[4] = {0, 0, 0, 0};
    bool used[3] = {false, false, false};
    for (int i = 0; i < m; ++i) {
        order[i] = static_cast<char>('X' + s.rotation_axis(j, i));
        used[s.rotation_axis(j, i)] = true;
    }
    for (int i = m; i < 3; ++i)
        for (int a = 0; a < 3; ++a)
            if (!used[a]) {
                order[i] = static_cast<char>('X' + a);
                used[a] = true;
                break;
            }
    const std::array<double, 3> e = to_euler_ordered<double>(order, r);
    const double pi = scalar_traits<double>::pi;
    const std::array<double, 3> alt{{e[0] + pi, pi - e[1], e[2] + pi}};
    std::array<double, 3> nr{{0, 0, 0}};
    for (int i = 0; i < m; ++i) nr[static_cast<std::size_t>(i)] = near[static_cast<std::size_t>(s.rotation_dof(j, i))];
    // Padded angles (axes without a channel) must vanish: compare those with 0, the channels with `near`.
    auto cost = [&](const std::array<double, 3>& v, std::array<double, 3>& aligned) {
        double c = 0;
        for (std::size_t i = 0; i < 3; ++i) {
            aligned[i] = align_branch(v[i], nr[i]);
            c += std::abs(aligned[i] - nr[i]) + (static_cast<int>(i) >= m ? 1e3 * std::abs(aligned[i]) : 0.0);
        }
        return c;
    };
    std::array<double, 3> a0{}, a1{};
    const double c0 = cost(e, a0), c1 = cost(alt, a1);
    const std::array<double, 3>& best = c1 < c0 ? a1 : a0;
    for (int i = m; i < 3; ++i)
        if (std::abs(best[static_cast<std::size_t>(i)]) > 1e-6) return false;
    for (int i = 0; i < m; ++i) row[static_cast<std::size_t>(s.rotation_dof(j, i))] = best[static_cast<std::size_t>(i)];
    return true;
}

}  // namespace detail

// The reflections L_j of `clip`'s skeleton (header comment), estimated from the clip's frames and its offsets.
inline result<mirror_reflections> find_mirror_reflections(const motion_clip& clip, const mirror_map& map,
                                                          const std::string& name = {}) {
    const skeleton& s = clip.skeleton;
    const int n = s.joint_count();
    if (map.partner.size() != static_cast<std::size_t>(n))
        return make_error(error_code::mismatch, "mirror: the mirror map was made for another skeleton", name);
    if (clip.frame_count() == 0) return make_error(error_code::invalid_argument, "mirror: the clip has no frames", name);
    auto partner = [&](int j) { return map.partner[static_cast<std::size_t>(j)]; };
    mirror_reflections out;
    const Eigen::Matrix3d& F = s.file_to_world();
    const Eigen::Matrix3d& M = out.world;
    out.root_parent = F.transpose() * M * F;
    out.local.assign(static_cast<std::size_t>(n), out.root_parent);

    // Joints above the pelvis keep the world reflection.
    const semantic_map sem = auto_semantic_map(s);
    std::vector<char> body(static_cast<std::size_t>(n), 1);
    const int pelvis = sem.joint(semantic_role::pelvis);
    if (pelvis >= 0)
        for (int a = s.parent(pelvis); a >= 0; a = s.parent(a)) body[static_cast<std::size_t>(a)] = 0;
    for (int j = 0; j < n; ++j)
        if (s.parent(j) < 0 && j != pelvis) body[static_cast<std::size_t>(j)] = 0;

    // Mean pose seen from the body: each joint's world rotation in a heading frame (x forward, y left, z up) of
    // the hips (pelvis and legs), of the shoulders (the chest and everything above it) or of the horizontal bisector
    // of both (the spine between them), so that a torso twisted on the pelvis (diagonal steps) stays symmetric.
    int lh = sem.joint(semantic_role::left_hip), rh = sem.joint(semantic_role::right_hip);
    if (lh < 0 || rh < 0) {
        for (int c : detail::mirror_children(s, pelvis >= 0 ? pelvis : 0))
            if (partner(c) != c) {
                lh = c;
                rh = partner(c);
                break;
            }
    }
    if (lh < 0 || rh < 0)
        return make_error(error_code::not_found,
                          "mirror: no left/right pair of hips below the pelvis to measure the body's heading", name);
    const int ls = sem.joint(semantic_role::left_shoulder), rs = sem.joint(semantic_role::right_shoulder);
    std::vector<int> group(static_cast<std::size_t>(n), 0);  // 0 hips, 1 bisector, 2 shoulders
    if (ls >= 0 && rs >= 0) {
        std::vector<char> above_left(static_cast<std::size_t>(n), 0);
        for (int a = ls; a >= 0; a = s.parent(a)) above_left[static_cast<std::size_t>(a)] = 1;
        int chest = rs;
        while (chest >= 0 && !above_left[static_cast<std::size_t>(chest)]) chest = s.parent(chest);
        for (int j = 0; j < n; ++j) {
            bool below_chest = false;
            for (int a = j; a >= 0 && !below_chest; a = s.parent(a)) below_chest = a == chest;
            if (below_chest) group[static_cast<std::size_t>(j)] = 2;
        }
        if (chest >= 0)
            for (int a = s.parent(chest); a >= 0 && a != pelvis; a = s.parent(a)) group[static_cast<std::size_t>(a)] = 1;
    }
    std::vector<Eigen::Vector4d> qsum(static_cast<std::size_t>(n), Eigen::Vector4d::Zero());
    std::vector<Eigen::Vector4d> qlocal(static_cast<std::size_t>(n), Eigen::Vector4d::Zero());  // local rotations
    std::vector<Eigen::Isometry3d> world(static_cast<std::size_t>(n));
    const std::size_t frames = clip.frame_count();
    const std::size_t step = std::max<std::size_t>(1, frames / 400);
    auto lateral = [&](int l, int r) {
        Eigen::Vector3d v = world[static_cast<std::size_t>(l)].translation() - world[static_cast<std::size_t>(r)].translation();
        v.z() = 0;
        return v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero();
    };
    for (std::size_t f = 0; f < frames; f += step) {
        if (!forward_kinematics<double>(s, clip.frame(f), span<Eigen::Isometry3d>(world)))
            return make_error(error_code::invalid_argument, "mirror: forward kinematics failed (frame size)", name);
        const Eigen::Vector3d lat_h = lateral(lh, rh);
        const Eigen::Vector3d lat_s = ls >= 0 && rs >= 0 ? lateral(ls, rs) : lat_h;
        const Eigen::Vector3d lat[3] = {lat_h, lat_h + lat_s, lat_s};
        Eigen::Matrix3d h[3];
        bool ok = true;
        for (int g = 0; g < 3; ++g) {
            if (lat[g].norm() < 1e-9) ok = false;
            if (!ok) break;
            h[g].col(1) = lat[g].normalized();
            h[g].col(2) = Eigen::Vector3d::UnitZ();
            h[g].col(0) = h[g].col(1).cross(Eigen::Vector3d::UnitZ());
        }
        if (!ok) continue;
        for (int j = 0; j < n; ++j) {
            const Eigen::Matrix3d b = h[group[static_cast<std::size_t>(j)]].transpose() * world[static_cast<std::size_t>(j)].linear();
            Eigen::Vector4d v = Eigen::Quaterniond(b).coeffs();
            Eigen::Vector4d& acc = qsum[static_cast<std::size_t>(j)];
            if (acc.dot(v) < 0) v = -v;
            acc += v;
            const int p = s.parent(j);
            if (p < 0) continue;
            Eigen::Vector4d w = Eigen::Quaterniond(Eigen::Matrix3d(world[static_cast<std::size_t>(p)].linear().transpose() *
                                                                   world[static_cast<std::size_t>(j)].linear()))
                                    .coeffs();
            Eigen::Vector4d& lacc = qlocal[static_cast<std::size_t>(j)];
            if (lacc.dot(w) < 0) w = -w;
            lacc += w;
        }
    }
    std::vector<Eigen::Matrix3d> rest(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
    for (int j = 0; j < n; ++j) {
        const Eigen::Vector4d& v = qsum[static_cast<std::size_t>(j)];
        if (v.norm() > 0) rest[static_cast<std::size_t>(j)] = Eigen::Quaterniond(v / v.norm()).toRotationMatrix();
    }
    const Eigen::Matrix3d Mref = Eigen::Vector3d(1, -1, 1).asDiagonal();

    const std::vector<Eigen::Matrix3d> perms = detail::mirror_signed_permutations();
    const double snap = k_mirror_snap_deg * scalar_traits<double>::pi / 180;
    const double tol = map.tolerance;
    std::vector<char> done(static_cast<std::size_t>(n), 0);
    for (int j = 0; j < n; ++j) {
        if (!body[static_cast<std::size_t>(j)] || done[static_cast<std::size_t>(j)]) continue;
        const int k = partner(j);
        const Eigen::Matrix3d l0 = rest[static_cast<std::size_t>(k)].transpose() * Mref * rest[static_cast<std::size_t>(j)];
        // Offsets of j's children (and end site), and what they must map onto.
        std::vector<Eigen::Vector3d> a, b;
        std::vector<Eigen::Vector3d> on_plane;   // unpaired joint: children on the plane
        std::vector<Eigen::Vector3d> across;     // unpaired joint: o_c - o_pi(c) for its child pairs
        for (int c : detail::mirror_children(s, j)) {
            const Eigen::Vector3d oc = s.offset(c), od = s.offset(partner(c));
            if (oc.norm() < 1e-6 && od.norm() < 1e-6) continue;
            a.push_back(oc);
            b.push_back(od);
            if (partner(c) == c) on_plane.push_back(oc);
            else if (c < partner(c)) across.push_back(oc - od);
        }
        if (s.has_end_site(j) && s.has_end_site(k) && s.end_site(j).norm() > 1e-6) {
            a.push_back(s.end_site(j));
            b.push_back(s.end_site(k));
            if (k == j) on_plane.push_back(s.end_site(j));
        }
        Eigen::Matrix3d l;
        if (k == j) {
            // A plane reflection I - 2 n n^T.
            Eigen::Vector3d nrm = rest[static_cast<std::size_t>(j)].transpose() * Eigen::Vector3d::UnitY();
            const int up = s.parent(j);
            if (across.empty() && on_plane.empty() && up >= 0 && partner(up) == up && done[static_cast<std::size_t>(up)] &&
                qlocal[static_cast<std::size_t>(j)].norm() > 0) {
                // Nothing of j's own fixes the plane (a head whose end site is at its origin): its parent's plane,
                // seen through j's mean rotation on the parent. The plane so depends only on the parent's plane and
                // j's own mean rotation, not on the twist of the joints from the chest up (which the body's heading
                // frame would include), however far the head is turned on its neck.
                const Eigen::Matrix3d np = Eigen::Matrix3d::Identity() - out.local[static_cast<std::size_t>(up)];  // 2 n n^T
                Eigen::Index col = 0;
                np.colwise().norm().maxCoeff(&col);
                const Eigen::Quaterniond mean_local(Eigen::Vector4d(qlocal[static_cast<std::size_t>(j)].normalized()));
                if (np.col(col).norm() > 1e-9)
                    nrm = mean_local.toRotationMatrix().transpose() * np.col(col).normalized();
            }
            if (!across.empty()) {
                Eigen::Vector3d sum = Eigen::Vector3d::Zero();
                for (const auto& d : across) sum += sum.dot(d) < 0 ? Eigen::Vector3d(-d) : d;
                if (sum.norm() > 1e-9) nrm = sum.normalized();
            } else if (detail::mirror_rank(on_plane) >= 2) {
                double best = 0;
                for (std::size_t i = 0; i < on_plane.size(); ++i)
                    for (std::size_t m = i + 1; m < on_plane.size(); ++m) {
                        const Eigen::Vector3d c = on_plane[i].cross(on_plane[m]);
                        if (c.norm() > best) {
                            best = c.norm();
                            nrm = c.normalized();
                        }
                    }
            } else if (!on_plane.empty()) {
                Eigen::Vector3d u = Eigen::Vector3d::Zero();
                for (const auto& v : on_plane) u += u.dot(v) < 0 ? Eigen::Vector3d(-v) : v;
                u.normalize();
                const Eigen::Vector3d p = nrm - u * u.dot(nrm);
                nrm = p.norm() > 1e-9 ? p.normalized() : u.unitOrthogonal();
            }
            l = Eigen::Matrix3d::Identity() - 2 * nrm * nrm.transpose();
            // Snap the normal to an axis when one satisfies the offsets (or, when nothing does, to the nearest axis:
            // the check below then names the joints that do not mirror).
            const bool fits = detail::mirror_max_residual(l, a, b) <= tol;
            int best_axis = -1;
            double best_cos = std::cos(snap);
            for (int ax = 0; ax < 3; ++ax) {
                const double c = std::abs(nrm[ax]);
                if (c < best_cos) continue;
                Eigen::Matrix3d cand = Eigen::Matrix3d::Identity();
                cand(ax, ax) = -1;
                if (!fits || detail::mirror_max_residual(cand, a, b) <= tol) {
                    best_cos = c;
                    best_axis = ax;
                }
            }
            if (best_axis >= 0) {
                l = Eigen::Matrix3d::Identity();
                l(best_axis, best_axis) = -1;
            }
        } else {
            const int rank = detail::mirror_rank(a);
            Eigen::Vector3d u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();  // the bone and its partner
            for (std::size_t i = 0; i < a.size(); ++i) {
                const double sg = u.dot(a[i]) < 0 ? -1.0 : 1.0;
                u += sg * a[i];
                v += sg * b[i];
            }
            if (rank >= 2) l = detail::mirror_procrustes(a, b);
            else if (rank == 1) l = rotation_between<double>(l0 * u, v).toRotationMatrix() * l0;
            else l = l0;
            // What the offsets leave free (the twist about a single bone; everything without children) is snapped
            // to the nearest signed permutation that fits the offsets. A single bone is then turned onto its
            // partner exactly (a no-op on a symmetric skeleton), so that the mirror's joints land on the mirror
            // images also where the left and right bones differ slightly (the CMU subjects' own skeletons).
            double best = snap;
            const Eigen::Matrix3d cont = l;
            const bool fits = detail::mirror_max_residual(cont, a, b) <= tol;
            const Eigen::Matrix3d* snapped = nullptr;
            for (const auto& p : perms) {
                const double ang = detail::mirror_angle_between(p, cont);
                if (ang < best && (!fits || detail::mirror_max_residual(p, a, b) <= tol)) {
                    best = ang;
                    snapped = &p;
                }
            }
            if (snapped) {
                if (rank == 1) l = rotation_between<double>(*snapped * u, v).toRotationMatrix() * *snapped;
                else if (rank == 0 || !fits || detail::mirror_max_residual(*snapped, a, b) <= 1e-9) l = *snapped;
            }
        }
        out.local[static_cast<std::size_t>(j)] = l;
        out.local[static_cast<std::size_t>(k)] = l.transpose();
        done[static_cast<std::size_t>(j)] = done[static_cast<std::size_t>(k)] = 1;
    }
    // Check the offsets of every joint without a position channel on an axis.
    for (int j = 0; j < n; ++j) {
        const int k = partner(j);
        const Eigen::Vector3d t = out.parent_of(s, j).transpose() * s.offset(k);
        for (int ax = 0; ax < 3; ++ax) {
            if (s.position_dof(j, ax) >= 0) continue;
            const double d = std::abs(t[ax] - s.offset(j)[ax]);
            if (d > tol) {
                char b[160];
                std::snprintf(b, sizeof b, "offsets differ by %.1f cm on axis %c after the reflection (tolerance %.1f cm)",
                              100 * d, static_cast<char>('x' + ax), 100 * tol);
                return make_error(error_code::mismatch,
                                  "mirror: joint '" + s.name(j) + "' does not mirror onto '" + s.name(k) + "': " + b +
                                      "; the skeleton is not left/right symmetric, or a pair is wrong (mirror map)",
                                  name);
            }
        }
    }
    return out;
}

// The mirrored clip with reflections already found (find_mirror_reflections).
inline result<motion_clip> mirror_clip(const motion_clip& clip, const mirror_map& map, const mirror_reflections& refl,
                                       const std::string& name = {}) {
    const skeleton& s = clip.skeleton;
    const int n = s.joint_count();
    if (map.partner.size() != static_cast<std::size_t>(n) || refl.local.size() != static_cast<std::size_t>(n))
        return make_error(error_code::mismatch, "mirror: the mirror map was made for another skeleton", name);
    motion_clip out = clip;
    const std::size_t frames = clip.frame_count();
    for (std::size_t f = 0; f < frames; ++f) {
        const span<const double> src = clip.frame(f);
        span<double> dst = out.frame(f);
        const span<const double> near = f == 0 ? src : span<const double>(out.frame(f - 1));
        for (int j = 0; j < n; ++j) {
            const int k = map.partner[static_cast<std::size_t>(j)];
            const Eigen::Matrix3d& lp = refl.parent_of(s, j);
            const Eigen::Matrix3d r = lp.transpose() * joint_local_rotation<double>(s, k, src) *
                                      refl.local[static_cast<std::size_t>(j)];
            if (!detail::mirror_put_rotation(s, j, r, near, dst))
                return make_error(error_code::unsupported,
                                  "mirror: joint '" + s.name(j) + "' (rotation channels '" + s.rotation_order(j) +
                                      "') cannot hold the mirror of '" + s.name(k) + "''s rotation at frame " +
                                      std::to_string(f),
                                  name);
            if (s.has_position_channels(j)) {
                const Eigen::Vector3d t = lp.transpose() * joint_local_translation<double>(s, k, src);
                for (int ax = 0; ax < 3; ++ax) {
                    const int d = s.position_dof(j, ax);
                    if (d >= 0) dst[static_cast<std::size_t>(d)] = t[ax];
                }
            }
        }
    }
    return out;
}

// The mirrored clip: reflections estimated from the clip itself.
inline result<motion_clip> mirror_clip(const motion_clip& clip, const mirror_map& map, const std::string& name = {}) {
    auto refl = find_mirror_reflections(clip, map, name);
    if (!refl) return refl.err();
    return mirror_clip(clip, map, *refl, name);
}

}  // namespace loco::offline

#endif

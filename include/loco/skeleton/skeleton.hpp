// loco::skeleton: the run-time joint hierarchy read from a BVH file (or built by hand), and loco::motion_clip, a
// skeleton plus a table of frames. Offline type: building it allocates; reading it (the accessors) does not.
//
// Conventions (DESIGN.md 3; other parts rely on them):
// - Joints are stored in file order; parent(j) < j for every joint, -1 for a root. Several roots are allowed.
// - Offsets, end sites and position channel values are in METRES but in the FILE's axes. Rotation channel values are
//   in RADIANS. file_to_world() is a proper rotation (det +1, never a mirror) applied at the root by forward
//   kinematics, so FK output is in loco's world frame (right-handed, z up, metres). The default for Y-up files maps
//   (x, y, z)_file -> (z, x, y)_world: file +Z (forward) -> world +x, file +X (character's left) -> world +y,
//   file +Y (up) -> world +z. unit_scale() is the file's length unit in metres (cm 0.01, CMU 0.056444, m 1).
// - Degrees of freedom (DOFs): joints in file order, each joint's channels in file order; joint j's channels are DOFs
//   first_dof(j) .. first_dof(j) + channel_count(j) - 1. A joint's rotation is the product of its rotation channels
//   in file order as intrinsic rotations: channels "Z Y X" give R = Rz(z) * Ry(y) * Rx(x).
// - Position channels REPLACE the matching component of the joint's offset (they are not added to it). This is what
//   the Bandai Namco files need (every joint has position channels equal to its offset); for the usual root with
//   OFFSET 0 0 0 it is the same as adding.
// - The semantic map (skeleton/semantic.hpp) names the joints the analysis and the foot lock use.
#ifndef LOCO_SKELETON_SKELETON_HPP
#define LOCO_SKELETON_SKELETON_HPP

#include <loco/core/result.hpp>
#include <loco/core/span.hpp>

#include <Eigen/Core>
#include <Eigen/LU>  // determinant

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace loco {

enum class channel_type : std::uint8_t { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

constexpr bool is_position(channel_type c) noexcept { return static_cast<int>(c) < 3; }
constexpr bool is_rotation(channel_type c) noexcept { return static_cast<int>(c) >= 3; }

// The test set_file_to_world asserts and readers check before calling it: finite, orthonormal within 1e-9
// (Frobenius norm of R R^T - I) and det R > 0.
inline bool is_proper_rotation(const Eigen::Matrix3d& r) noexcept {
    return r.allFinite() && (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() <= 1e-9 && r.determinant() > 0;
}
// Axis 0 (x), 1 (y) or 2 (z) of a channel.
constexpr int channel_axis(channel_type c) noexcept { return static_cast<int>(c) % 3; }

// BVH spelling: "Xposition", ..., "Zrotation".
inline const char* to_string(channel_type c) noexcept {
    switch (c) {
        case channel_type::x_position: return "Xposition";
        case channel_type::y_position: return "Yposition";
        case channel_type::z_position: return "Zposition";
        case channel_type::x_rotation: return "Xrotation";
        case channel_type::y_rotation: return "Yrotation";
        case channel_type::z_rotation: return "Zrotation";
    }
    return "?";
}

class skeleton {
public:
    static constexpr int max_channels_per_joint = 6;
    static constexpr double cmu_unit = 0.056444;  // metres per CMU ASF length unit ((1/0.45) * 2.54 / 100)

    skeleton() {
        // Default for Y-up files: (x, y, z)_file -> (z, x, y)_world.
        m_file_to_world << 0, 0, 1, 1, 0, 0, 0, 1, 0;
    }

    // Adds a joint and returns its index. parent is -1 (a root) or an existing joint. offset in metres, file axes.
    // Errors: duplicate name, empty name, bad parent, more than 6 channels, a channel listed twice.
    result<int> add_joint(std::string name, int parent, const Eigen::Vector3d& offset,
                          const std::vector<channel_type>& channels) {
        if (name.empty()) return make_error(error_code::invalid_argument, "joint name is empty");
        if (find_joint(name) >= 0)
            return make_error(error_code::invalid_argument, "duplicate joint name '" + name + "'");
        if (parent < -1 || parent >= joint_count())
            return make_error(error_code::invalid_argument,
                              "joint '" + name + "': parent " + std::to_string(parent) + " does not exist");
        if (channels.size() > static_cast<std::size_t>(max_channels_per_joint))
            return make_error(error_code::invalid_argument, "joint '" + name + "' has more than 6 channels");
        joint j;
        j.name = std::move(name);
        j.parent = parent;
        j.offset = offset;
        j.first_dof = m_dof_count;
        j.channel_count = static_cast<int>(channels.size());
        bool seen[6] = {false, false, false, false, false, false};
        for (std::size_t i = 0; i < channels.size(); ++i) {
            const auto c = channels[i];
            if (seen[static_cast<int>(c)])
                return make_error(error_code::invalid_argument,
                                  "joint '" + j.name + "' lists channel " + to_string(c) + " twice");
            seen[static_cast<int>(c)] = true;
            j.channels[i] = c;
            const int dof = m_dof_count + static_cast<int>(i);
            if (is_position(c)) {
                j.position_dof[static_cast<std::size_t>(channel_axis(c))] = dof;
            } else {
                j.rotation_axis[static_cast<std::size_t>(j.rotation_count)] = static_cast<std::int8_t>(channel_axis(c));
                j.rotation_dof[static_cast<std::size_t>(j.rotation_count)] = dof;
                ++j.rotation_count;
            }
        }
        m_dof_count += j.channel_count;
        m_joints.push_back(std::move(j));
        return joint_count() - 1;
    }

    // Gives joint j an end site (a leaf point without channels), offset in metres, file axes.
    void set_end_site(int j, const Eigen::Vector3d& offset) {
        LOCO_ASSERT(valid(j), "skeleton::set_end_site: joint index out of range");
        at(j).has_end_site = true;
        at(j).end_site = offset;
    }
    void set_offset(int j, const Eigen::Vector3d& offset) {
        LOCO_ASSERT(valid(j), "skeleton::set_offset: joint index out of range");
        at(j).offset = offset;
    }

    int joint_count() const noexcept { return static_cast<int>(m_joints.size()); }
    int dof_count() const noexcept { return m_dof_count; }
    bool valid(int j) const noexcept { return j >= 0 && j < joint_count(); }

    // Index of the joint called `name` (exact, case-sensitive), or -1.
    int find_joint(const std::string& name) const noexcept {
        for (int j = 0; j < joint_count(); ++j)
            if (at(j).name == name) return j;
        return -1;
    }

    const std::string& name(int j) const noexcept { return at(j).name; }
    int parent(int j) const noexcept { return at(j).parent; }
    // Rest offset from the parent (metres, file axes).
    const Eigen::Vector3d& offset(int j) const noexcept { return at(j).offset; }
    int first_dof(int j) const noexcept { return at(j).first_dof; }
    int channel_count(int j) const noexcept { return at(j).channel_count; }
    span<const channel_type> channels(int j) const noexcept {
        return span<const channel_type>(at(j).channels.data(), static_cast<std::size_t>(at(j).channel_count));
    }
    // DOF index of the x/y/z position channel of joint j (axis 0..2), or -1.
    int position_dof(int j, int axis) const noexcept { return at(j).position_dof[static_cast<std::size_t>(axis)]; }
    bool has_position_channels(int j) const noexcept {
        return at(j).position_dof[0] >= 0 || at(j).position_dof[1] >= 0 || at(j).position_dof[2] >= 0;
    }
    // Rotation channels in application order: axis (0..2) and DOF index of the i-th one, i < rotation_count(j).
    int rotation_count(int j) const noexcept { return at(j).rotation_count; }
    int rotation_axis(int j, int i) const noexcept { return at(j).rotation_axis[static_cast<std::size_t>(i)]; }
    int rotation_dof(int j, int i) const noexcept { return at(j).rotation_dof[static_cast<std::size_t>(i)]; }
    // Rotation order as letters in application order, e.g. "ZYX" (empty for a joint without rotation channels).
    std::string rotation_order(int j) const {
        std::string s;
        for (int i = 0; i < rotation_count(j); ++i) s += static_cast<char>('X' + rotation_axis(j, i));
        return s;
    }
    bool has_end_site(int j) const noexcept { return at(j).has_end_site; }
    // End site offset from joint j (metres, file axes); zero when the joint has none.
    const Eigen::Vector3d& end_site(int j) const noexcept { return at(j).end_site; }

    // Proper rotation from file axes to loco world axes (z up). Asserts det = +1 (never a mirror).
    const Eigen::Matrix3d& file_to_world() const noexcept { return m_file_to_world; }
    void set_file_to_world(const Eigen::Matrix3d& r) {
        LOCO_ASSERT(is_proper_rotation(r), "skeleton::set_file_to_world needs a proper rotation (orthonormal, det +1)");
        m_file_to_world = r;
    }
    // File length unit in metres (what the reader multiplied offsets and position channels by).
    double unit_scale() const noexcept { return m_unit_scale; }
    void set_unit_scale(double metres_per_file_unit) noexcept { m_unit_scale = metres_per_file_unit; }

    // Same hierarchy: names, parents, channels and (within tol metres) offsets and end sites.
    bool same_hierarchy(const skeleton& o, double tol = 1e-9) const {
        if (joint_count() != o.joint_count() || dof_count() != o.dof_count()) return false;
        for (int j = 0; j < joint_count(); ++j) {
            const joint& a = at(j);
            const joint& b = o.at(j);
            if (a.name != b.name || a.parent != b.parent || a.channel_count != b.channel_count ||
                a.has_end_site != b.has_end_site)
                return false;
            for (int i = 0; i < a.channel_count; ++i)
                if (a.channels[static_cast<std::size_t>(i)] != b.channels[static_cast<std::size_t>(i)]) return false;
            if ((a.offset - b.offset).cwiseAbs().maxCoeff() > tol) return false;
            if ((a.end_site - b.end_site).cwiseAbs().maxCoeff() > tol) return false;
        }
        return true;
    }

private:
    struct joint {
        std::string name;
        int parent = -1;
        Eigen::Vector3d offset = Eigen::Vector3d::Zero();
        int first_dof = 0;
        int channel_count = 0;
        std::array<channel_type, 6> channels{};
        std::array<int, 3> position_dof{{-1, -1, -1}};
        int rotation_count = 0;
        std::array<std::int8_t, 3> rotation_axis{{0, 0, 0}};
        std::array<int, 3> rotation_dof{{-1, -1, -1}};
        bool has_end_site = false;
        Eigen::Vector3d end_site = Eigen::Vector3d::Zero();
    };
    const joint& at(int j) const noexcept {
        LOCO_ASSERT(valid(j), "skeleton: joint index out of range");
        return m_joints[static_cast<std::size_t>(j)];
    }
    joint& at(int j) noexcept {
        LOCO_ASSERT(valid(j), "skeleton: joint index out of range");
        return m_joints[static_cast<std::size_t>(j)];
    }

    std::vector<joint> m_joints;
    int m_dof_count = 0;
    Eigen::Matrix3d m_file_to_world;
    double m_unit_scale = 1.0;
};

// A skeleton and its frames: one contiguous row-major table, frame f, DOF d at frames[f * dof_count + d]
// (positions in metres, file axes; rotations in radians). frame_time in seconds (> 0).
struct motion_clip {
    loco::skeleton skeleton;
    double frame_time = 1.0 / 30.0;
    std::vector<double> frames;

    std::size_t frame_count() const noexcept {
        const int d = skeleton.dof_count();
        return d > 0 ? frames.size() / static_cast<std::size_t>(d) : 0;
    }
    std::size_t dof_count() const noexcept { return static_cast<std::size_t>(skeleton.dof_count()); }
    span<const double> frame(std::size_t f) const noexcept {
        LOCO_ASSERT(f < frame_count(), "motion_clip::frame: index out of range");
        return span<const double>(frames.data() + f * dof_count(), dof_count());
    }
    span<double> frame(std::size_t f) noexcept {
        LOCO_ASSERT(f < frame_count(), "motion_clip::frame: index out of range");
        return span<double>(frames.data() + f * dof_count(), dof_count());
    }
    double value(std::size_t f, int dof) const noexcept { return frame(f)[static_cast<std::size_t>(dof)]; }
};

}  // namespace loco

#endif

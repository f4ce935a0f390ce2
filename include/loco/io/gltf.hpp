// glTF 2.0 writer: walkers (a skeleton and its channel rows, e.g. a loco::motion_recording or a motion_clip) and
// optional static boxes (walls, a floor) as a binary .glb or as a .gltf (JSON) with its .bin beside it. Offline:
// allocates, returns loco::result; no dependency beyond the standard library and Eigen (the JSON and the binary
// buffer are written here).
//
// Axes. glTF is right-handed, +Y up, metres, and an asset's front faces +Z. loco's world (DESIGN.md 3) is
// right-handed, z up, metres, with a walker at heading theta = 0 facing +x and its left along +y. The proper rotation
// (det +1) used here maps loco world to glTF as
//     (x, y, z)_loco -> (X, Y, Z)_glTF = (y, z, x):   +x (forward at theta = 0) -> +Z,  +y (left) -> +X,  +z (up) -> +Y
// so a walker at theta = 0 walks along glTF +Z with its left along +X (glTF's own convention for a front-facing
// asset). gltf_from_world() is that matrix; a glTF world point p maps back to loco as gltf_from_world()^T p.
//
// Nodes. Each walker is a root node (named after the walker) whose constant rotation is gltf_from_world() *
// skeleton.file_to_world() (the identity for the default Y-up BVH mapping, whose file axes are glTF's), with one node
// per joint under it, parented as in the skeleton and named as its joint. A joint node's local transform is exactly
// the channel row's local transform (skeleton/kinematics.hpp): translation = offset with any position channel
// replacing its component (metres, file axes), rotation = the product of the rotation channels in file order. So the
// glTF world transform of a joint is gltf_from_world() * (loco forward kinematics of the row).
// A joint's translation is animated only where it moves over the clip (its position channels vary); otherwise the node
// carries the constant value (which is the offset, or the position channels where they replace it, as in the Bandai
// files). A joint's rotation is animated where it varies, static otherwise.
//
// Animation. One animation with LINEAR samplers. Key f of a walker (its row f; row 0 is the first recorded frame) is
// at float(f * frame_time) s, made strictly increasing in float32 (a key that would round onto its predecessor is moved
// to the next float). Rotations are unit quaternions (x, y, z, w) with the sign of each key chosen so that it is on
// the short arc from the previous key (q and -q are the same rotation, but a reader that interpolates the stored
// values as they are would turn the joint the long way round between two keys of opposite signs).
//
// Body. One bone per parent-child pair (and per end site): an octahedron from the joint to its child, in a child node
// of the joint (rotation and non-uniform scale place a unit octahedron along the bone), so the body moves with the
// joints in any viewer, without skinning. One material per walker, one for walls, one for the floor.
//
// Files. The writer builds everything in memory, writes a temporary file beside the target and renames it, so a
// failure never leaves a partial file under the target name. A .gltf's buffer is the file with .bin instead of .gltf,
// referenced by its (percent-encoded) file name.
#ifndef LOCO_IO_GLTF_HPP
#define LOCO_IO_GLTF_HPP

#include <loco/runtime/pose.hpp>
#include <loco/core/result.hpp>
#include <loco/core/span.hpp>
#include <loco/io/recording.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/skeleton.hpp>
#include <loco/version.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace loco {

// loco world (z up) -> glTF (Y up): (x, y, z) -> (y, z, x). A proper rotation.
inline Eigen::Matrix3d gltf_from_world() { return gltf_axes::matrix<double>(); }

// One animated walker: a skeleton with its hierarchy and frame_count rows of skeleton.dof_count() channel values
// (row-major; positions in metres, file axes; rotations in radians). The rows are borrowed for the call.
template <class Scalar>
struct gltf_walker {
    std::string name = "walker";
    const skeleton* skel = nullptr;
    double frame_time = 1.0 / 60;  // s between rows, > 0
    span<const Scalar> rows;
    std::array<double, 4> color{{0.12, 0.47, 0.71, 1.0}};  // base colour, linear RGBA in [0, 1]
};

// A static box in loco world: centre (m), size along its own axes (m), turned by yaw (rad, about world z).
struct gltf_box {
    std::string name = "box";
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    Eigen::Vector3d size = Eigen::Vector3d::Ones();
    double yaw = 0;
    bool floor = false;  // floor material (else wall material)
};

struct gltf_options {
    std::vector<gltf_box> boxes;
    std::string animation_name = "walk";
    double bone_width = 0.05;  // m, largest half-width of a bone's octahedron (thinner for short bones)
    std::array<double, 4> wall_color{{0.62, 0.62, 0.66, 1.0}};
    std::array<double, 4> floor_color{{0.85, 0.85, 0.80, 1.0}};
};

// Walls (x0, y0, x1, y1 segments in loco world, metres) as boxes `height` tall and `thickness` thick standing on z = 0.
inline std::vector<gltf_box> gltf_wall_boxes(const std::vector<std::array<double, 4>>& walls, double height = 1.0,
                                             double thickness = 0.08) {
    std::vector<gltf_box> out;
    for (std::size_t i = 0; i < walls.size(); ++i) {
        const auto& w = walls[i];
        const double dx = w[2] - w[0], dy = w[3] - w[1];
        gltf_box b;
        b.name = "wall_" + std::to_string(i);
        b.center = Eigen::Vector3d((w[0] + w[2]) / 2, (w[1] + w[3]) / 2, height / 2);
        b.size = Eigen::Vector3d(std::sqrt(dx * dx + dy * dy) + thickness, thickness, height);
        b.yaw = std::atan2(dy, dx);
        out.push_back(b);
    }
    return out;
}

// A floor slab covering [x0, x1] x [y0, y1] (loco world, metres), its top at z = 0.
inline gltf_box gltf_floor_box(double x0, double y0, double x1, double y1, double thickness = 0.02) {
    gltf_box b;
    b.name = "floor";
    b.center = Eigen::Vector3d((x0 + x1) / 2, (y0 + y1) / 2, -thickness / 2);
    b.size = Eigen::Vector3d(std::abs(x1 - x0), std::abs(y1 - y0), thickness);
    b.floor = true;
    return b;
}

// Key times of `count` frames: t_f = float(t0 + f * frame_time) (computed in double, never accumulated in float),
// strictly increasing (a key that rounds onto or below its predecessor becomes the next float after it).
inline std::vector<float> gltf_key_times(double frame_time, std::size_t count, double t0 = 0) {
    std::vector<float> t(count);
    for (std::size_t f = 0; f < count; ++f) {
        float v = static_cast<float>(t0 + static_cast<double>(f) * frame_time);
        if (f > 0 && !(v > t[f - 1])) v = std::nextafter(t[f - 1], std::numeric_limits<float>::infinity());
        t[f] = v;
    }
    return t;
}

namespace detail {
// path ends in ext (lower case, with its dot), compared case-insensitively.
inline bool gltf_ends_with(const std::string& path, const char* ext) {
    const std::size_t n = std::strlen(ext);
    if (path.size() < n) return false;
    for (std::size_t i = 0; i < n; ++i) {
        char c = path[path.size() - n + i];
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        if (c != ext[i]) return false;
    }
    return true;
}
}  // namespace detail

// true for a path ending in .glb or .gltf (case-insensitive): the files this writer makes.
inline bool is_gltf_path(const std::string& path) {
    return detail::gltf_ends_with(path, ".glb") || detail::gltf_ends_with(path, ".gltf");
}

namespace detail {

inline std::string gltf_num(double v) {
    if (v == 0) return "0";  // also -0
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

inline std::string gltf_string(const std::string& s) {
    std::string o = "\"";
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"') o += "\\\"";
        else if (c == '\\') o += "\\\\";
        else if (c < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            o += b;
        } else o += ch;
    }
    return o + "\"";
}

// RFC 3986 percent-encoding of a relative file name (unreserved characters kept).
inline std::string gltf_uri(const std::string& name) {
    std::string o;
    for (const char ch : name) {
        const auto c = static_cast<unsigned char>(ch);
        if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' ||
            c == '_' || c == '~') {
            o += ch;
        } else {
            char b[4];
            std::snprintf(b, sizeof b, "%%%02X", c);
            o += b;
        }
    }
    return o;
}

inline std::string gltf_color(const std::array<double, 4>& c) {
    std::string s = "[";
    for (std::size_t i = 0; i < 4; ++i) s += (i ? "," : "") + gltf_num(std::min(std::max(c[i], 0.0), 1.0));
    return s + "]";
}

// glTF quaternion (x, y, z, w) as JSON.
inline std::string gltf_quat(const Eigen::Quaterniond& q) {
    return "[" + gltf_num(q.x()) + "," + gltf_num(q.y()) + "," + gltf_num(q.z()) + "," + gltf_num(q.w()) + "]";
}
inline std::string gltf_vec(const Eigen::Vector3d& v) {
    return "[" + gltf_num(v.x()) + "," + gltf_num(v.y()) + "," + gltf_num(v.z()) + "]";
}

// The JSON document and its binary buffer, built together: views and accessors are appended as data is added.
class gltf_builder {
public:
    std::vector<std::uint8_t> bin;
    std::vector<std::string> buffer_views, accessors, meshes, materials, nodes;
    std::vector<std::string> samplers, channels;

    // Appends floats as a new buffer view (4-byte aligned) and an accessor of `type` ("SCALAR", "VEC3", "VEC4");
    // min/max written when asked (required for POSITION and animation inputs). Returns the accessor index.
    int add_floats(const std::vector<float>& v, const char* type, int components, bool min_max, int target = 0) {
        while (bin.size() % 4 != 0) bin.push_back(0);
        const std::size_t off = bin.size();
        bin.resize(off + v.size() * 4);
        if (!v.empty()) std::memcpy(bin.data() + off, v.data(), v.size() * 4);
        std::string bv = "{\"buffer\":0,\"byteOffset\":" + std::to_string(off) +
                         ",\"byteLength\":" + std::to_string(v.size() * 4);
        if (target) bv += ",\"target\":" + std::to_string(target);
        buffer_views.push_back(bv + "}");
        const std::size_t count = v.size() / static_cast<std::size_t>(components);
        std::string a = "{\"bufferView\":" + std::to_string(buffer_views.size() - 1) +
                        ",\"componentType\":5126,\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"";
        if (min_max && count > 0) {
            std::string mn = "[", mx = "[";
            for (int c = 0; c < components; ++c) {
                float lo = v[static_cast<std::size_t>(c)], hi = lo;
                for (std::size_t i = 0; i < count; ++i) {
                    const float x = v[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)];
                    lo = std::min(lo, x);
                    hi = std::max(hi, x);
                }
                mn += (c ? "," : "") + gltf_num(static_cast<double>(lo));
                mx += (c ? "," : "") + gltf_num(static_cast<double>(hi));
            }
            a += ",\"min\":" + mn + "],\"max\":" + mx + "]";
        }
        accessors.push_back(a + "}");
        return static_cast<int>(accessors.size()) - 1;
    }

    int add_material(const std::string& name, const std::array<double, 4>& color) {
        materials.push_back("{\"name\":" + gltf_string(name) + ",\"pbrMetallicRoughness\":{\"baseColorFactor\":" +
                            gltf_color(color) + ",\"metallicFactor\":0,\"roughnessFactor\":0.8}}");
        return static_cast<int>(materials.size()) - 1;
    }

    // A flat-shaded triangle mesh (no indices): faces as triangles of corner positions, counter-clockwise seen from
    // outside; normals from the faces.
    int add_mesh(const std::string& name, const std::vector<std::array<Eigen::Vector3d, 3>>& faces, int material) {
        std::vector<float> pos, nrm;
        for (const auto& f : faces) {
            const Eigen::Vector3d n = (f[1] - f[0]).cross(f[2] - f[0]).normalized();
            for (const auto& p : f)
                for (int k = 0; k < 3; ++k) {
                    pos.push_back(static_cast<float>(p[k]));
                    nrm.push_back(static_cast<float>(n[k]));
                }
        }
        const int ap = add_floats(pos, "VEC3", 3, true, 34962);
        const int an = add_floats(nrm, "VEC3", 3, false, 34962);
        meshes.push_back("{\"name\":" + gltf_string(name) + ",\"primitives\":[{\"attributes\":{\"POSITION\":" +
                         std::to_string(ap) + ",\"NORMAL\":" + std::to_string(an) +
                         "},\"material\":" + std::to_string(material) + "}]}");
        return static_cast<int>(meshes.size()) - 1;
    }

    // A node; `extra` is further JSON members (translation, rotation, scale, mesh, children), each with a leading comma.
    int add_node(const std::string& name, const std::string& extra) {
        nodes.push_back("{\"name\":" + gltf_string(name) + extra + "}");
        return static_cast<int>(nodes.size()) - 1;
    }
    void set_node(int i, const std::string& name, const std::string& extra) {
        nodes[static_cast<std::size_t>(i)] = "{\"name\":" + gltf_string(name) + extra + "}";
    }

    void add_channel(int input, int output, int node, const char* path) {
        samplers.push_back("{\"input\":" + std::to_string(input) + ",\"output\":" + std::to_string(output) +
                           ",\"interpolation\":\"LINEAR\"}");
        channels.push_back("{\"sampler\":" + std::to_string(samplers.size() - 1) + ",\"target\":{\"node\":" +
                           std::to_string(node) + ",\"path\":\"" + path + "\"}}");
    }

    std::string json(const std::vector<int>& scene_nodes, const std::string& animation_name, const std::string& uri) const {
        auto list = [](const std::vector<std::string>& v) {
            std::string s = "[";
            for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ",\n" : "\n") + v[i];
            return s + "]";
        };
        std::string s = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"loco " LOCO_VERSION_STRING "\"},\n";
        s += "\"scene\":0,\"scenes\":[{\"nodes\":[";
        for (std::size_t i = 0; i < scene_nodes.size(); ++i) s += (i ? "," : "") + std::to_string(scene_nodes[i]);
        s += "]}],\n\"nodes\":" + list(nodes) + ",\n";
        if (!meshes.empty()) s += "\"meshes\":" + list(meshes) + ",\n";
        if (!materials.empty()) s += "\"materials\":" + list(materials) + ",\n";
        if (!channels.empty())
            s += "\"animations\":[{\"name\":" + gltf_string(animation_name) + ",\"samplers\":" + list(samplers) +
                 ",\n\"channels\":" + list(channels) + "}],\n";
        s += "\"accessors\":" + list(accessors) + ",\n\"bufferViews\":" + list(buffer_views) + ",\n";
        s += "\"buffers\":[{\"byteLength\":" + std::to_string(bin.size());
        if (!uri.empty()) s += ",\"uri\":" + gltf_string(uri);
        s += "}]}\n";
        return s;
    }
};

// Unit octahedron along +Y from (0, 0, 0) to (0, 1, 0), widest (radius 1 in x and z) at y = 0.2.
inline std::vector<std::array<Eigen::Vector3d, 3>> gltf_octahedron() {
    const Eigen::Vector3d lo(0, 0, 0), hi(0, 1, 0);
    const std::array<Eigen::Vector3d, 4> ring{
        {Eigen::Vector3d(1, 0.2, 0), Eigen::Vector3d(0, 0.2, -1), Eigen::Vector3d(-1, 0.2, 0), Eigen::Vector3d(0, 0.2, 1)}};
    std::vector<std::array<Eigen::Vector3d, 3>> f;
    for (std::size_t i = 0; i < 4; ++i) {
        const Eigen::Vector3d& a = ring[i];
        const Eigen::Vector3d& b = ring[(i + 1) % 4];
        f.push_back({{hi, b, a}});
        f.push_back({{lo, a, b}});
    }
    return f;
}

// Unit cube [-0.5, 0.5]^3.
inline std::vector<std::array<Eigen::Vector3d, 3>> gltf_cube() {
    std::vector<std::array<Eigen::Vector3d, 3>> f;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = -1; side <= 1; side += 2) {
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            n[axis] = side;
            Eigen::Vector3d u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
            u[(axis + 1) % 3] = 1;
            v[(axis + 2) % 3] = 1;
            if (side < 0) std::swap(u, v);  // u x v = n: counter-clockwise seen from outside
            const Eigen::Vector3d c = 0.5 * n;
            const Eigen::Vector3d p00 = c - 0.5 * u - 0.5 * v, p10 = c + 0.5 * u - 0.5 * v, p11 = c + 0.5 * u + 0.5 * v,
                                  p01 = c - 0.5 * u + 0.5 * v;
            f.push_back({{p00, p10, p11}});
            f.push_back({{p00, p11, p01}});
        }
    return f;
}

inline Eigen::Quaterniond gltf_normalized(const Eigen::Matrix3d& r) {
    Eigen::Quaterniond q(r);
    q.normalize();
    return q;
}

// Whole document: JSON (with `uri` as the buffer's uri, empty for GLB) and binary buffer.
struct gltf_document {
    std::string json;
    std::vector<std::uint8_t> bin;
};

template <class Scalar>
result<gltf_document> build_gltf(const std::vector<gltf_walker<Scalar>>& walkers, const gltf_options& opt,
                                 const std::string& uri) {
    if (walkers.empty() && opt.boxes.empty())
        return make_error(error_code::invalid_argument, "glTF: nothing to write (no walker and no box)");
    gltf_builder b;
    std::vector<int> scene;
    const Eigen::Matrix3d m = gltf_from_world();
    for (std::size_t wi = 0; wi < walkers.size(); ++wi) {
        const gltf_walker<Scalar>& w = walkers[wi];
        const std::string who = "glTF: walker '" + w.name + "': ";
        if (!w.skel || w.skel->joint_count() == 0)
            return make_error(error_code::unsupported,
                              who + "no skeleton hierarchy (only joint names), so there are no joints to animate; "
                                    "rebuild or re-save the library with a loco that stores the hierarchy");
        const skeleton& sk = *w.skel;
        const auto dofs = static_cast<std::size_t>(sk.dof_count());
        if (!(w.frame_time > 0) || !std::isfinite(w.frame_time))
            return make_error(error_code::invalid_argument, who + "frame time must be > 0");
        if (dofs == 0 || w.rows.size() % dofs != 0)
            return make_error(error_code::mismatch, who + std::to_string(w.rows.size()) +
                                                        " channel values are not whole rows of " + std::to_string(dofs));
        const std::size_t frames = w.rows.size() / dofs;
        if (frames == 0) return make_error(error_code::invalid_argument, who + "the recording is empty (no frame)");
        for (std::size_t i = 0; i < w.rows.size(); ++i)
            if (!std::isfinite(static_cast<double>(w.rows[i])))
                return make_error(error_code::invalid_argument, who + "frame " + std::to_string(i / dofs) + ", channel " +
                                                                    std::to_string(i % dofs) + " is not finite");
        const int n = sk.joint_count();
        const auto un = static_cast<std::size_t>(n);
        // Local transforms of every frame (double), quaternion signs on the short arc from the previous frame.
        std::vector<Eigen::Vector3d> tr(frames * un);
        std::vector<Eigen::Quaterniond> rot(frames * un);
        std::vector<double> row(dofs);
        for (std::size_t f = 0; f < frames; ++f) {
            for (std::size_t d = 0; d < dofs; ++d) row[d] = static_cast<double>(w.rows[f * dofs + d]);
            const span<const double> r(row.data(), dofs);
            for (int j = 0; j < n; ++j) {
                const std::size_t k = f * un + static_cast<std::size_t>(j);
                tr[k] = loco::joint_local_translation<double>(sk, j, r);
                Eigen::Quaterniond q = gltf_normalized(loco::joint_local_rotation<double>(sk, j, r));
                if (f > 0 && q.coeffs().dot(rot[k - un].coeffs()) < 0) q.coeffs() = -q.coeffs();
                if (f == 0 && q.w() < 0) q.coeffs() = -q.coeffs();
                rot[k] = q;
            }
        }
        std::vector<bool> moves(un, false), turns(un, false);
        for (std::size_t j = 0; j < un; ++j)
            for (std::size_t f = 1; f < frames; ++f) {
                if (sk.has_position_channels(static_cast<int>(j)) && (tr[f * un + j] - tr[j]).cwiseAbs().maxCoeff() > 1e-9)
                    moves[j] = true;
                if ((rot[f * un + j].coeffs() - rot[j].coeffs()).cwiseAbs().maxCoeff() > 1e-9) turns[j] = true;
            }

        const int mat = b.add_material(w.name + "_body", w.color);
        const int bone_mesh = b.add_mesh(w.name + "_bone", gltf_octahedron(), mat);
        const Eigen::Matrix3d root_r = m * sk.file_to_world();
        const int root_node = b.add_node(w.name, "");
        scene.push_back(root_node);
        std::vector<int> node_of(un);
        std::vector<std::vector<int>> kids(un);
        std::vector<int> roots;
        for (int j = 0; j < n; ++j) node_of[static_cast<std::size_t>(j)] = b.add_node(sk.name(j), "");
        for (int j = 0; j < n; ++j) {
            const int p = sk.parent(j);
            (p < 0 ? roots : kids[static_cast<std::size_t>(p)]).push_back(node_of[static_cast<std::size_t>(j)]);
        }
        // Bones: joint -> each child's rest (frame 0) translation, and joint -> end site.
        for (int j = 0; j < n; ++j) {
            std::vector<Eigen::Vector3d> ends;
            for (int c = j + 1; c < n; ++c)
                if (sk.parent(c) == j) ends.push_back(tr[static_cast<std::size_t>(c)]);
            if (sk.has_end_site(j)) ends.push_back(sk.end_site(j));
            int k = 0;
            for (const Eigen::Vector3d& e : ends) {
                const double len = e.norm();
                if (len < 1e-3) continue;  // a zero-length link (a joint at its parent's place): nothing to draw
                const double wd = std::min(opt.bone_width, std::max(0.12 * len, 0.006));
                const Eigen::Quaterniond q = loco::rotation_between<double>(Eigen::Vector3d(0, 1, 0), e);
                const int bn = b.add_node(sk.name(j) + "_bone" + (k ? std::to_string(k) : std::string()),
                                          ",\"rotation\":" + gltf_quat(q) + ",\"scale\":" +
                                              gltf_vec(Eigen::Vector3d(wd, len, wd)) + ",\"mesh\":" + std::to_string(bone_mesh));
                kids[static_cast<std::size_t>(j)].push_back(bn);
                ++k;
            }
        }
        auto children = [](const std::vector<int>& c) {
            if (c.empty()) return std::string();
            std::string s = ",\"children\":[";
            for (std::size_t i = 0; i < c.size(); ++i) s += (i ? "," : "") + std::to_string(c[i]);
            return s + "]";
        };
        {
            const Eigen::Quaterniond q = gltf_normalized(root_r);
            const bool ident = (q.coeffs() - Eigen::Quaterniond::Identity().coeffs()).cwiseAbs().maxCoeff() < 1e-12;
            b.set_node(root_node, w.name, (ident ? std::string() : ",\"rotation\":" + gltf_quat(q)) + children(roots));
        }
        for (int j = 0; j < n; ++j) {
            const auto uj = static_cast<std::size_t>(j);
            std::string e;
            const Eigen::Vector3d t = moves[uj] ? sk.offset(j) : tr[uj];
            if (t.cwiseAbs().maxCoeff() > 0) e += ",\"translation\":" + gltf_vec(t);
            if (!turns[uj] && (rot[uj].coeffs() - Eigen::Quaterniond::Identity().coeffs()).cwiseAbs().maxCoeff() > 0)
                e += ",\"rotation\":" + gltf_quat(rot[uj]);
            b.set_node(node_of[uj], sk.name(j), e + children(kids[uj]));
        }
        // Animation data: one time accessor per walker, shared by its samplers.
        bool any = false;
        for (std::size_t j = 0; j < un; ++j) any = any || moves[j] || turns[j];
        if (any) {
            const int input = b.add_floats(gltf_key_times(w.frame_time, frames), "SCALAR", 1, true);
            std::vector<float> v;
            for (std::size_t j = 0; j < un; ++j) {
                if (moves[j]) {
                    v.clear();
                    for (std::size_t f = 0; f < frames; ++f)
                        for (int c = 0; c < 3; ++c) v.push_back(static_cast<float>(tr[f * un + j][c]));
                    b.add_channel(input, b.add_floats(v, "VEC3", 3, false), node_of[j], "translation");
                }
                if (turns[j]) {
                    v.clear();
                    for (std::size_t f = 0; f < frames; ++f) {
                        const Eigen::Quaterniond& q = rot[f * un + j];
                        for (double c : {q.x(), q.y(), q.z(), q.w()}) v.push_back(static_cast<float>(c));
                    }
                    b.add_channel(input, b.add_floats(v, "VEC4", 4, false), node_of[j], "rotation");
                }
            }
        }
    }
    if (!opt.boxes.empty()) {
        const int wall_mat = b.add_material("wall", opt.wall_color);
        const int floor_mat = b.add_material("floor", opt.floor_color);
        int wall_mesh = -1, floor_mesh = -1;
        for (const gltf_box& bx : opt.boxes) {
            if (!bx.center.allFinite() || !bx.size.allFinite() || !std::isfinite(bx.yaw) || !(bx.size.minCoeff() > 0))
                return make_error(error_code::invalid_argument, "glTF: box '" + bx.name + "' needs a finite centre and yaw and sizes > 0");
            int& mesh = bx.floor ? floor_mesh : wall_mesh;
            if (mesh < 0) mesh = b.add_mesh(bx.floor ? "floor" : "wall", gltf_cube(), bx.floor ? floor_mat : wall_mat);
            const Eigen::Matrix3d rz = Eigen::AngleAxisd(bx.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            const Eigen::Quaterniond q = gltf_normalized(m * rz * m.transpose());
            // The cube's glTF axes (X, Y, Z) are the box's (y, z, x).
            const Eigen::Vector3d s(bx.size.y(), bx.size.z(), bx.size.x());
            scene.push_back(b.add_node(bx.name, ",\"translation\":" + gltf_vec(m * bx.center) + ",\"rotation\":" +
                                                    gltf_quat(q) + ",\"scale\":" + gltf_vec(s) +
                                                    ",\"mesh\":" + std::to_string(mesh)));
        }
    }
    gltf_document doc;
    doc.json = b.json(scene, opt.animation_name, uri);
    doc.bin = std::move(b.bin);
    return doc;
}

inline void gltf_put_u32(std::vector<std::uint8_t>& o, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) o.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xffu));
}

// GLB container: 12-byte header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
inline std::vector<std::uint8_t> gltf_glb(const gltf_document& d) {
    std::string json = d.json;
    while (json.size() % 4 != 0) json += ' ';
    std::vector<std::uint8_t> bin = d.bin;
    while (bin.size() % 4 != 0) bin.push_back(0);
    const std::size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
    std::vector<std::uint8_t> o;
    o.reserve(total);
    gltf_put_u32(o, 0x46546C67u);  // "glTF"
    gltf_put_u32(o, 2);
    gltf_put_u32(o, static_cast<std::uint32_t>(total));
    gltf_put_u32(o, static_cast<std::uint32_t>(json.size()));
    gltf_put_u32(o, 0x4E4F534Au);  // "JSON"
    o.insert(o.end(), json.begin(), json.end());
    if (!bin.empty()) {
        gltf_put_u32(o, static_cast<std::uint32_t>(bin.size()));
        gltf_put_u32(o, 0x004E4942u);  // "BIN\0"
        o.insert(o.end(), bin.begin(), bin.end());
    }
    return o;
}

// Writes `size` bytes to `path` through `path.tmp` and a rename; on failure removes the temporary file.
inline status_result gltf_write_atomic(const std::string& path, const void* data, std::size_t size) {
    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f)
        return make_error(error_code::io_error, std::string("cannot create a file in that folder (") + std::strerror(errno) + ")",
                          path);
    const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
    const bool closed = std::fclose(f) == 0;  // always closed, also after a failed write
    if (!written || !closed) {
        std::remove(tmp.c_str());
        return make_error(error_code::io_error, "write error (disk full?)", path);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        return make_error(error_code::io_error, "cannot replace the file (" + why + ")", path);
    }
    return {};
}

inline std::string gltf_base_name(const std::string& p) {
    const std::size_t s = p.find_last_of('/');
    return s == std::string::npos ? p : p.substr(s + 1);
}

}  // namespace detail

// The walkers and boxes as a GLB file in memory.
template <class Scalar>
result<std::vector<std::uint8_t>> gltf_glb_bytes(const std::vector<gltf_walker<Scalar>>& walkers, const gltf_options& opt = {}) {
    auto d = detail::build_gltf(walkers, opt, std::string());
    if (!d) return d.err();
    return detail::gltf_glb(d.value());
}

// Writes PATH.glb (binary) or PATH.gltf + PATH.bin (the .gltf extension replaced by .bin), chosen by the extension.
// Errors (nothing written under the target names): no hierarchy, an empty or non-finite recording, a bad extension, a
// folder that cannot be written.
template <class Scalar>
status_result write_gltf_file(const std::string& path, const std::vector<gltf_walker<Scalar>>& walkers,
                              const gltf_options& opt = {}) {
    if (!is_gltf_path(path))
        return make_error(error_code::invalid_argument, "a glTF file name ends in .glb (binary) or .gltf (JSON + .bin)", path);
    const bool binary = detail::gltf_ends_with(path, ".glb");
    const std::string bin_path = binary ? std::string() : path.substr(0, path.size() - 5) + ".bin";
    auto d = detail::build_gltf(walkers, opt, binary ? std::string() : detail::gltf_uri(detail::gltf_base_name(bin_path)));
    if (!d) {
        error e = d.err();
        e.file = path;
        return e;
    }
    if (binary) {
        const std::vector<std::uint8_t> glb = detail::gltf_glb(d.value());
        return detail::gltf_write_atomic(path, glb.data(), glb.size());
    }
    if (auto r = detail::gltf_write_atomic(bin_path, d->bin.data(), d->bin.size()); !r) return r;
    if (auto r = detail::gltf_write_atomic(path, d->json.data(), d->json.size()); !r) {
        std::remove(bin_path.c_str());
        return r;
    }
    return {};
}

// Recordings as walkers on the library's skeleton (borrowing their rows), with distinct colours; an error when a
// recording's row width is not the skeleton's.
template <class Scalar>
result<std::vector<gltf_walker<Scalar>>> gltf_walkers_of(const std::vector<const motion_recording<Scalar>*>& recs,
                                                         const motion_library<Scalar>& lib) {
    static const std::array<std::array<double, 4>, 4> colors{{{{0.12, 0.47, 0.71, 1.0}},
                                                              {{0.84, 0.15, 0.16, 1.0}},
                                                              {{0.17, 0.63, 0.17, 1.0}},
                                                              {{0.58, 0.40, 0.74, 1.0}}}};
    const skeleton& h = lib.skeleton().hierarchy;
    std::vector<gltf_walker<Scalar>> ws;
    for (std::size_t i = 0; i < recs.size(); ++i) {
        const motion_recording<Scalar>& r = *recs[i];
        if (h.joint_count() > 0 && r.frame_count() > 0 && r.dofs != static_cast<std::size_t>(h.dof_count()))
            return make_error(error_code::mismatch,
                              "recording '" + r.name + "' and the library's skeleton have different DOF counts");
        gltf_walker<Scalar> w;
        w.name = r.name.empty() ? "walker" + std::to_string(i) : r.name;
        w.skel = &h;
        w.frame_time = r.frame_time;
        w.rows = span<const Scalar>(r.channels.data(), r.channels.size());
        w.color = colors[i % colors.size()];
        ws.push_back(w);
    }
    return ws;
}

// Recordings (one walker each, on the library's skeleton) and boxes as glTF.
template <class Scalar>
status_result write_recording_gltf(const std::string& path, const std::vector<const motion_recording<Scalar>*>& recs,
                                   const motion_library<Scalar>& lib, const gltf_options& opt = {}) {
    auto ws = gltf_walkers_of(recs, lib);
    if (!ws) {
        error e = ws.err();
        e.file = path;
        return e;
    }
    return write_gltf_file(path, ws.value(), opt);
}

// The stage of recordings: a floor under every ground pose and wall end (plus `margin` metres), and the walls
// (x0, y0, x1, y1 segments, loco world) as boxes; for gltf_options::boxes.
template <class Scalar>
std::vector<gltf_box> gltf_stage(const std::vector<const motion_recording<Scalar>*>& recs,
                                 const std::vector<std::array<double, 4>>& walls = {}, double margin = 1.0) {
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    auto grow = [&](double x, double y) {
        x0 = std::min(x0, x); x1 = std::max(x1, x); y0 = std::min(y0, y); y1 = std::max(y1, y);
    };
    for (const auto* r : recs)
        for (const auto& f : r->frames) grow(static_cast<double>(f.ground.x), static_cast<double>(f.ground.y));
    for (const auto& w : walls) {
        grow(w[0], w[1]);
        grow(w[2], w[3]);
    }
    if (!(x1 >= x0) || !std::isfinite(x1 - x0) || !std::isfinite(y1 - y0)) x0 = y0 = x1 = y1 = 0;
    std::vector<gltf_box> out = gltf_wall_boxes(walls);
    out.push_back(gltf_floor_box(x0 - margin, y0 - margin, x1 + margin, y1 + margin));
    return out;
}

// A motion clip (e.g. read from BVH) as glTF.
inline status_result write_clip_gltf(const std::string& path, const motion_clip& clip, const std::string& name = "clip",
                                     const gltf_options& opt = {}) {
    gltf_walker<double> w;
    w.name = name;
    w.skel = &clip.skeleton;
    w.frame_time = clip.frame_time;
    w.rows = span<const double>(clip.frames.data(), clip.frames.size());
    return write_gltf_file(path, std::vector<gltf_walker<double>>{w}, opt);
}

}  // namespace loco

#endif

// glTF files read back by an independent reader, tinygltf (Debian libtinygltf-dev; test-only, linked into this
// executable alone by tests/CMakeLists.txt when CMake finds it; without it this test skips visibly). For each file:
// the node tree is composed here from tinygltf's node TRS and animation values at every key, and each joint's world
// position, mapped back to loco's world (gltf_from_world()^T), must match loco's forward kinematics of the same channel
// row within 1 mm; each bone's tip must sit on its child joint; key times strictly increasing and equal to the
// frames' times; rotation keys unit and on the short arc from the previous key. Skeletons: the synthetic walker
// (recorded by the controller, float and double; also with file axes that are not glTF's), and the shared clips' three (CMU cgspeed 31 joints, CMU-16
// retargeted 19, Bandai 22) straight from their BVH files when the mocap folder is there.
#include <loco/io/bvh.hpp>
#include <loco/io/gltf.hpp>

#include "io/test_gltf_fixture.hpp"
#include "support/test_support.hpp"

#ifdef LOCO_HAVE_TINYGLTF
#include <tiny_gltf.h>
#endif

#include <cmath>
#include <map>
#include <string>
#include <vector>

#ifdef LOCO_HAVE_TINYGLTF
namespace {

// Float values of an accessor (tightly packed FLOAT data, as the writer makes).
std::vector<float> tg_floats(const tinygltf::Model& m, int accessor) {
    const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(accessor));
    REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
    const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
    const tinygltf::Buffer& b = m.buffers.at(static_cast<std::size_t>(v.buffer));
    const auto comps = static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
    const std::size_t n = a.count * comps;
    const std::size_t off = v.byteOffset + a.byteOffset;
    REQUIRE((v.byteStride == 0 || v.byteStride == comps * 4));
    REQUIRE(off + n * 4 <= b.data.size());
    std::vector<float> out(n);
    std::memcpy(out.data(), b.data.data() + off, n * 4);
    return out;
}

struct tg_trs {
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    Eigen::Vector3d s = Eigen::Vector3d::Ones();
    Eigen::Affine3d matrix() const {
        Eigen::Affine3d a = Eigen::Affine3d::Identity();
        a.translate(t);
        a.rotate(r);
        a.scale(s);
        return a;
    }
};

tg_trs tg_node_trs(const tinygltf::Node& n) {
    REQUIRE(n.matrix.empty());  // the writer uses TRS only (animated nodes must)
    tg_trs x;
    if (n.translation.size() == 3) x.t = Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4) x.r = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (n.scale.size() == 3) x.s = Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]);
    return x;
}

struct tg_channel {
    int node = -1;
    bool rotation = false;
    std::vector<float> times, values;
};

// The model's single animation as per-node channels, with the checks on keys.
std::vector<tg_channel> tg_channels(const tinygltf::Model& m) {
    std::vector<tg_channel> out;
    if (m.animations.empty()) return out;
    REQUIRE(m.animations.size() == 1);
    const tinygltf::Animation& an = m.animations[0];
    for (const tinygltf::AnimationChannel& c : an.channels) {
        const tinygltf::AnimationSampler& s = an.samplers.at(static_cast<std::size_t>(c.sampler));
        CHECK(s.interpolation == "LINEAR");
        tg_channel k;
        k.node = c.target_node;
        REQUIRE((c.target_path == "rotation" || c.target_path == "translation"));
        k.rotation = c.target_path == "rotation";
        k.times = tg_floats(m, s.input);
        k.values = tg_floats(m, s.output);
        REQUIRE(k.values.size() == k.times.size() * (k.rotation ? 4u : 3u));
        for (std::size_t i = 1; i < k.times.size(); ++i) REQUIRE(k.times[i] > k.times[i - 1]);
        if (k.rotation)
            for (std::size_t i = 0; i < k.times.size(); ++i) {
                const float* q = &k.values[4 * i];
                const double n2 = double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] + double(q[3]) * q[3];
                REQUIRE(std::abs(n2 - 1) < 1e-6);
                if (i > 0) {
                    const float* p = &k.values[4 * (i - 1)];
                    REQUIRE(double(p[0]) * q[0] + double(p[1]) * q[1] + double(p[2]) * q[2] + double(p[3]) * q[3] >= 0);
                }
            }
        out.push_back(std::move(k));
    }
    return out;
}

// Reads `path` with tinygltf (GLB or .gltf by extension).
tinygltf::Model tg_load(const std::string& path) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    const bool ok = loco::detail::gltf_ends_with(path, ".glb") ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                                                               : loader.LoadASCIIFromFile(&m, &err, &warn, path);
    INFO("tinygltf: " << err << " " << warn);
    REQUIRE(ok);
    CHECK(warn.empty());
    return m;
}

// One walker of a loaded model against loco's FK of its rows: every `stride`-th key (and the last).
template <class Scalar>
void tg_compare(const tinygltf::Model& m, const loco::gltf_walker<Scalar>& w, std::size_t stride = 1) {
    const loco::skeleton& sk = *w.skel;
    const int n = sk.joint_count();
    const auto dofs = static_cast<std::size_t>(sk.dof_count());
    const std::size_t frames = w.rows.size() / dofs;
    // The walker's node: a scene root named after it.
    REQUIRE(m.scenes.size() == 1);
    int root = -1;
    for (int s : m.scenes[0].nodes)
        if (m.nodes.at(static_cast<std::size_t>(s)).name == w.name) root = s;
    REQUIRE_MESSAGE(root >= 0, "no scene root named " << w.name);
    // Parents of the nodes under it; joints found by name.
    std::vector<int> parent(m.nodes.size(), -2);
    std::vector<int> order{root};
    parent[static_cast<std::size_t>(root)] = -1;
    for (std::size_t i = 0; i < order.size(); ++i)
        for (int c : m.nodes[static_cast<std::size_t>(order[i])].children) {
            REQUIRE(parent[static_cast<std::size_t>(c)] == -2);
            parent[static_cast<std::size_t>(c)] = order[i];
            order.push_back(c);
        }
    std::map<std::string, int> by_name;
    for (int i : order) by_name[m.nodes[static_cast<std::size_t>(i)].name] = i;
    std::vector<int> joint_node(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) {
        REQUIRE_MESSAGE(by_name.count(sk.name(j)) == 1, "no node for joint " << sk.name(j));
        joint_node[static_cast<std::size_t>(j)] = by_name[sk.name(j)];
        const int p = sk.parent(j);
        CHECK(parent[static_cast<std::size_t>(joint_node[static_cast<std::size_t>(j)])] ==
              (p < 0 ? root : joint_node[static_cast<std::size_t>(p)]));
    }
    std::vector<tg_channel> ch = tg_channels(m);
    std::vector<tg_channel*> rot_of(m.nodes.size(), nullptr), tr_of(m.nodes.size(), nullptr);
    for (tg_channel& c : ch) (c.rotation ? rot_of : tr_of)[static_cast<std::size_t>(c.node)] = &c;
    std::size_t animated = 0;
    for (int i : order) {
        for (tg_channel* c : {rot_of[static_cast<std::size_t>(i)], tr_of[static_cast<std::size_t>(i)]}) {
            if (!c) continue;
            ++animated;
            REQUIRE(c->times.size() == frames);
            for (std::size_t f = 0; f < frames; ++f)
                REQUIRE(std::abs(double(c->times[f]) - double(f) * w.frame_time) <= 1e-6 * (1 + double(f) * w.frame_time));
        }
    }
    if (frames > 1) CHECK(animated > 0);

    const Eigen::Matrix3d back = loco::gltf_from_world().transpose();
    std::vector<double> row(dofs);
    std::vector<Eigen::Isometry3d> fk(static_cast<std::size_t>(n));
    std::vector<Eigen::Affine3d> world(m.nodes.size());
    double worst = 0, worst_tip = 0;
    std::size_t tips = 0;
    std::vector<std::size_t> keys;
    for (std::size_t f = 0; f < frames; f += stride) keys.push_back(f);
    if (keys.back() != frames - 1) keys.push_back(frames - 1);
    for (const std::size_t f : keys) {
        for (std::size_t d = 0; d < dofs; ++d) row[d] = static_cast<double>(w.rows[f * dofs + d]);
        REQUIRE(loco::forward_kinematics<double>(sk, loco::span<const double>(row), loco::span<Eigen::Isometry3d>(fk)));
        for (int i : order) {
            const auto ui = static_cast<std::size_t>(i);
            tg_trs x = tg_node_trs(m.nodes[ui]);
            if (const tg_channel* c = rot_of[ui]) {
                const float* q = &c->values[4 * f];
                x.r = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
            }
            if (const tg_channel* c = tr_of[ui]) {
                const float* t = &c->values[3 * f];
                x.t = Eigen::Vector3d(t[0], t[1], t[2]);
            }
            const int p = parent[ui];
            world[ui] = p < 0 ? x.matrix() : world[static_cast<std::size_t>(p)] * x.matrix();
        }
        for (int j = 0; j < n; ++j) {
            const Eigen::Vector3d g = back * world[static_cast<std::size_t>(joint_node[static_cast<std::size_t>(j)])].translation();
            worst = std::max(worst, (g - fk[static_cast<std::size_t>(j)].translation()).norm());
        }
        // Bone tips: node "<joint>_bone..." under a joint; its local (0, 1, 0) is the end of the bone, which is the
        // child joint (or the end site) when that child's translation is not animated.
        for (int j = 0; j < n; ++j) {
            const int jn = joint_node[static_cast<std::size_t>(j)];
            std::vector<Eigen::Vector3d> ends;
            bool moving_child = false;
            for (int c = j + 1; c < n; ++c)
                if (sk.parent(c) == j) {
                    moving_child = moving_child || tr_of[static_cast<std::size_t>(joint_node[static_cast<std::size_t>(c)])];
                    ends.push_back(fk[static_cast<std::size_t>(c)].translation());
                }
            if (moving_child) continue;
            if (sk.has_end_site(j)) ends.push_back(fk[static_cast<std::size_t>(j)] * sk.end_site(j));
            for (int c : m.nodes[static_cast<std::size_t>(jn)].children) {
                const tinygltf::Node& bn = m.nodes[static_cast<std::size_t>(c)];
                if (bn.mesh < 0) continue;
                const Eigen::Vector3d tip = back * (world[static_cast<std::size_t>(c)] * Eigen::Vector3d(0, 1, 0));
                double best = 1e9;
                for (const auto& e : ends) best = std::min(best, (tip - e).norm());
                if (ends.empty()) continue;
                worst_tip = std::max(worst_tip, best);
                ++tips;
            }
        }
    }
    MESSAGE(w.name << ": " << n << " joints, " << frames << " keys, largest |glTF - FK| joint position "
                   << worst * 1000 << " mm, bone tip " << worst_tip * 1000 << " mm (" << tips << " bone checks)");
    CHECK(worst < 1e-3);
    CHECK(tips > 0);
    CHECK(worst_tip < 1e-3);
}

template <class Scalar>
loco::gltf_walker<Scalar> tg_walker(const loco::motion_recording<Scalar>& rec, const loco::skeleton& sk) {
    loco::gltf_walker<Scalar> w;
    w.name = rec.name;
    w.skel = &sk;
    w.frame_time = rec.frame_time;
    w.rows = loco::span<const Scalar>(rec.channels.data(), rec.channels.size());
    return w;
}

}  // namespace
#endif

TEST_CASE("gltf read back by tinygltf: the synthetic walker matches forward kinematics (double and float, .glb and .gltf)") {
#ifndef LOCO_HAVE_TINYGLTF
    MESSAGE("SKIPPED: tinygltf not found (Debian: libtinygltf-dev); glTF read-back checks not run");
    std::fprintf(stderr, "loco test: SKIPPED tinygltf read-back checks in %s (tinygltf not found)\n", __FILE__);
#else
    const std::string dir = loco_test::gltf_out_dir();
    {
        const auto a = loco_test::gltf_walk<double>(8.0, 60, "A");
        const auto b = loco_test::gltf_walk<double>(5.0, 30, "B");
        const auto& lib = loco_test::gltf_synthetic_library<double>().lib;
        loco::gltf_options opt;
        opt.boxes = loco::gltf_stage<double>({&a, &b}, {{{0, -1, 5, -1}}});
        for (const char* name : {"/tinygltf_synthetic.glb", "/tinygltf_synthetic.gltf"}) {
            const auto w = loco::write_recording_gltf(dir + name, {&a, &b}, lib, opt);
            REQUIRE_MESSAGE(w.ok(), w.err().to_string());
            const tinygltf::Model m = tg_load(dir + name);
            tg_compare(m, tg_walker(a, lib.skeleton().hierarchy));
            tg_compare(m, tg_walker(b, lib.skeleton().hierarchy));
            CHECK(m.meshes.size() == 4);  // two bodies, the walls, the floor
        }
    }
    {
        // A skeleton whose file axes are not glTF's (file = loco world, z up): the walker's node carries the rotation.
        const auto a = loco_test::gltf_walk<double>(3.0, 30, "z_up");
        loco::skeleton z_up = loco_test::gltf_synthetic_library<double>().lib.skeleton().hierarchy;
        z_up.set_file_to_world(Eigen::Matrix3d::Identity());
        loco::gltf_walker<double> w = tg_walker(a, z_up);
        const auto r = loco::write_gltf_file(dir + "/tinygltf_z_up_file_axes.glb", std::vector<loco::gltf_walker<double>>{w});
        REQUIRE_MESSAGE(r.ok(), r.err().to_string());
        const tinygltf::Model m = tg_load(dir + "/tinygltf_z_up_file_axes.glb");
        tg_compare(m, w);
        CHECK(m.nodes.at(static_cast<std::size_t>(m.scenes.at(0).nodes.at(0))).rotation.size() == 4);
    }
    {
        const auto f = loco_test::gltf_walk<float>(4.0, 50, "float_walker");
        const auto& lib = loco_test::gltf_synthetic_library<float>().lib;
        const auto w = loco::write_recording_gltf(dir + "/tinygltf_synthetic_float.glb", {&f}, lib);
        REQUIRE_MESSAGE(w.ok(), w.err().to_string());
        tg_compare(tg_load(dir + "/tinygltf_synthetic_float.glb"), tg_walker(f, lib.skeleton().hierarchy));
    }
    {
        // 10 minutes at 60 fps: 36000 keys, strictly increasing as read; FK compared every 97th key.
        const auto r = loco_test::gltf_walk<double>(600.0, 60, "long");
        const auto& lib = loco_test::gltf_synthetic_library<double>().lib;
        const auto w = loco::write_recording_gltf(dir + "/tinygltf_synthetic_10min.glb", {&r}, lib);
        REQUIRE_MESSAGE(w.ok(), w.err().to_string());
        tg_compare(tg_load(dir + "/tinygltf_synthetic_10min.glb"), tg_walker(r, lib.skeleton().hierarchy), 97);
    }
#endif
}

TEST_CASE("gltf read back by tinygltf: the shared clips' skeletons (CMU cgspeed 31, CMU-16 19, Bandai 22 joints)") {
#ifndef LOCO_HAVE_TINYGLTF
    MESSAGE("SKIPPED: tinygltf not found (Debian: libtinygltf-dev); glTF read-back checks not run");
#else
    LOCO_REQUIRE_MOCAP(mocap);
    const std::string dir = loco_test::gltf_out_dir();
    struct clip_case {
        const char* file;
        int joints;
        const char* out;
    };
    for (const clip_case& c : {clip_case{"/cmu_cgspeed/16_11.bvh", 31, "/tinygltf_cmu_cgspeed_16_11.glb"},
                               clip_case{"/cmu16_retarget30/16_17_walk_90-degree_left_turn.bvh", 19,
                                         "/tinygltf_cmu16_16_17.gltf"},
                               clip_case{"/bandai/dataset-2_walk-turn-left_normal_003.bvh", 22,
                                         "/tinygltf_bandai_turn_left_003.glb"}}) {
        INFO(std::string(c.file));
        auto clip = loco::read_bvh_file(mocap + c.file);
        REQUIRE_MESSAGE(clip.ok(), clip.err().to_string());
        CHECK(clip->skeleton.joint_count() == c.joints);
        const auto w = loco::write_clip_gltf(dir + c.out, clip.value(), "clip");
        REQUIRE_MESSAGE(w.ok(), w.err().to_string());
        loco::gltf_walker<double> gw;
        gw.name = "clip";
        gw.skel = &clip->skeleton;
        gw.frame_time = clip->frame_time;
        gw.rows = loco::span<const double>(clip->frames.data(), clip->frames.size());
        tg_compare(tg_load(dir + c.out), gw);
    }
#endif
}

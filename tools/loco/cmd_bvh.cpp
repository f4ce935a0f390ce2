// `loco bvh-info FILE...`: one JSON object per line per file describing a BVH clip (or its error).
#include "bvh_flags.hpp"
#include "cli.hpp"

#include <loco/io/bvh.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/skeleton/semantic.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace {

const char* const k_bvh_info_help =
    "print a summary of BVH clips, one JSON object per line per file\n"
    "\n"
    "  --units U       length unit of the files: guess (default; from the rest pose's largest extent),\n"
    "                  m, cm, mm, in, cmu (CMU ASF units, 0.056444 m)\n"
    "  --tpose P       leading T-pose frame: keep (default), drop, detect (drop frame 0 when its rotations are\n"
    "                  whole degrees and frame 1's are not, as in the CMU cgspeed 07/08 files)\n"
    "\n"
    "keys: file, joints (count), dofs, frames (after the T-pose option), frame_time (s), fps, duration (s),\n"
    "      channel_orders (distinct rotation orders in file order, e.g. [\"ZYX\"]), position_channel_joints\n"
    "      (joints with position channels; they replace the offset), semantic (role -> joint name; toe tips\n"
    "      are \"JOINT/End Site\"), units, unit_scale (m per file unit), height_m (z extent of joints and end sites\n"
    "      at the first frame, loco world frame), tpose_detected, tpose_dropped.\n"
    "A file that fails gives {\"file\": ..., \"error\": \"FILE:LINE:COLUMN: reason\"}; the exit status is then 2.";

int run_bvh_info(int argc, char** argv) {
    loco_cli::args a = loco_cli::parse_args(argc, argv, {"--units", "--tpose"});
    if (!a.error.empty()) return loco_cli::usage_error("bvh-info", a.error);
    if (a.positional.empty()) return loco_cli::usage_error("bvh-info", "needs at least one FILE");
    loco::bvh_read_options opt;
    std::string err;
    if (!loco_cli::read_bvh_flags(a, opt, err, "keep")) return loco_cli::usage_error("bvh-info", err);

    int status = loco_cli::exit_ok;
    for (const std::string& file : a.positional) {
        loco::bvh_read_report rep;
        auto r = loco::read_bvh_file(file, opt, &rep);
        loco_cli::json_object o;
        o.add("file", file);
        if (!r.ok()) {
            o.add("error", r.err().to_string());
            o.print();
            status = loco_cli::exit_usage;
            continue;
        }
        const loco::motion_clip& c = *r;
        const loco::skeleton& s = c.skeleton;
        std::vector<std::string> orders, pos_joints;
        for (int j = 0; j < s.joint_count(); ++j) {
            const std::string ord = s.rotation_order(j);
            if (!ord.empty() && std::find(orders.begin(), orders.end(), ord) == orders.end()) orders.push_back(ord);
            if (s.has_position_channels(j)) pos_joints.push_back(s.name(j));
        }
        const loco::semantic_map m = loco::auto_semantic_map(s);
        loco_cli::json_object sem;
        for (std::size_t i = 0; i < loco::semantic_role_count; ++i) {
            const auto role = static_cast<loco::semantic_role>(i);
            if (!m.has(role)) continue;
            std::string name = s.name(m.joint(role));
            if (m[role].end_site) name += "/End Site";
            sem.add(loco::to_string(role), name);
        }
        double height = 0;
        if (c.frame_count() > 0) {
            std::vector<Eigen::Isometry3d> w(static_cast<std::size_t>(s.joint_count()));
            if (loco::forward_kinematics<double>(s, c.frame(0), loco::span<Eigen::Isometry3d>(w))) {
                double lo = 1e300, hi = -1e300;
                for (int j = 0; j < s.joint_count(); ++j) {
                    const double z = w[static_cast<std::size_t>(j)].translation().z();
                    const double ze = loco::end_site_position<double>(s, loco::span<const Eigen::Isometry3d>(w), j).z();
                    lo = std::min({lo, z, ze});
                    hi = std::max({hi, z, ze});
                }
                height = hi - lo;
            }
        }
        o.add("joints", s.joint_count());
        o.add("dofs", s.dof_count());
        o.add("frames", static_cast<unsigned long long>(c.frame_count()));
        o.add("frame_time", c.frame_time);
        o.add("fps", 1.0 / c.frame_time);
        o.add("duration", c.frame_time * static_cast<double>(c.frame_count()));
        o.add("channel_orders", orders);
        o.add("position_channel_joints", pos_joints);
        o.add("semantic", sem);
        o.add("units", loco::to_string(rep.units));
        o.add("unit_scale", s.unit_scale());
        o.add("height_m", height);
        o.add("tpose_detected", rep.tpose_detected);
        o.add("tpose_dropped", rep.tpose_dropped);
        o.print();
    }
    return status;
}

}  // namespace

LOCO_CLI_COMMAND("bvh-info", "bvh-info [--units U] [--tpose P] FILE...", k_bvh_info_help, run_bvh_info);

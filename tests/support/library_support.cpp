// The library-building test helpers compiled once for all the tests: offline::build_library for float and double
// (support/library_builder_instances.hpp) and the functions of support/clip_library.hpp that build or read clips.
#define LOCO_TEST_BUILD_LIBRARY_INSTANTIATE
#include "support/clip_library.hpp"

namespace loco::offline {

LOCO_TEST_BUILD_LIBRARY_INSTANCE(, float)
LOCO_TEST_BUILD_LIBRARY_INSTANCE(, double)

}  // namespace loco::offline

namespace loco_test {

read_clips read_as_tool(const std::vector<std::string>& files) {
    read_clips out;
    for (const auto& f : files) {
        loco::bvh_read_options ro;
        ro.leading_tpose = loco::bvh_tpose::detect;
        loco::bvh_read_report rep;
        auto c = loco::read_bvh_file(f, ro, &rep);
        REQUIRE_MESSAGE(c.ok(), c.err().to_string());
        out.first_time.push_back(rep.tpose_dropped ? c->frame_time : 0.0);
        out.clips.push_back(std::move(*c));
    }
    return out;
}

tool_build build_as_tool(const std::vector<std::string>& files, bool mirror) {
    tool_build out;
    auto [clips, first] = read_as_tool(files);
    loco::offline::builder_options bo;
    bo.all_cycles = true;
    loco::offline::library_builder<double> b(bo);
    for (std::size_t i = 0; i < clips.size(); ++i) {
        loco::offline::builder_clip in;
        in.name = files[i].substr(files[i].rfind('/') + 1);
        in.clip = &clips[i];
        in.first_time = first[i];
        if (auto r = b.add(in); !r) {
            MESSAGE("skipped " << files[i] << ": " << r.err().message);
            continue;
        }
        if (!mirror) continue;
        auto map = loco::offline::make_mirror_map(clips[i].skeleton, {}, files[i]);
        REQUIRE_MESSAGE(map.ok(), map.err().to_string());
        auto m = loco::offline::mirror_clip(clips[i], map.value(), in.name);
        REQUIRE_MESSAGE(m.ok(), m.err().to_string());
        loco::offline::builder_clip mi = in;
        mi.name = in.name + " (mirror)";
        mi.clip = &m.value();
        if (auto rm = b.add(mi); !rm) MESSAGE("skipped the mirror of " << files[i] << ": " << rm.err().message);
    }
    auto lib = b.finish();
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    out.lib = std::move(lib).value();
    out.clips = std::move(clips);
    return out;
}

}  // namespace loco_test

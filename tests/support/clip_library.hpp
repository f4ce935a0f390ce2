// Test helpers that turn clips into a library the way the tests need it again and again: the .bvh files of a
// folder, clips read as `loco build` reads them, a library built from clips and its control space as the tool builds
// it, with every step REQUIREd.
#ifndef LOCO_TESTS_CLIP_LIBRARY_HPP
#define LOCO_TESTS_CLIP_LIBRARY_HPP

#include <loco/io/bvh.hpp>
#include <loco/offline/library_builder.hpp>
#include "support/library_builder_instances.hpp"
#include <loco/offline/mirror.hpp>
#include <loco/runtime/control_space.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cstddef>
#include <dirent.h>
#include <string>
#include <utility>
#include <vector>

namespace loco_test {

// The paths of the .bvh files in `dir`, sorted; none when the folder is missing. With `exclude`: only the files
// whose name does not contain it.
inline std::vector<std::string> bvh_files(const std::string& dir, const std::string& exclude = {}) {
    std::vector<std::string> files;
    if (DIR* d = ::opendir(dir.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string n = e->d_name;
            if (n.size() > 4 && n.substr(n.size() - 4) == ".bvh" && (exclude.empty() || n.find(exclude) == std::string::npos))
                files.push_back(dir + "/" + n);
        }
        ::closedir(d);
    }
    std::sort(files.begin(), files.end());
    return files;
}

// Clips read as `loco build` reads them (a leading T-pose detected and dropped), and for each the time of its first
// kept frame in the file (the dropped frame's length, else 0): what builder_clip::first_time takes.
struct read_clips {
    std::vector<loco::motion_clip> clips;
    std::vector<double> first_time;
};

read_clips read_as_tool(const std::vector<std::string>& files);  // support/library_support.cpp

// A library as `loco build FILES` makes it with the defaults: every cycle, each clip followed by its left/right
// mirror (mirror = false: as `--mirror off`), T-pose detection; a clip (or mirror) the builder cannot use is skipped
// with a MESSAGE, as the tool warns. Samples are named after the files' base names. Also returns the raw clips.
struct tool_build {
    loco::motion_library<double> lib;
    std::vector<loco::motion_clip> clips;
};

tool_build build_as_tool(const std::vector<std::string>& files, bool mirror = true);  // support/library_support.cpp

// The library of `clips` (offline::build_library with `options`): clip i named names[i] (default "clip<i>"), its
// first frame at first_time[i] (default 0). REQUIREs that every clip is accepted.
template <class Scalar>
loco::motion_library<Scalar> library_of(const std::vector<loco::motion_clip>& clips,
                                        const loco::offline::builder_options& options = {},
                                        const std::vector<std::string>& names = {},
                                        const std::vector<double>& first_time = {}) {
    std::vector<loco::offline::builder_clip> in(clips.size());
    for (std::size_t i = 0; i < clips.size(); ++i) {
        in[i].name = i < names.size() ? names[i] : "clip" + std::to_string(i);
        in[i].clip = &clips[i];
        in[i].first_time = i < first_time.size() ? first_time[i] : 0.0;
    }
    auto lib = loco::offline::build_library<Scalar>(in, options);
    REQUIRE_MESSAGE(lib.ok(), lib.err().to_string());
    return std::move(lib).value();
}

// The control space of `lib` as `loco` builds it: signed_forward when the library has backward samples, the
// paper's (v, omega, v_lateral) otherwise. REQUIREs that it builds.
template <class Scalar>
loco::control_space<Scalar> space_of(const loco::motion_library<Scalar>& lib) {
    auto cs = loco::control_space<Scalar>::build(lib, loco::control_space_options_for(lib));
    REQUIRE_MESSAGE(cs.ok(), cs.err().to_string());
    return std::move(cs).value();
}

}  // namespace loco_test

#endif

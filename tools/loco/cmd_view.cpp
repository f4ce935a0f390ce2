// `loco view`: a glTF 2.0 file (.glb, or .gltf with its .bin) as a self-contained HTML viewer page
// (io/gltf_viewer.hpp): data and code inline, opens from the file system with no network and starts playing.
#include "cli.hpp"

#include <loco/io/gltf_viewer.hpp>

#include <cstdio>
#include <string>

namespace {

int run_view(int argc, char** argv) {
    auto a = loco_cli::parse_args(argc, argv, {"-o", "--title"}, {});
    if (!a.error.empty()) return loco_cli::usage_error("view", a.error);
    if (a.positional.size() != 1) return loco_cli::usage_error("view", "expected one .glb or .gltf file");
    if (!a.has("-o")) return loco_cli::usage_error("view", "-o PAGE.html is required");
    const std::string in = a.positional[0], out = a.get("-o");
    auto asset = loco::read_gltf_asset(in);
    if (!asset) {
        std::fprintf(stderr, "loco view: %s\n", asset.err().to_string().c_str());
        return loco_cli::exit_usage;
    }
    const std::size_t slash = in.find_last_of('/');
    if (auto w = loco::write_gltf_viewer(out, asset.value(), a.get("--title", slash == std::string::npos ? in : in.substr(slash + 1)));
        !w) {
        std::fprintf(stderr, "loco view: %s\n", w.err().to_string().c_str());
        return loco_cli::exit_failure;
    }
    loco_cli::json_object j;
    j.add("input", in).add("output", out).add("bytes", static_cast<unsigned long>(asset->bin.size()));
    j.print();
    return loco_cli::exit_ok;
}

}  // namespace

LOCO_CLI_COMMAND("view", "view FILE.glb|FILE.gltf -o PAGE.html [--title T]",
                 "a glTF 2.0 file as one HTML page that plays it: data and code inline, so it opens from the file system\n"
                 "  with no network (any browser, no WebGL needed); play/pause (or space), a time slider, a perspective\n"
                 "  camera (drag to orbit, wheel to zoom) and a top camera, walkers' paths on the floor\n"
                 "  --title T  page title (default: the file name)\n"
                 "  prints one JSON line: input, output, bytes (of the buffer)",
                 run_view);

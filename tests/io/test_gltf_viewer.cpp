// The viewer page (io/gltf_viewer.hpp): reading a .glb or .gltf + .bin back into JSON and buffer, and a page that
// carries both inline (nothing fetched: no URL in it) with its script. The page running in a browser is checked by
// tests/gltf/view_test.js in headless Chromium (.ci/steps/gltf.sh).
#include <loco/io/gltf_viewer.hpp>

#include "io/test_gltf_fixture.hpp"
#include "support/test_support.hpp"

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace {

// Decodes the page's base64 block (whitespace ignored).
std::vector<std::uint8_t> gv_base64_decode(const std::string& s) {
    std::vector<std::uint8_t> out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (const char c : s) {
        int v = -1;
        if (c >= 'A' && c <= 'Z') v = c - 'A';
        else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
        else if (c >= '0' && c <= '9') v = c - '0' + 52;
        else if (c == '+') v = 62;
        else if (c == '/') v = 63;
        if (v < 0) continue;
        acc = (acc << 6) | static_cast<std::uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xffu));
        }
    }
    return out;
}

std::string gv_between(const std::string& s, const std::string& a, const std::string& b) {
    const std::size_t p = s.find(a);
    REQUIRE(p != std::string::npos);
    const std::size_t q = s.find(b, p + a.size());
    REQUIRE(q != std::string::npos);
    return s.substr(p + a.size(), q - p - a.size());
}

}  // namespace

TEST_CASE("gltf viewer: the page carries the glTF JSON and buffer inline, read back from .glb and from .gltf + .bin") {
    const auto rec = loco_test::gltf_walk<double>(2.0, 30, "viewer</script><b>");  // a name that must not end the script
    const auto& lib = loco_test::gltf_synthetic_library<double>().lib;
    auto ws = loco::gltf_walkers_of<double>({&rec}, lib);
    REQUIRE(ws.ok());
    loco::gltf_options opt;
    opt.boxes = loco::gltf_stage<double>({&rec});
    auto doc = loco::detail::build_gltf(ws.value(), opt, std::string());
    REQUIRE(doc.ok());

    char tmpl[] = "/tmp/loco_test_gltf_viewer_XXXXXX";
    REQUIRE(::mkdtemp(tmpl) != nullptr);
    const std::string dir = tmpl;
    REQUIRE(loco::write_gltf_file(dir + "/w.glb", ws.value(), opt).ok());
    REQUIRE(loco::write_gltf_file(dir + "/w x.gltf", ws.value(), opt).ok());
    const auto from_glb = loco::read_gltf_asset(dir + "/w.glb");
    REQUIRE_MESSAGE(from_glb.ok(), from_glb.err().to_string());
    CHECK(from_glb->bin == doc->bin);
    std::string json = from_glb->json;
    while (!json.empty() && json.back() == ' ') json.pop_back();
    CHECK(json == doc->json);
    const auto from_gltf = loco::read_gltf_asset(dir + "/w x.gltf");  // its buffer: "w%20x.bin"
    REQUIRE_MESSAGE(from_gltf.ok(), from_gltf.err().to_string());
    CHECK(from_gltf->bin == doc->bin);

    const std::string html = loco::gltf_viewer_html(from_glb.value(), "a <title> & more");
    CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
    CHECK(html.find("<title>a &lt;title&gt; &amp; more</title>") != std::string::npos);
    // Nothing to fetch: no URL, no external script or style.
    for (const char* s : {"http:", "https:", "src=", "href=", "import "}) CHECK(html.find(s) == std::string::npos);
    // Three scripts (JSON, base64 buffer, code): the walker's name did not close one.
    std::size_t scripts = 0;
    for (std::size_t p = html.find("</script>"); p != std::string::npos; p = html.find("</script>", p + 1)) ++scripts;
    CHECK(scripts == 3);
    CHECK(html.find("viewer<\\/script><b>") != std::string::npos);
    CHECK(gv_base64_decode(gv_between(html, "type=\"application/octet-stream\">", "</script>")) == doc->bin);
    CHECK(html.find("window.loco_viewer") != std::string::npos);

    SUBCASE("errors") {
        CHECK(loco::read_gltf_asset(dir + "/missing.glb").err().code == loco::error_code::io_error);
        loco::gltf_asset a;
        CHECK(loco::write_gltf_viewer(dir + "/no/such/page.html", a, "x").err().code == loco::error_code::io_error);
        { std::ofstream(dir + "/junk.glb") << "not a glTF file"; }
        CHECK_FALSE(loco::read_gltf_asset(dir + "/junk.glb").ok());
    }
}

// `loco quality` end to end on the built-in synthetic library: every measure prints its JSON object, the targets are
// met (--check), the Markdown table is written; bad usage exits 2.
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace {

std::size_t count_with(const loco_test::tool_run& r, const std::string& needle) {
    std::size_t n = 0;
    for (const auto& l : r.lines) n += l.find(needle) != std::string::npos ? 1 : 0;
    return n;
}

}  // namespace

TEST_CASE("loco quality --synthetic: all measures, targets met, table written") {
    if (loco_test::tool_path().empty()) {
        MESSAGE("SKIPPED: the loco tool is not built (LOCO_BUILD_EXAMPLES=OFF)");
        return;
    }
    const std::string table = "loco_test_quality_table.md";
    const loco_test::tool_run r = loco_test::run_tool("quality --synthetic --check --table " + table);
    CHECK(r.status == 0);
    // 9 scripts (the corridor has two agents): 10 recordings x lock off/on, plus the pooled pair and the clips row.
    CHECK(count_with(r, "\"measure\":\"foot_slide\"") == 23);
    CHECK(count_with(r, "\"script\":\"all\",\"foot_lock\":\"on\"") == 1);
    CHECK(count_with(r, "\"script\":\"clips\"") == 1);
    CHECK(count_with(r, "\"measure\":\"leave_one_out\"") == 1);
    CHECK(count_with(r, "\"measure\":\"velocity_tracking\"") == 1);
    CHECK(count_with(r, "\"pass\":false") == 0);
    CHECK(count_with(r, "\"pass\":true") == 3);
    std::ifstream f(table);
    REQUIRE(f.good());
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string md = ss.str();
    CHECK(md.find("| measure | case | foot lock |") == 0);
    CHECK(md.find("leave-one-out RMS") != std::string::npos);
    CHECK(md.find("velocity tracking") != std::string::npos);
    std::remove(table.c_str());
}

TEST_CASE("loco quality: usage errors exit 2") {
    if (loco_test::tool_path().empty()) return;
    CHECK(loco_test::run_tool("quality").status == 2);
    CHECK(loco_test::run_tool("quality --synthetic --only nothing").status == 2);
    CHECK(loco_test::run_tool("quality /nonexistent/library.lib").status == 2);
    CHECK(loco_test::run_tool("quality --synthetic --fps 1").status == 2);
}

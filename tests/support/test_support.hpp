// Helpers shared by loco's tests: where data lives, visible skips, logged seeds.
#ifndef LOCO_TESTS_SUPPORT_HPP
#define LOCO_TESTS_SUPPORT_HPP

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <vector>

namespace loco_test {

inline bool is_directory(const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// The real mocap folder: $LOCO_MOCAP_DIR, else the configured default (../shared/mocap beside the checkout).
// Empty when it does not exist: real-data tests then skip, visibly (LOCO_REQUIRE_MOCAP).
inline std::string mocap_dir() {
    if (const char* env = std::getenv("LOCO_MOCAP_DIR")) return is_directory(env) ? std::string(env) : std::string();
#ifdef LOCO_MOCAP_DIR_DEFAULT
    if (is_directory(LOCO_MOCAP_DIR_DEFAULT)) return LOCO_MOCAP_DIR_DEFAULT;
#endif
    return {};
}

// tests/data in the source tree.
inline std::string data_dir() {
#ifdef LOCO_TEST_DATA_DIR
    return LOCO_TEST_DATA_DIR;
#else
    return "tests/data";
#endif
}

// Path of the built `loco` tool (empty when the tool is not built).
inline std::string tool_path() {
#ifdef LOCO_TOOL_PATH
    return LOCO_TOOL_PATH;
#else
    return {};
#endif
}

// What one run of the loco tool printed on stdout (stderr is discarded), whole and split into lines (a last line
// without a newline included), and its exit status (-1 when it did not exit normally).
struct tool_run {
    int status = -1;
    std::string out;
    std::vector<std::string> lines;
};

// Runs the loco tool with `args`, a shell fragment (quote paths in it), in the folder `dir` when given (else the
// test's own). Requires the tool (see tool_path()).
inline tool_run run_tool(const std::string& args, const std::string& dir = {}) {
    tool_run r;
    const std::string cmd = (dir.empty() ? std::string() : "cd '" + dir + "' && ") + "'" + tool_path() + "' " + args +
                            " 2>/dev/null";
    std::FILE* p = ::popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int st = ::pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::size_t begin = 0;
    while (begin < r.out.size()) {
        const std::size_t end = r.out.find('\n', begin);
        r.lines.push_back(r.out.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
        if (end == std::string::npos) break;
        begin = end + 1;
    }
    return r;
}

// Logs a seed so that a failing randomized test can be replayed.
// The number after "key": in a one-line JSON object (NaN when the key is missing, so that any comparison fails).
inline double json_number(const std::string& line, const std::string& key) {
    const auto p = line.find("\"" + key + "\":");
    if (p == std::string::npos) return std::nan("");
    return std::strtod(line.c_str() + p + key.size() + 3, nullptr);
}

inline std::uint64_t logged_seed(std::uint64_t seed, const char* what) {
    MESSAGE(std::string(what) << ": seed " << seed);
    return seed;
}

}  // namespace loco_test

// Skips the rest of the current test case, visibly, when the real clips are absent.
#define LOCO_REQUIRE_MOCAP(dir_var)                                                                      \
    const std::string dir_var = ::loco_test::mocap_dir();                                                \
    if (dir_var.empty()) {                                                                               \
        MESSAGE("SKIPPED: mocap folder not found (set LOCO_MOCAP_DIR); real-clip checks not run");      \
        std::fprintf(stderr, "loco test: SKIPPED real-clip checks in %s (no mocap folder)\n", __FILE__); \
        return;                                                                                          \
    }

#endif

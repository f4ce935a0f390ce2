// Golden outputs: what the loco tool prints (stdout, stderr and the exit status) for fixed inputs, compared with the
// files in tests/tool/golden/. The cases are the tool's contract with scripts: the JSON of bvh-info on every file of
// the hostile-BVH corpus (tests/data/bad_bvh, accepted and rejected: FILE:LINE:COLUMN: reason), Delaunay cells and
// located weights of small point sets in every affine dimension, and the messages and exit statuses of bad usage.
//
// Each group is one file, tests/tool/golden/<group>.golden: per case a line '$ loco ARGS', then '[exit N]',
// '[stdout]' and the lines printed there, '[stderr]' and its lines. The tool runs in tests/ of the source tree, so
// paths read as data/... and tool/golden/...; a temporary folder reads <TMP>. Numbers compare within a relative
// 1e-12 (a last-bit difference between compilers is not a contract change); everything else compares exactly.
// After an intended change of the output, refresh the files and review the diff:
//     LOCO_UPDATE_GOLDEN=1 ctest --test-dir BUILD -R '^tool\.golden$'
#include "support/test_support.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace golden_outputs {

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
    return s;
}

std::string tests_dir() { return loco_test::data_dir() + "/.."; }

// One case: the tool's arguments as typed in a shell (relative to tests/, <TMP> for the temporary folder).
std::string run_case(const std::string& args, const std::string& tmp) {
    const std::string err_path = tmp + "/stderr.txt";
    const std::string cmd = "cd '" + tests_dir() + "' && '" + loco_test::tool_path() + "' " +
                            replace_all(args, "<TMP>", tmp) + " 2>'" + err_path + "'";
    std::FILE* p = ::popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    std::string out;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int st = ::pclose(p);
    const int status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::string err = slurp(err_path);
    std::remove(err_path.c_str());
    auto block = [&](std::string s) {
        s = replace_all(s, tmp, "<TMP>");
        if (!s.empty() && s.back() != '\n') s += "\n[no newline at the end]\n";
        return s;
    };
    return "$ loco " + args + "\n[exit " + std::to_string(status) + "]\n[stdout]\n" + block(out) + "[stderr]\n" +
           block(err);
}

// Numbers in a text: [-+]digits[.digits][e[-+]digits] or [-+].digits[...].
bool number_at(const std::string& s, std::size_t i, std::size_t& end, double& value) {
    if (i > 0 && (std::isalnum(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '_' || s[i - 1] == '.')) return false;
    std::size_t j = i;
    if (j < s.size() && (s[j] == '-' || s[j] == '+')) ++j;
    const bool digit = j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]));
    const bool dot_digit = j + 1 < s.size() && s[j] == '.' && std::isdigit(static_cast<unsigned char>(s[j + 1]));
    if (!digit && !dot_digit) return false;
    char* stop = nullptr;
    value = std::strtod(s.c_str() + i, &stop);
    end = static_cast<std::size_t>(stop - s.c_str());
    return end > i;
}

// Equal but for numbers that differ by at most a relative 1e-12. On a difference, `where` gets the line.
bool same_but_rounding(const std::string& a, const std::string& b, std::string& where) {
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        std::size_t ei = 0, ej = 0;
        double x = 0, y = 0;
        if (number_at(a, i, ei, x) && number_at(b, j, ej, y)) {
            if (!(x == y || std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)}))) break;
            i = ei;
            j = ej;
            continue;
        }
        if (a[i] != b[j]) break;
        ++i;
        ++j;
    }
    if (i == a.size() && j == b.size()) return true;
    const std::size_t line_start = a.rfind('\n', i == 0 ? 0 : i - 1);
    const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
    where = "expected line " + std::to_string(std::count(a.begin(), a.begin() + static_cast<long>(from), '\n') + 1) +
            ": '" + a.substr(from, a.find('\n', from) - from) + "'";
    return false;
}

void check_group(const std::string& group, const std::string& title, const std::vector<std::string>& cases) {
    if (loco_test::tool_path().empty()) {
        MESSAGE("the loco tool is not built: golden outputs not checked");
        return;
    }
    char tmpl[] = "/tmp/loco_golden_XXXXXX";
    REQUIRE(::mkdtemp(tmpl) != nullptr);
    const std::string tmp = tmpl;
    std::string actual = "# loco golden outputs: " + title +
                         "\n# Refresh: LOCO_UPDATE_GOLDEN=1 ctest --test-dir BUILD -R '^tool\\.golden$' (see "
                         "tests/tool/test_golden.cpp)\n";
    for (const std::string& c : cases) actual += "\n" + run_case(c, tmp);
    // The cases write nothing: the folder is empty again (rmdir fails on a file left behind).
    CHECK_MESSAGE(::rmdir(tmp.c_str()) == 0, "a case of " << group << " left a file in " << tmp);
    const std::string path = tests_dir() + "/tool/golden/" + group + ".golden";
    if (std::getenv("LOCO_UPDATE_GOLDEN")) {
        std::ofstream(path, std::ios::binary) << actual;
        MESSAGE("rewrote " << path);
        return;
    }
    const std::string expected = slurp(path);
    std::string where;
    const bool same = same_but_rounding(expected, actual, where);
    if (!same) {
        const std::string got = tmp + "_" + group + ".actual";
        std::ofstream(got, std::ios::binary) << actual;
        FAIL_CHECK("tool/golden/" << group << ".golden differs (" << where << "); the tool printed " << got
                                  << " (diff it; refresh with LOCO_UPDATE_GOLDEN=1 if the change is intended)");
    }
    CHECK(same);
}

std::vector<std::string> bad_bvh_files() {
    std::vector<std::string> names;
    if (DIR* d = ::opendir((loco_test::data_dir() + "/bad_bvh").c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string n = e->d_name;
            if (n.size() > 4 && n.compare(n.size() - 4, 4, ".bvh") == 0) names.push_back(n);
        }
        ::closedir(d);
    }
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace golden_outputs

TEST_CASE("golden: bvh-info on every file of the hostile-BVH corpus") {
    const auto files = golden_outputs::bad_bvh_files();
    REQUIRE(files.size() >= 50);
    std::vector<std::string> cases;
    for (const auto& f : files) cases.push_back("bvh-info data/bad_bvh/" + f);
    golden_outputs::check_group("bvh_info", "bvh-info on tests/data/bad_bvh", cases);
}

TEST_CASE("golden: delaunay and locate in dimensions 3, 2, 1, with bad point files") {
    golden_outputs::check_group("geometry", "delaunay and locate on tests/tool/golden/*.txt",
                                {"delaunay tool/golden/cube.txt --verify",
                                 "locate tool/golden/cube.txt tool/golden/cube_queries.txt",
                                 "delaunay tool/golden/plane.txt --verify",
                                 "locate tool/golden/plane.txt tool/golden/plane_queries.txt",
                                 "delaunay tool/golden/line.txt",
                                 "delaunay tool/golden/malformed.txt",
                                 "locate tool/golden/cube.txt tool/golden/nonfinite.txt",
                                 "delaunay tool/golden/missing.txt"});
}

TEST_CASE("golden: bad usage gives its message and exit status 2, and writes nothing") {
    golden_outputs::check_group("usage", "bad usage",
                                {"", "nosuch", "synth", "help nosuch", "build -o <TMP>/x.loco",
                                 "build --synthetic --harmonics -1 -o <TMP>/x.loco",
                                 "build -o <TMP>/x.loco data/bad_bvh/reject_empty.bvh --strict",
                                 "synth <TMP>/none.loco --commands <TMP>/none.csv -o <TMP>/out.bvh",
                                 "info data/bad_bvh/accept_zero_frames.bvh", "delaunay", "locate tool/golden/cube.txt"});
}

// The README and docs/ against the tree: the README stays a front door (at most 10 KB), every relative link of
// README.md and docs/*.md resolves (files, folders and #anchors of Markdown headings), every public header
// (include/loco, detail/ folders aside) and every docs/ page is linked from README.md or docs/index.md, no page
// carries history (commit hashes of this repository, CI timings, diaries of attempts), and the README's embedding
// example is the code below, compiled with the tests and run on a library written by `loco build --synthetic`.
//
// README example: the README's first ```cpp block must equal, line for line, the lines between the two
// "README example" markers below. Edit both together.

// README example begin
#include <loco/io/library_io.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include <array>
#include <vector>

// Loads a motion library, then drives one walker for `frames` frames at 60 Hz.
int walk(const char* library_file, int frames) {
    auto lib = loco::load_library<double>(library_file);         // offline: read and check the file
    if (!lib) return 1;                                          // lib.err().to_string(): file and reason
    auto space = loco::control_space<double>::build(*lib);       // offline: triangulate the velocity points
    if (!space) return 1;
    loco::controller_options<double> options;
    options.foot_lock.enabled = true;                            // hold stance feet in place (two-bone IK)
    auto walker = loco::foot_locked_controller<double>::create(*lib, *space, options);  // immutable, shared
    if (!walker) return 1;
    loco::controller_context<double> agent;                      // per agent: phase, ground pose, filter, lock
    if (!walker->resize(agent)) return 1;                        // the only allocation
    std::vector<double> pose(lib->dof_count());                  // your frame row, skeleton DOF order
    loco::root_transform<double> pelvis;                         // pelvis world position and orientation
    for (int frame = 0; frame < frames; ++frame) {
        const std::array<double, 3> input{{1.2, 0.3, 0.0}};      // v (m/s), omega (rad/s), v_lateral (m/s)
        const auto step = walker->step(agent, 1.0 / 60, input, loco::span<double>(pose), pelvis);  // noexcept
        if (step.status == loco::locate_status::rejected) return 2;  // else inside or clamped to the hull
    }
    return 0;
}
// README example end

#include "support/temp_dir.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>

namespace docs_check {

namespace fs = std::filesystem;

fs::path source_root() { return fs::weakly_canonical(fs::path(loco_test::data_dir()) / ".." / ".."); }

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::stringstream ss(text);
    std::string l;
    while (std::getline(ss, l)) lines.push_back(l);
    return lines;
}

std::string rel(const fs::path& p) { return fs::relative(p, source_root()).generic_string(); }

bool is_fence(const std::string& l) {
    std::size_t i = 0;
    while (i < l.size() && i < 3 && l[i] == ' ') ++i;
    return l.compare(i, 3, "```") == 0 || l.compare(i, 3, "~~~") == 0;
}

// The line without its inline code spans (`...`, ``...``): links are not read inside code.
std::string without_code_spans(const std::string& l) {
    std::string out;
    std::size_t i = 0;
    while (i < l.size()) {
        if (l[i] != '`') {
            out += l[i++];
            continue;
        }
        std::size_t n = 0;
        while (i + n < l.size() && l[i + n] == '`') ++n;
        const std::string ticks(n, '`');
        const std::size_t close = l.find(ticks, i + n);
        if (close == std::string::npos) {
            out += l.substr(i);
            break;
        }
        out += ' ';
        i = close + n;
    }
    return out;
}

// GitHub's anchor of a heading: lower case, inline code marks and punctuation dropped (ASCII; letters of other
// scripts are kept), spaces to hyphens; the n-th repeat of an anchor gets "-n".
std::set<std::string> anchors_of(const std::string& text) {
    std::set<std::string> anchors;
    std::map<std::string, int> seen;
    bool fenced = false;
    for (const std::string& l : lines_of(text)) {
        if (is_fence(l)) fenced = !fenced;
        if (fenced || l.empty() || l[0] != '#') continue;
        std::size_t i = 0;
        while (i < l.size() && l[i] == '#') ++i;
        if (i > 6 || i >= l.size() || l[i] != ' ') continue;
        std::string title = l.substr(i + 1);
        // [text](target) -> text
        std::string plain;
        for (std::size_t k = 0; k < title.size(); ++k) {
            if (title[k] == ']' && k + 1 < title.size() && title[k + 1] == '(') {
                const std::size_t close = title.find(')', k);
                k = close == std::string::npos ? title.size() : close;
                continue;
            }
            plain += title[k];
        }
        std::string slug;
        for (char ch : plain) {
            const auto c = static_cast<unsigned char>(ch);
            if (c >= 0x80) slug += ch;
            else if (std::isalnum(c) || ch == '_' || ch == '-') slug += static_cast<char>(std::tolower(c));
            else if (ch == ' ') slug += '-';
        }
        const int n = seen[slug]++;
        anchors.insert(n == 0 ? slug : slug + "-" + std::to_string(n));
    }
    return anchors;
}

struct link {
    int line = 0;
    std::string target;
};

// Link targets of a Markdown file: [text](target), reference definitions "[label]: target", and src="..." of
// inline HTML; fenced code and inline code are skipped.
std::vector<link> links_of(const std::string& text) {
    std::vector<link> links;
    bool fenced = false;
    int number = 0;
    for (const std::string& raw : lines_of(text)) {
        ++number;
        if (is_fence(raw)) {
            fenced = !fenced;
            continue;
        }
        if (fenced) continue;
        const std::string l = without_code_spans(raw);
        for (std::size_t p = l.find("]("); p != std::string::npos; p = l.find("](", p + 2)) {
            std::size_t e = p + 2;
            while (e < l.size() && l[e] != ')' && l[e] != ' ') ++e;
            links.push_back({number, l.substr(p + 2, e - p - 2)});
        }
        if (!l.empty() && l[0] == '[') {
            const std::size_t c = l.find("]: ");
            if (c != std::string::npos) links.push_back({number, l.substr(c + 3, l.find(' ', c + 3) - (c + 3))});
        }
        for (std::size_t p = l.find("src=\""); p != std::string::npos; p = l.find("src=\"", p + 5)) {
            const std::size_t e = l.find('"', p + 5);
            if (e != std::string::npos) links.push_back({number, l.substr(p + 5, e - p - 5)});
        }
    }
    return links;
}

bool is_external(const std::string& t) {
    return t.rfind("http://", 0) == 0 || t.rfind("https://", 0) == 0 || t.rfind("mailto:", 0) == 0;
}

// The Markdown files checked: README.md and docs/*.md.
std::vector<fs::path> pages() {
    std::vector<fs::path> out{source_root() / "README.md"};
    std::vector<fs::path> docs;
    for (const auto& e : fs::directory_iterator(source_root() / "docs"))
        if (e.is_regular_file() && e.path().extension() == ".md") docs.push_back(e.path());
    std::sort(docs.begin(), docs.end());
    out.insert(out.end(), docs.begin(), docs.end());
    return out;
}

// Resolved, canonical targets of the relative links of one page (missing targets go into `broken`).
std::set<fs::path> resolved_links(const fs::path& page, std::vector<std::string>& broken) {
    std::set<fs::path> targets;
    const std::string text = read_text(page);
    for (const link& k : links_of(text)) {
        if (k.target.empty() || is_external(k.target)) continue;
        const std::size_t hash = k.target.find('#');
        const std::string file = k.target.substr(0, hash);
        const std::string anchor = hash == std::string::npos ? std::string() : k.target.substr(hash + 1);
        const fs::path p = file.empty() ? page : fs::weakly_canonical(page.parent_path() / file);
        const std::string where = rel(page) + ":" + std::to_string(k.line) + ": link '" + k.target + "'";
        if (!fs::exists(p)) {
            broken.push_back(where + ": no such file or folder " + rel(p));
            continue;
        }
        targets.insert(p);
        if (!anchor.empty()) {
            if (p.extension() != ".md") {
                broken.push_back(where + ": an anchor into a file that is not Markdown");
            } else if (!anchors_of(read_text(p)).count(anchor)) {
                broken.push_back(where + ": no heading with anchor #" + anchor + " in " + rel(p));
            }
        }
    }
    return targets;
}

// Words of 7 to 40 hexadecimal digits with at least one letter (candidate abbreviated commit hashes).
std::set<std::string> hex_words(const std::string& text) {
    std::set<std::string> words;
    std::size_t i = 0;
    while (i < text.size()) {
        if (!std::isalnum(static_cast<unsigned char>(text[i]))) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < text.size() && std::isalnum(static_cast<unsigned char>(text[j]))) ++j;
        const std::string w = text.substr(i, j - i);
        bool hex = w.size() >= 7 && w.size() <= 40, letter = false;
        for (char ch : w) {
            hex = hex && std::isxdigit(static_cast<unsigned char>(ch)) && !std::isupper(static_cast<unsigned char>(ch));
            letter = letter || std::isalpha(static_cast<unsigned char>(ch));
        }
        if (hex && letter) words.insert(w);
        i = j;
    }
    return words;
}

// Whether `word` names a commit of the repository at `root` (false when git or the repository is missing).
bool is_commit(const fs::path& root, const std::string& word) {
    const std::string cmd = "git -C '" + root.string() + "' rev-parse --verify --quiet '" + word + "^{commit}' >/dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Lines of the first ```cpp block of `text`, and lines between the README example markers of `source`.
std::vector<std::string> first_cpp_block(const std::string& text) {
    std::vector<std::string> out;
    bool in = false;
    for (const std::string& l : lines_of(text)) {
        if (!in && l == "```cpp") {
            in = true;
        } else if (in && l == "```") {
            return out;
        } else if (in) {
            out.push_back(l);
        }
    }
    return {};
}
std::vector<std::string> marked_region(const std::string& source) {
    std::vector<std::string> out;
    bool in = false;
    for (const std::string& l : lines_of(source)) {
        if (l == "// README example begin") in = true;
        else if (l == "// README example end") return out;
        else if (in) out.push_back(l);
    }
    return {};
}

}  // namespace docs_check

TEST_CASE("README.md is a front door of at most 10 KB") {
    const auto size = docs_check::fs::file_size(docs_check::source_root() / "README.md");
    CHECK_MESSAGE(size <= 10240, "README.md is " << size << " bytes; move reference material into docs/");
}

TEST_CASE("every relative link of README.md and docs/*.md resolves") {
    const auto pages = docs_check::pages();
    REQUIRE(pages.size() >= 10);  // README.md and the docs pages: a check of nothing would pass
    std::size_t links = 0;
    for (const auto& page : pages) {
        std::vector<std::string> broken;
        links += docs_check::resolved_links(page, broken).size();
        for (const std::string& b : broken) FAIL_CHECK(b);
    }
    CHECK(links >= 50);
}

TEST_CASE("every public header and every docs page is linked from README.md or docs/index.md") {
    namespace fs = docs_check::fs;
    const fs::path root = docs_check::source_root();
    std::vector<std::string> ignored;
    std::set<fs::path> linked = docs_check::resolved_links(root / "README.md", ignored);
    for (const auto& p : docs_check::resolved_links(root / "docs" / "index.md", ignored)) linked.insert(p);
    int headers = 0;
    for (const auto& e : fs::recursive_directory_iterator(root / "include" / "loco")) {
        if (!e.is_regular_file() || e.path().extension() != ".hpp") continue;
        if (e.path().generic_string().find("/detail/") != std::string::npos) continue;  // private parts
        ++headers;
        if (!linked.count(fs::weakly_canonical(e.path())))
            FAIL_CHECK(docs_check::rel(e.path()) << " is not linked from README.md or docs/index.md: add a row for it to "
                                                    "the header table of docs/index.md");
    }
    CHECK(headers >= 40);
    for (const auto& page : docs_check::pages())
        if (page.filename() != "index.md" && page.filename() != "README.md" && !linked.count(page))
            FAIL_CHECK(docs_check::rel(page) << " is not linked from README.md or docs/index.md");
}

TEST_CASE("README.md and docs/ carry no history: no commit hashes, CI timings or diaries of attempts") {
    namespace fs = docs_check::fs;
    const fs::path root = docs_check::source_root();
    const bool git = std::system(("git -C '" + root.string() + "' rev-parse --git-dir >/dev/null 2>&1").c_str()) == 0;
    if (!git) MESSAGE("SKIPPED the commit-hash check: " << root.string() << " is not a git checkout");
    const char* phrases[] = {"ci time", "this round", "tried and dropped", "tried and reverted", "measured and dropped",
                             "the previous round", "the latest round"};
    for (const auto& page : docs_check::pages()) {
        const std::string text = docs_check::read_text(page);
        const std::string low = docs_check::lower(text);
        for (const char* phrase : phrases)
            if (low.find(phrase) != std::string::npos) FAIL_CHECK(docs_check::rel(page) << " says '" << std::string(phrase) << "'");
        if (git)
            for (const std::string& w : docs_check::hex_words(text))
                if (docs_check::is_commit(root, w)) FAIL_CHECK(docs_check::rel(page) << " names commit " << w);
    }
}

TEST_CASE("the README's embedding example is this file's walk(), and it runs") {
    namespace fs = docs_check::fs;
    const fs::path root = docs_check::source_root();
    const auto readme = docs_check::first_cpp_block(docs_check::read_text(root / "README.md"));
    const auto here = docs_check::marked_region(docs_check::read_text(root / "tests" / "tool" / "test_docs.cpp"));
    REQUIRE(!here.empty());
    if (readme != here) {
        std::size_t i = 0;
        while (i < readme.size() && i < here.size() && readme[i] == here[i]) ++i;
        FAIL_CHECK("the first ```cpp block of README.md differs from the README example region of "
                   "tests/tool/test_docs.cpp at line "
                   << (i + 1) << " of the block:\n    README.md: " << (i < readme.size() ? readme[i] : std::string("(ends)"))
                   << "\n    test_docs: " << (i < here.size() ? here[i] : std::string("(ends)")) << "\nEdit both together.");
    }

    const std::string dir = loco_test::make_temp_dir("docs");
    const std::string lib = dir + "/synthetic.loco";
    const auto built = loco_test::run_tool("build --synthetic -o '" + lib + "'");
    REQUIRE(built.status == 0);
    CHECK(walk(lib.c_str(), 300) == 0);
    CHECK(walk((dir + "/missing.loco").c_str(), 1) == 1);  // a missing file is an error, not a crash
    std::remove(lib.c_str());
    ::rmdir(dir.c_str());
}

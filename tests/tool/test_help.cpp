// docs/tool.md quotes every `loco help` text: this test keeps the two from drifting apart.
//
// Block format in docs/tool.md: a marker line, then a fenced block whose body is exactly what the tool prints on
// stdout (every line, blank ones included; the body ends with the output's last newline):
//
//     <!-- loco help CMD -->          (`<!-- loco help -->` for the overview, `loco help` without a command)
//     ```text
//     ...
//     ```
//
// The commands are the ones the overview lists (the `help` and `version` built-ins aside). Every command needs a
// block and every block a command. After changing a command's help text, adding or removing a command, refresh
// the blocks with
//     LOCO_UPDATE_DOCS=1 ctest --test-dir BUILD -R '^tool\.help$'
// which rewrites the blocks of docs/tool.md in the source tree (and appends a section for a new command at the
// end of the command reference); then review the diff and write the prose around a new block by hand.
#include "support/test_support.hpp"

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace help_docs {

const std::string k_refresh = "LOCO_UPDATE_DOCS=1 ctest --test-dir BUILD -R '^tool\\.help$'";
const char* const k_fence_open = "```text";
const char* const k_fence_close = "```";
// New commands' sections are inserted above this line (or at the end of the file when it is missing).
const char* const k_end_marker = "<!-- end of the command reference -->";

std::string tool_md_path() { return loco_test::data_dir() + "/../../docs/tool.md"; }

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t begin = 0;
    while (begin < text.size()) {
        const std::size_t end = text.find('\n', begin);
        lines.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
        if (end == std::string::npos) break;
        begin = end + 1;
    }
    return lines;
}

std::string marker(const std::string& command) {
    return command.empty() ? std::string("<!-- loco help -->") : "<!-- loco help " + command + " -->";
}

std::string shown(const std::string& command) { return command.empty() ? "loco help" : "loco help " + command; }

// One quoted block: the command ("" for the overview), its body, and the line range [first, last] of the body in
// the file (0-based; last = first - 1 for an empty body).
struct block {
    std::string command;
    std::string body;
    std::size_t first = 0, last = 0;
    std::size_t marker_line = 0;
};

// Parses the blocks of tool.md. Malformed markers (no fence after them, fence never closed) go into `errors`.
std::vector<block> parse_blocks(const std::vector<std::string>& lines, std::vector<std::string>& errors) {
    std::vector<block> blocks;
    const std::string prefix = "<!-- loco help";
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& l = lines[i];
        if (l.compare(0, prefix.size(), prefix) != 0) continue;
        if (l.size() < prefix.size() + 4 || l.compare(l.size() - 4, 4, " -->") != 0) {
            errors.push_back("docs/tool.md:" + std::to_string(i + 1) + ": malformed marker '" + l + "'");
            continue;
        }
        block b;
        std::string name = l.substr(prefix.size(), l.size() - 4 - prefix.size());
        if (!name.empty() && name[0] == ' ') name.erase(0, 1);
        b.command = name;
        b.marker_line = i;
        if (i + 1 >= lines.size() || lines[i + 1] != k_fence_open) {
            errors.push_back("docs/tool.md:" + std::to_string(i + 2) + ": the marker of `" + shown(name) +
                             "` must be followed by a line '" + k_fence_open + "'");
            continue;
        }
        std::size_t j = i + 2;
        while (j < lines.size() && lines[j] != k_fence_close) ++j;
        if (j >= lines.size()) {
            errors.push_back("docs/tool.md:" + std::to_string(i + 2) + ": the block of `" + shown(name) +
                             "` is never closed by a line '" + k_fence_close + "'");
            continue;
        }
        b.first = i + 2;
        b.last = j - 1;
        for (std::size_t k = i + 2; k < j; ++k) b.body += lines[k] + "\n";
        blocks.push_back(b);
        i = j;
    }
    return blocks;
}

// The subcommands listed by the overview: lines "  NAME ..." between "commands:" and the next blank line.
std::vector<std::string> listed_commands(const std::string& overview) {
    std::vector<std::string> names;
    bool in_list = false;
    for (const std::string& l : split_lines(overview)) {
        if (l == "commands:") {
            in_list = true;
            continue;
        }
        if (!in_list) continue;
        if (l.empty()) break;
        if (l.size() > 2 && l[0] == ' ' && l[1] == ' ' && l[2] != ' ') {
            const std::string name = l.substr(2, l.find(' ', 2) - 2);
            if (name != "help" && name != "version") names.push_back(name);
        }
    }
    return names;
}

// Where two texts first differ, for the failure message.
std::string first_difference(const std::string& docs, const std::string& tool) {
    const auto a = split_lines(docs), b = split_lines(tool);
    std::size_t i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
    std::ostringstream os;
    os << "first difference at line " << (i + 1) << " of the block:\n"
       << "    docs/tool.md: " << (i < a.size() ? "'" + a[i] + "'" : std::string("(the block ends here)")) << "\n"
       << "    the tool:     " << (i < b.size() ? "'" + b[i] + "'" : std::string("(the output ends here)"));
    if (a.size() != b.size()) os << "\n    (" << a.size() << " lines in the docs, " << b.size() << " printed)";
    return os.str();
}

// Rewrites tool.md with every block set to `outputs` and a new section for each command without a block.
void update_tool_md(const std::vector<std::string>& lines, const std::vector<block>& blocks,
                    const std::map<std::string, std::string>& outputs, const std::vector<std::string>& missing) {
    std::vector<std::string> out;
    std::size_t i = 0;
    auto append_body = [&out](const std::string& text) {
        for (const std::string& l : split_lines(text)) out.push_back(l);
    };
    for (const block& b : blocks) {
        for (; i < b.first; ++i) out.push_back(lines[i]);
        const auto it = outputs.find(b.command);
        if (it != outputs.end()) append_body(it->second);
        else
            for (std::size_t k = b.first; k < b.last + 1; ++k) out.push_back(lines[k]);  // no such command: kept
        i = b.last + 1;
    }
    std::vector<std::string> tail(lines.begin() + static_cast<std::ptrdiff_t>(i), lines.end());
    std::size_t insert_at = tail.size();
    for (std::size_t k = 0; k < tail.size(); ++k)
        if (tail[k] == k_end_marker) insert_at = k;
    std::vector<std::string> added;
    for (const std::string& c : missing) {
        added.push_back("### `loco " + c + "`");
        added.push_back("");
        added.push_back(marker(c));
        added.push_back(k_fence_open);
        for (const std::string& l : split_lines(outputs.at(c))) added.push_back(l);
        added.push_back(k_fence_close);
        added.push_back("");
    }
    tail.insert(tail.begin() + static_cast<std::ptrdiff_t>(insert_at), added.begin(), added.end());
    out.insert(out.end(), tail.begin(), tail.end());
    std::ofstream f(tool_md_path(), std::ios::binary | std::ios::trunc);
    for (const std::string& l : out) f << l << "\n";
}

}  // namespace help_docs

TEST_CASE("docs/tool.md quotes every `loco help` text exactly") {
    namespace h = help_docs;
    REQUIRE_MESSAGE(!loco_test::tool_path().empty(), "the loco tool is not built");
    const std::string text = h::read_text(h::tool_md_path());
    REQUIRE_MESSAGE(!text.empty(), "cannot read " << h::tool_md_path());
    const std::vector<std::string> lines = h::split_lines(text);
    std::vector<std::string> errors;
    const std::vector<h::block> blocks = h::parse_blocks(lines, errors);
    for (const std::string& e : errors) FAIL_CHECK(e);

    const auto overview = loco_test::run_tool("help");
    REQUIRE(overview.status == 0);
    const std::vector<std::string> commands = h::listed_commands(overview.out);
    // A listing the parser could not read would make this test compare nothing.
    REQUIRE_MESSAGE(commands.size() >= 10, "`loco help` lists only " << commands.size() << " commands:\n" << overview.out);

    std::map<std::string, std::string> outputs{{"", overview.out}};
    for (const std::string& c : commands) {
        const auto r = loco_test::run_tool("help " + c);
        CHECK_MESSAGE(r.status == 0, "`loco help " << c << "` exited with " << r.status);
        outputs[c] = r.out;
    }

    std::map<std::string, const h::block*> by_command;
    for (const h::block& b : blocks) {
        if (by_command.count(b.command))
            FAIL_CHECK("docs/tool.md:" << (b.marker_line + 1) << ": a second block for `" << h::shown(b.command) << "`");
        by_command[b.command] = &b;
    }
    std::vector<std::string> missing;
    int compared = 0;
    bool stale = false;
    for (const auto& [command, output] : outputs) {
        const auto it = by_command.find(command);
        if (it == by_command.end()) {
            if (!command.empty()) missing.push_back(command);
            FAIL_CHECK("docs/tool.md has no block for `" << h::shown(command) << "` (a new command?). Add one with\n    "
                                                            << h::k_refresh << "\nthen describe the command in the prose around it.");
            continue;
        }
        ++compared;
        if (it->second->body != output) {
            stale = true;
            FAIL_CHECK("docs/tool.md:" << (it->second->marker_line + 1) << ": the block for `" << h::shown(command)
                                       << "` differs from what `" << h::shown(command) << "` prints; "
                                       << h::first_difference(it->second->body, output) << "\nRefresh the block with\n    "
                                       << h::k_refresh << "\n(or paste the output of `" << h::shown(command)
                                       << "` between the marker's fences), then review the diff.");
        }
    }
    for (const h::block& b : blocks)
        if (!outputs.count(b.command))
            FAIL_CHECK("docs/tool.md:" << (b.marker_line + 1) << ": a block for `" << h::shown(b.command)
                                       << "`, but the tool has no such command (removed or renamed?): delete that section");
    CHECK(compared == static_cast<int>(outputs.size()));

    const char* update = std::getenv("LOCO_UPDATE_DOCS");
    if (update && std::string(update) == "1" && (stale || !missing.empty()) && errors.empty()) {
        h::update_tool_md(lines, blocks, outputs, missing);
        MESSAGE("LOCO_UPDATE_DOCS=1: rewrote " << h::tool_md_path() << "; review the diff and run the test again");
    }
}

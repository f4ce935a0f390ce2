// `loco`: the command-line face of the library (DESIGN.md 7). Subcommands register themselves (cli.hpp).
#include "cli.hpp"

#include <loco/version.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

void print_overview() {
    std::printf("loco %s: real-time locomotion synthesis from motion capture (v, omega, v_lateral)\n\n", loco::version_string);
    std::printf("usage: loco COMMAND [ARGS...]\n\ncommands:\n");
    auto commands = loco_cli::registry();
    std::sort(commands.begin(), commands.end(),
              [](const loco_cli::command& a, const loco_cli::command& b) { return std::strcmp(a.name, b.name) < 0; });
    std::printf("  %-44s %s\n", "help [COMMAND]", "this overview, or one command's full help");
    std::printf("  %-44s %s\n", "version", "print the version");
    for (const auto& c : commands) {
        std::string first_line = c.help;
        first_line = first_line.substr(0, first_line.find('\n'));
        if (std::strlen(c.synopsis) <= 44)
            std::printf("  %-44s %s\n", c.synopsis, first_line.c_str());
        else
            std::printf("  %s\n  %-44s %s\n", c.synopsis, "", first_line.c_str());
    }
    std::printf("\nexit status: 0 success, 1 failure while running, 2 bad usage or bad input file.\n");
    std::printf("conventions: z up, metres, seconds, radians; theta counter-clockwise; omega > 0 turns left,\n"
                "v_lateral > 0 moves left. JSON output is one object per line; numbers round-trip.\n");
}

const loco_cli::command* find(const char* name) {
    for (const auto& c : loco_cli::registry())
        if (std::strcmp(c.name, name) == 0) return &c;
    return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        print_overview();
        return loco_cli::exit_usage;
    }
    const char* name = argv[1];
    if (!std::strcmp(name, "help") || !std::strcmp(name, "--help") || !std::strcmp(name, "-h")) {
        if (argc >= 3) {
            if (const auto* c = find(argv[2])) {
                std::printf("usage: loco %s\n\n%s\n", c->synopsis, c->help);
                return loco_cli::exit_ok;
            }
            std::fprintf(stderr, "loco: unknown command '%s'\n", argv[2]);
            return loco_cli::exit_usage;
        }
        print_overview();
        return loco_cli::exit_ok;
    }
    if (!std::strcmp(name, "version") || !std::strcmp(name, "--version")) {
        std::printf("loco %s\n", loco::version_string);
        return loco_cli::exit_ok;
    }
    if (const auto* c = find(name)) return c->run(argc - 1, argv + 1);
    std::fprintf(stderr, "loco: unknown command '%s' (see 'loco help')\n", name);
    return loco_cli::exit_usage;
}

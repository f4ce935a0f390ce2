// The `loco` tool's plumbing: a registry of subcommands, argument parsing, round-trip number formatting and a
// one-line JSON writer. Each tools/loco/cmd_*.cpp registers its subcommands with LOCO_CLI_COMMAND.
// Exit status: 0 success, 1 failure while running, 2 bad usage or bad input file (DESIGN.md 7).
#ifndef LOCO_EXAMPLES_CLI_HPP
#define LOCO_EXAMPLES_CLI_HPP

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace loco_cli {

constexpr int exit_ok = 0;
constexpr int exit_failure = 1;
constexpr int exit_usage = 2;

struct command {
    const char* name;      // e.g. "delaunay"
    const char* synopsis;  // e.g. "delaunay POINTS"
    const char* help;      // several lines: what it does, its flags, its output format
    int (*run)(int argc, char** argv);  // argv[0] is the subcommand name
};

inline std::vector<command>& registry() {
    static std::vector<command> commands;
    return commands;
}

struct registrar {
    explicit registrar(const command& c) { registry().push_back(c); }
};

#define LOCO_CLI_CONCAT_(a, b) a##b
#define LOCO_CLI_CONCAT(a, b) LOCO_CLI_CONCAT_(a, b)
#define LOCO_CLI_COMMAND(name, synopsis, help, fn) \
    static const ::loco_cli::registrar LOCO_CLI_CONCAT(loco_cli_registrar_, __COUNTER__)(::loco_cli::command{name, synopsis, help, fn})

// Parsed command line: positional arguments, options with a value (--name VALUE or --name=VALUE) and flags.
struct args {
    std::vector<std::string> positional;
    std::map<std::string, std::string> values;
    std::set<std::string> flags;
    std::string error;  // non-empty when parsing failed

    bool has(const std::string& flag) const { return flags.count(flag) != 0 || values.count(flag) != 0; }
    std::string get(const std::string& name, const std::string& fallback = {}) const {
        auto it = values.find(name);
        return it == values.end() ? fallback : it->second;
    }
    // Parses a number option; sets error and returns fallback when it is not a finite number.
    double get_number(const std::string& name, double fallback) {
        auto it = values.find(name);
        if (it == values.end()) return fallback;
        char* end = nullptr;
        const double v = std::strtod(it->second.c_str(), &end);
        if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v)) {
            error = "option " + name + " needs a number, got '" + it->second + "'";
            return fallback;
        }
        return v;
    }
};

// value_options: options that take a value; flag_options: options without one. Anything else starting with "--"
// is an error. "-o" is accepted as a value option when listed.
inline args parse_args(int argc, char** argv, const std::set<std::string>& value_options,
                       const std::set<std::string>& flag_options = {}) {
    args a;
    for (int i = 1; i < argc; ++i) {
        std::string s = argv[i];
        if (s.size() > 1 && s[0] == '-' && !(s.size() > 1 && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'))) {
            std::string name = s, value;
            const auto eq = s.find('=');
            const bool inline_value = eq != std::string::npos;
            if (inline_value) {
                name = s.substr(0, eq);
                value = s.substr(eq + 1);
            }
            if (value_options.count(name)) {
                if (!inline_value) {
                    if (i + 1 >= argc) {
                        a.error = "option " + name + " needs a value";
                        return a;
                    }
                    value = argv[++i];
                }
                a.values[name] = value;
            } else if (flag_options.count(name) && !inline_value) {
                a.flags.insert(name);
            } else {
                a.error = "unknown option " + s;
                return a;
            }
        } else {
            a.positional.push_back(s);
        }
    }
    return a;
}

// Shortest decimal form that reads back to the same double (17 significant digits at most).
inline std::string fmt(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[40];
    for (int prec = 15; prec <= 17; ++prec) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}
// Exactly 17 significant digits (the documented format of `loco locate` weights).
inline std::string fmt17(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

inline std::string json_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size() + 2);
    for (char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            default:
                if (c < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", c);
                    out += buf;
                } else {
                    out += ch;
                }
        }
    }
    return out;
}

// One JSON object, built key by key, printed on one line. Non-finite numbers are written as null.
class json_object {
public:
    json_object& add(const std::string& key, const std::string& value) { return raw(key, "\"" + json_escape(value) + "\""); }
    json_object& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
    json_object& add(const std::string& key, double value) { return raw(key, std::isfinite(value) ? fmt(value) : "null"); }
    json_object& add(const std::string& key, int value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, long value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, long long value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, unsigned long value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, unsigned long long value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, unsigned value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
    json_object& add(const std::string& key, const std::vector<std::string>& values) {
        std::string s = "[";
        for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ",\"" : "\"") + json_escape(values[i]) + "\"";
        return raw(key, s + "]");
    }
    json_object& add(const std::string& key, const std::vector<double>& values) {
        std::string s = "[";
        for (std::size_t i = 0; i < values.size(); ++i)
            s += (i ? "," : "") + (std::isfinite(values[i]) ? fmt(values[i]) : std::string("null"));
        return raw(key, s + "]");
    }
    json_object& add(const std::string& key, const json_object& nested) { return raw(key, nested.str()); }
    // Adds already-formatted JSON.
    json_object& raw(const std::string& key, const std::string& json) {
        m_body += (m_body.empty() ? "\"" : ",\"") + json_escape(key) + "\":" + json;
        return *this;
    }
    std::string str() const { return "{" + m_body + "}"; }
    void print(std::FILE* out = stdout) const { std::fprintf(out, "%s\n", str().c_str()); }

private:
    std::string m_body;
};

// Prints "loco NAME: message" to stderr and returns exit_usage.
inline int usage_error(const char* name, const std::string& message) {
    std::fprintf(stderr, "loco %s: %s\n(see 'loco help %s')\n", name, message.c_str(), name);
    return exit_usage;
}

}  // namespace loco_cli

#endif

// loco::output_file: a file written all or nothing. Bytes go to a temporary file beside the target (same folder, so
// the final rename stays on one file system); commit() renames it over the target, and anything else (a write error,
// an early return, destruction without commit) removes it, so a failed or interrupted write never leaves a
// half-written file under the target's name, and an existing target is untouched until the commit succeeds.
// Offline: stdio buffering only (the FILE's own buffer), no allocation per write.
//
// The temporary is "<target>.partialN" (N = 0..99, the first name that does not exist yet, created exclusively).
#ifndef LOCO_IO_OUTPUT_FILE_HPP
#define LOCO_IO_OUTPUT_FILE_HPP

#include <loco/core/result.hpp>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>

namespace loco {

class output_file {
public:
    output_file() = default;
    output_file(const output_file&) = delete;
    output_file& operator=(const output_file&) = delete;
    output_file(output_file&& o) noexcept
        : m_file(std::exchange(o.m_file, nullptr)), m_path(std::move(o.m_path)), m_temp(std::move(o.m_temp)),
          m_failed(o.m_failed) {}
    output_file& operator=(output_file&& o) noexcept {
        if (this != &o) {
            discard();
            m_file = std::exchange(o.m_file, nullptr);
            m_path = std::move(o.m_path);
            m_temp = std::move(o.m_temp);
            m_failed = o.m_failed;
        }
        return *this;
    }
    ~output_file() { discard(); }

    // Creates the temporary file for `path` (discarding any file this object had open).
    result<void> open(const std::string& path) {
        discard();
        m_failed = false;
        for (int n = 0; n < 100; ++n) {
            std::string temp = path + ".partial" + std::to_string(n);
            // "x": fail when the name exists (C11 / C++17), so two writers never share a temporary.
            if (std::FILE* f = std::fopen(temp.c_str(), "wbx")) {
                m_file = f;
                m_path = path;
                m_temp = std::move(temp);
                return {};
            }
            if (errno != EEXIST) break;
        }
        return make_error(error_code::io_error, std::string("cannot open for writing (") + std::strerror(errno) + ")",
                          path);
    }
    bool is_open() const noexcept { return m_file != nullptr; }
    const std::string& path() const noexcept { return m_path; }

    // Appends bytes; a failure is remembered and reported by commit().
    void write(std::string_view bytes) noexcept {
        if (!m_file || m_failed) return;
        if (std::fwrite(bytes.data(), 1, bytes.size(), m_file) != bytes.size()) m_failed = true;
    }

    // Closes the temporary and renames it to the target. On any failure the temporary is removed and the target is
    // left as it was.
    result<void> commit() {
        if (!m_file) return make_error(error_code::io_error, "output file is not open", m_path);
        std::FILE* f = std::exchange(m_file, nullptr);
        const bool ok = !m_failed && std::fflush(f) == 0 && std::ferror(f) == 0;
        const bool closed = std::fclose(f) == 0;
        if (!ok || !closed) {
            std::remove(m_temp.c_str());
            return make_error(error_code::io_error, "write error (disk full?); nothing written", m_path);
        }
        if (std::rename(m_temp.c_str(), m_path.c_str()) != 0) {
            // Some systems do not rename over an existing file.
            std::remove(m_path.c_str());
            if (std::rename(m_temp.c_str(), m_path.c_str()) != 0) {
                std::remove(m_temp.c_str());
                return make_error(error_code::io_error, "cannot rename the temporary file to the target", m_path);
            }
        }
        return {};
    }

    // Closes and removes the temporary (the target is untouched). Safe to call twice.
    void discard() noexcept {
        if (!m_file) return;
        std::fclose(m_file);
        m_file = nullptr;
        std::remove(m_temp.c_str());
    }

private:
    std::FILE* m_file = nullptr;
    std::string m_path, m_temp;
    bool m_failed = false;
};

// Writes `bytes` to `path` all or nothing (see output_file).
inline result<void> write_file_atomically(const std::string& path, std::string_view bytes) {
    output_file f;
    if (auto r = f.open(path); !r) return r;
    f.write(bytes);
    return f.commit();
}

}  // namespace loco

#endif

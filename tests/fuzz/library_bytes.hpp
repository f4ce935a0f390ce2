// Test helper shared by the library-file fuzzer and tests/io/test_library_io_bounds.cpp: re-seal a library file's
// header after its payload was changed, so a mutated payload gets past the size and checksum checks and reaches the
// payload reader (io/library_io.hpp documents the header: u64 payload size at byte 24, u64 FNV-1a checksum at 32).
#ifndef LOCO_TESTS_FUZZ_LIBRARY_BYTES_HPP
#define LOCO_TESTS_FUZZ_LIBRARY_BYTES_HPP

#include <loco/io/library_io.hpp>

#include <cstdint>
#include <string>

namespace loco_test {

inline void put_u64_le(std::string& bytes, std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xffu);
}

// Rewrites the payload size and checksum of `bytes` (at least a header long) to match the bytes after the header.
inline void reseal_library(std::string& bytes) {
    if (bytes.size() < loco::library_header_size) return;
    const std::size_t n = bytes.size() - loco::library_header_size;
    put_u64_le(bytes, 24, n);
    put_u64_le(bytes, 32,
               loco::detail::fnv1a64(reinterpret_cast<const unsigned char*>(bytes.data()) + loco::library_header_size, n));
}

}  // namespace loco_test

#endif

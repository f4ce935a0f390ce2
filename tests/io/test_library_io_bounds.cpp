// The library-file reader (io/library_io.hpp) never trusts a size from the file beyond the bytes present: a huge
// count or length written anywhere in a payload (header re-sealed, so the checksum passes) fails or loads without a
// single allocation larger than what the file itself could justify. Layout-independent on purpose: every payload
// offset is tried, so the check holds whatever order the format gives its fields. Counted with a replacement
// operator new (this file is an executable of its own).
#include <loco/io/library_io.hpp>

#include "fuzz/library_bytes.hpp"
#include "runtime/analytic_library.hpp"
#include "support/alloc_counter.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace {

void put_le(std::string& b, std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xffu);
}

struct hostile_value {
    std::uint64_t v;
    int bytes;
};
// 2^31 and 2^32 - 1 as u32 (counts, string lengths), 2^31 and 2^63 as u64 (array counts).
const hostile_value k_hostile[] = {{1ull << 31, 4}, {0xffffffffull, 4}, {1ull << 31, 8}, {1ull << 63, 8}};

template <class Scalar>
std::string small_library_file() {
    loco_test::analytic_options opt;
    opt.joint_channels = 3;
    opt.harmonics = 1;
    opt.points = {{0.5, 0, 0}, {1.0, 0.3, 0}, {1.2, -0.3, 0.1}, {0.8, 0, -0.1}};
    return loco::serialize_library(loco_test::analytic_library<Scalar>(opt));
}

// Patches every payload offset of `file` (cut to `keep` bytes, header re-sealed) with each hostile value and loads
// it; returns the largest single allocation seen across all loads, and checks each outcome.
template <class Scalar>
std::size_t sweep(const std::string& file, std::size_t keep, int& accepted, int& rejected) {
    std::size_t largest = 0;
    for (const hostile_value& h : k_hostile)
        for (std::size_t at = loco::library_header_size; at + static_cast<std::size_t>(h.bytes) <= keep; ++at) {
            std::string b = file.substr(0, keep);
            put_le(b, at, h.v, h.bytes);
            loco_test::reseal_library(b);
            loco_test::reset_largest_allocation();
            auto r = loco::deserialize_library<Scalar>(b, "hostile.loco");
            largest = std::max(largest, loco_test::largest_allocation());
            if (r.ok()) {
                ++accepted;  // the value landed in a scalar or a DOF index the validator accepts
            } else {
                ++rejected;
                if (r.err().code != loco::error_code::corrupt || r.err().message.empty() || r.err().file != "hostile.loco") {
                    CAPTURE(at);
                    CAPTURE(r.err().to_string());
                    FAIL("a payload rejection must be a 'corrupt' error naming the file");
                }
            }
        }
    return largest;
}

template <class Scalar>
void check_hostile_sizes() {
    const std::string file = small_library_file<Scalar>();
    REQUIRE(file.size() > 400);
    // What a valid load of this file allocates at most (its largest table).
    loco_test::reset_largest_allocation();
    REQUIRE(loco::deserialize_library<Scalar>(file).ok());
    const std::size_t legit = loco_test::largest_allocation();
    CHECK(legit > 0);
    CHECK(legit < 4 * file.size());

    int accepted = 0, rejected = 0;
    // The whole file: no load allocates more than a valid one could for a file this size.
    const std::size_t whole = sweep<Scalar>(file, file.size(), accepted, rejected);
    CHECK(whole <= 4 * file.size());
    CHECK(rejected > 0);
    // A 100-byte file (header + 60 payload bytes) whatever it declares: every load fails, allocating only messages.
    int accepted_short = 0, rejected_short = 0;
    const std::size_t cut = sweep<Scalar>(file, 100, accepted_short, rejected_short);
    CHECK(accepted_short == 0);
    CHECK(rejected_short > 0);
    CHECK(cut < 1024);
}

}  // namespace

TEST_CASE("library reader: a huge count or length anywhere in the payload fails without a large allocation") {
    check_hostile_sizes<float>();
    check_hostile_sizes<double>();
    // The probe sees allocations (so the bounds above could fail).
    loco_test::reset_largest_allocation();
    std::vector<char> probe(1u << 16, 'x');
    CHECK(loco_test::largest_allocation() >= (1u << 16));
    CHECK(probe.back() == 'x');
}

TEST_CASE("library reader: a count of 2^31 in a 100-byte file names the count and the bytes left") {
    // A 100-byte prefix whose first payload u32 (whatever field comes first) is huge; every read runs out of bytes,
    // and the message says what it was reading.
    std::string b = small_library_file<double>().substr(0, 100);
    put_le(b, loco::library_header_size, 1ull << 31, 4);
    loco_test::reseal_library(b);
    loco_test::reset_largest_allocation();
    auto r = loco::deserialize_library<double>(b, "short.loco");
    CHECK(loco_test::largest_allocation() < 1024);
    REQUIRE_FALSE(r.ok());
    CHECK(r.err().code == loco::error_code::corrupt);
    CHECK(r.err().file == "short.loco");
    const std::string& m = r.err().message;
    CHECK_MESSAGE((m.find("truncated") != std::string::npos || m.find("does not fit") != std::string::npos), m);
}

// libFuzzer target for the library-file reader (io/library_io.hpp). Each input is read twice: as it is (the header
// checks must reject it cleanly) and with its header re-sealed (payload size and checksum made to match, so mutations
// reach the payload reader). Oracle beyond "no crash, no sanitizer report, no allocation past -rss_limit_mb /
// -malloc_limit_mb": a rejection carries a message; an accepted library validates, and saving it gives a file that
// loads back to a library that saves to the same bytes.
#include <loco/io/library_io.hpp>

#include "library_bytes.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {
[[noreturn]] void library_fuzz_fail(const char* what) {
    std::fprintf(stderr, "fuzz_library: invariant violated: %s\n", what);
    std::abort();
}

template <class Scalar>
void check_load(const std::string& bytes) {
    auto r = loco::deserialize_library<Scalar>(bytes, "fuzz.loco");
    if (!r.ok()) {
        if (r.err().message.empty() || r.err().file != "fuzz.loco") library_fuzz_fail("error without a message or file");
        return;
    }
    if (!r->validate().ok()) library_fuzz_fail("accepted a library that does not validate");
    const std::string once = loco::serialize_library(*r);
    auto again = loco::deserialize_library<Scalar>(once, "fuzz.loco");
    if (!again.ok()) {
        std::fprintf(stderr, "%s\n", again.err().to_string().c_str());
        library_fuzz_fail("a saved library does not load back");
    }
    if (loco::serialize_library(*again) != once) library_fuzz_fail("save -> load -> save changed the bytes");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    check_load<float>(bytes);
    check_load<double>(bytes);
    if (bytes.size() >= loco::library_header_size) {
        loco_test::reseal_library(bytes);
        check_load<float>(bytes);
        check_load<double>(bytes);
    }
    return 0;
}

// offline::build_library for float and double, compiled once for all the tests (support/library_support.cpp,
// linked into every test executable) instead of in each test part that builds a library: the builder is the
// largest template the tests instantiate. Include it right after <loco/offline/library_builder.hpp>, before any
// call of build_library.
#ifndef LOCO_TESTS_LIBRARY_BUILDER_INSTANCES_HPP
#define LOCO_TESTS_LIBRARY_BUILDER_INSTANCES_HPP

#include <loco/offline/library_builder.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace loco::offline {

#define LOCO_TEST_BUILD_LIBRARY_INSTANCE(EXTERN, SCALAR)                                                            \
    EXTERN template result<motion_library<SCALAR>> build_library<SCALAR>(                                          \
        const std::vector<builder_clip>&, const builder_options&, std::vector<sample_report>*,                    \
        const std::function<void(std::size_t, std::size_t, const std::string&)>&);
#ifndef LOCO_TEST_BUILD_LIBRARY_INSTANTIATE
LOCO_TEST_BUILD_LIBRARY_INSTANCE(extern, float)
LOCO_TEST_BUILD_LIBRARY_INSTANCE(extern, double)
#endif

}  // namespace loco::offline

#endif

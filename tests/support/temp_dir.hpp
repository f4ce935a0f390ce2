// A fresh folder for a test's files, made once per call: /tmp/loco_test_<name>_XXXXXX (mkdtemp). It is left in place
// after the run, for a look at what the test wrote.
#ifndef LOCO_TESTS_TEMP_DIR_HPP
#define LOCO_TESTS_TEMP_DIR_HPP

#include <doctest/doctest.h>

#include <cstdlib>
#include <string>

namespace loco_test {

inline std::string make_temp_dir(const std::string& name) {
    std::string path = "/tmp/loco_test_" + name + "_XXXXXX";
    REQUIRE_MESSAGE(::mkdtemp(&path[0]) != nullptr, "cannot make a folder like " << path);
    return path;
}

}  // namespace loco_test

#endif

// The built-in library of `loco demo` (and of commands run without a library file): the synthetic walker's default
// clip set (offline/synthetic_library.hpp) built into a motion library in memory (about 0.3 s). SYNTHETIC:
// procedural motion, not motion capture.
#ifndef LOCO_EXAMPLES_BUILTIN_LIBRARY_HPP
#define LOCO_EXAMPLES_BUILTIN_LIBRARY_HPP

#include <loco/core/result.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/runtime/motion_library.hpp>

namespace loco_cli {

inline loco::result<loco::motion_library<double>> builtin_library() { return loco::offline::build_synthetic_library<double>(); }

}  // namespace loco_cli

#endif

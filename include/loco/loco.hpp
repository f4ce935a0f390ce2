// loco umbrella header: includes every public part of the library. Engines that only play a saved library may
// include loco/runtime/... and loco/io/... alone (DESIGN.md 2).
#ifndef LOCO_LOCO_HPP
#define LOCO_LOCO_HPP

#include <loco/fwd.hpp>
#include <loco/version.hpp>
#include <loco/core/core.hpp>
// Each part adds its own umbrella line below (geometry, signal, skeleton, io, offline, runtime, planning).
#include <loco/geometry/geometry.hpp>
#include <loco/signal/signal.hpp>
#include <loco/skeleton/skeleton.hpp>
#include <loco/skeleton/semantic.hpp>
#include <loco/skeleton/kinematics.hpp>
#include <loco/io/bvh.hpp>
#include <loco/io/library_io.hpp>
#include <loco/offline/offline.hpp>
#include <loco/runtime/runtime.hpp>
#include <loco/planning/path.hpp>
#include <loco/planning/feasibility.hpp>
#include <loco/planning/scenarios.hpp>
#include <loco/planning/goal.hpp>
#include <loco/io/recording.hpp>
#include <loco/io/motion_output.hpp>
#include <loco/io/gltf.hpp>
#include <loco/io/gltf_viewer.hpp>
#include <loco/runtime/foot_lock.hpp>
#include <loco/offline/quality.hpp>

#endif

// All of loco/runtime: the real-time controller and what it needs (DESIGN.md §2).
#ifndef LOCO_RUNTIME_RUNTIME_HPP
#define LOCO_RUNTIME_RUNTIME_HPP
#include <loco/runtime/blend.hpp>
#include <loco/runtime/control_space.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/crowd.hpp>
#include <loco/runtime/input_filter.hpp>
#include <loco/runtime/motion_library.hpp>
#include <loco/runtime/pose.hpp>
#include <loco/runtime/root_motion.hpp>
#include <loco/skeleton/skeleton_policy.hpp>
#endif

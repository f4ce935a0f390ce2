// All of loco/offline: gait events, cycle extraction, velocities, mirroring, the library builder, the synthetic
// walker (the quality measures: offline/quality.hpp).
#ifndef LOCO_OFFLINE_OFFLINE_HPP
#define LOCO_OFFLINE_OFFLINE_HPP
#include <loco/offline/cycle.hpp>
#include <loco/offline/gait.hpp>
#include <loco/offline/library_builder.hpp>
#include <loco/offline/mirror.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/offline/synthetic_walker.hpp>
#include <loco/offline/velocities.hpp>
#endif

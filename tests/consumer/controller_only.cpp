// The controller alone: runtime/controller.hpp brings in none of the foot lock's code (its IK, its lane vectors).
#include <loco/runtime/controller.hpp>

#if defined(LOCO_RUNTIME_FOOT_LOCK_HPP) || defined(LOCO_RUNTIME_DETAIL_LANE_VECTORS_HPP) || \
    defined(LOCO_RUNTIME_DETAIL_FOOT_LOCK_IK_HPP)
#error "runtime/controller.hpp includes the foot lock"
#endif

template class loco::controller<float>;

bool controller_has_no_foot_lock() { return !loco::controller<float>::has_foot_lock; }

// Consumer check: includes the umbrella header of an installed loco and uses a few of its parts; controller_only.cpp
// includes the controller alone.
#include <loco/loco.hpp>

#include <cstdio>

bool controller_has_no_foot_lock();  // controller_only.cpp

int main() {
    loco::splitmix64 rng(1);
    const double a = loco::wrap_angle(7.0);
    if (!(a > -3.1416 && a <= 3.1416)) return 1;
    if (!controller_has_no_foot_lock()) return 1;
    std::printf("loco %s consumer ok (%llu)\n", loco::version_string, static_cast<unsigned long long>(rng.below(100)));
    return 0;
}

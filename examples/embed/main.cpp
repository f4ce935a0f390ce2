// Load a motion library once, then drive one walker from a joystick-like input every frame, as an engine would.
#include <loco/io/library_io.hpp>
#include <loco/runtime/controller.hpp>
#include <loco/runtime/foot_lock.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 2) return std::fprintf(stderr, "usage: loco_embed LIBRARY (e.g. from 'loco build --synthetic -o lib.loco')\n"), 2;
    auto lib = loco::load_library<double>(argv[1]);               // offline: load and check the file
    if (!lib) return std::fprintf(stderr, "%s\n", lib.err().to_string().c_str()), 2;
    loco::control_space_options<double> opt;                      // backward clips need signed forward speed
    opt.parametrization = loco::control_parametrization::signed_forward;
    auto space = loco::control_space<double>::build(*lib, opt);  // offline: triangulate the velocity points
    if (!space) return std::fprintf(stderr, "%s\n", space.err().to_string().c_str()), 1;
    loco::controller_options<double> co;
    co.foot_lock.enabled = true;                                          // hold stance feet in place (two-bone IK)
    auto made = loco::foot_locked_controller<double>::create(*lib, *space, co);  // offline: fails if the legs cannot be found
    if (!made) return std::fprintf(stderr, "%s\n", made.err().to_string().c_str()), 1;
    const loco::foot_locked_controller<double>& walker = *made;               // immutable, shareable by many agents
    loco::controller_context<double> agent;                       // per agent: phase, root, filter, scratch
    walker.resize(agent);                                         // the only allocation
    std::vector<double> pose(lib->dof_count());                   // engine-owned pose buffer
    loco::root_transform<double> root;
    for (int frame = 0; frame < 600; ++frame) {                   // 10 s at 60 Hz: the game loop
        const double t = frame / 60.0, stick_y = t < 5 ? 1.0 : 0.4, stick_x = t < 5 ? 0.0 : 0.6;
        const std::array<double, 3> input{{1.3 * stick_y, 0.0, -0.5 * stick_x}};  // forward speed, turn, strafe
        const auto report = walker.step(agent, 1.0 / 60, input, loco::span<double>(pose), root);  // noexcept, no allocation
        if (frame % 120 == 0)
            std::printf("t=%4.1f s  pelvis (%6.3f, %6.3f, %5.3f)  phase %.2f  %s\n", t, root.position.x(), root.position.y(),
                        root.position.z(), report.phase, loco::to_string(report.status));
    }
    return 0;
}

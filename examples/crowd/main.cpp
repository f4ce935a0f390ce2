// A crowd of 10 000 walkers sharing one motion library: each agent wanders with its own smoothly varying
// (v, omega, v_lateral); loco::crowd steps them all once per frame, split into --threads parts (crowd::partition)
// run on a small persistent std::thread pool (frame_pool.hpp; an engine would use its own job system). Disjoint
// agent ranges need no locks, and the poses are the same whatever the thread count.
// Usage: loco_crowd_example [LIBRARY] [--agents N] [--seconds S] [--threads T]
// Without LIBRARY the built-in synthetic library is built in memory (procedural motion, not motion capture).
#include <loco/io/library_io.hpp>
#include <loco/offline/synthetic_library.hpp>
#include <loco/runtime/crowd.hpp>

#include "frame_pool.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    std::string path;
    std::size_t agents = 10000, threads = 2;
    double seconds = 5;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--agents") && i + 1 < argc) agents = std::strtoul(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::strtod(argv[++i], nullptr);
        else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::strtoul(argv[++i], nullptr, 10);
        else path = argv[i];
    }
    if (agents == 0 || threads == 0 || !(seconds > 0)) return std::fprintf(stderr, "bad arguments\n"), 2;
    auto lib = path.empty() ? loco::offline::build_synthetic_library<float>() : loco::load_library<float>(path);
    if (!lib) return std::fprintf(stderr, "%s\n", lib.err().to_string().c_str()), 2;
    loco::control_space_options<float> so;
    so.parametrization = loco::control_parametrization::signed_forward;
    auto space = loco::control_space<float>::build(*lib, so);
    if (!space) return std::fprintf(stderr, "%s\n", space.err().to_string().c_str()), 1;
    loco::controller<float> ctrl(*lib, *space);
    loco::crowd<float> crowd(ctrl);
    crowd.resize(agents);
    for (std::size_t i = 0; i < agents; ++i)  // a 100 x 100 grid, 2 m apart, random headings
        crowd.context(i).reset({2.0f * static_cast<float>(i % 100), 2.0f * static_cast<float>(i / 100), 0.7f * static_cast<float>(i)});
    std::vector<std::array<float, 3>> in(agents);
    const float dt = 1.0f / 60.0f;
    const auto frames = static_cast<std::size_t>(seconds * 60);
    loco_example::frame_pool pool(threads);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t f = 0; f < frames; ++f) {
        const float t = static_cast<float>(f) * dt;
        for (std::size_t i = 0; i < agents; ++i) {
            const float a = 0.37f * static_cast<float>(i);
            in[i] = {{0.9f + 0.4f * std::sin(0.5f * t + a), 0.5f * std::sin(0.3f * t + 2 * a), 0.15f * std::sin(0.7f * t + a)}};
        }
        pool.run([&](std::size_t part, std::size_t parts) {
            crowd.step(crowd.partition(part, parts), dt, loco::span<const std::array<float, 3>>(in));
        });
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t clamped = 0;
    for (std::size_t i = 0; i < agents; ++i) clamped += crowd.status(i) == loco::locate_status::clamped;
    std::printf("%zu agents x %zu frames (%.1f s of walking) in %.3f s wall on %zu threads: %.2f M agent-steps/s\n", agents, frames,
                seconds, wall, threads, static_cast<double>(agents * frames) / wall * 1e-6);
    std::printf("agent 0 pelvis at (%.2f, %.2f, %.2f) m; %zu agents clamped to the hull in the last frame; %zu DOFs per pose\n",
                static_cast<double>(crowd.root(0).position.x()), static_cast<double>(crowd.root(0).position.y()),
                static_cast<double>(crowd.root(0).position.z()), clamped, crowd.dof_count());
    return 0;
}

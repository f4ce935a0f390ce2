// loco::motion_recording: what a walker did, frame by frame — the input to the BVH, CSV-trace and SVG writers
// (io/motion_output.hpp). Recording is an offline convenience (it appends to vectors, so memory grows with the walk);
// step_frame gives one frame without keeping it, for walks streamed to disk. The controller step both wrap is the
// real-time one. record() calls controller::step with fill_root_channels semantics applied here so that every
// frame row is a complete skeleton frame (root DOFs in file axes).
#ifndef LOCO_IO_RECORDING_HPP
#define LOCO_IO_RECORDING_HPP

#include <loco/core/span.hpp>
#include <loco/runtime/controller.hpp>

#include <array>
#include <string>
#include <vector>

namespace loco {

template <class Scalar>
struct recorded_frame {
    double t = 0;                     // s, time of the frame (after the step)
    step_report<Scalar> report;       // phase, filtered input, status, cell, samples and weights
    ground_pose<Scalar> ground;       // integrated moving frame (x, y, theta)
    root_transform<Scalar> root;      // pelvis world transform
};

template <class Scalar>
struct motion_recording {
    std::string name;                    // e.g. "A"
    double frame_time = 1.0 / 60;        // s
    std::size_t dofs = 0;                // skeleton frame row width
    std::vector<recorded_frame<Scalar>> frames;
    std::vector<Scalar> channels;        // frames.size() * dofs, row-major, complete skeleton frames (file axes)

    std::size_t frame_count() const noexcept { return frames.size(); }
    span<const Scalar> row(std::size_t f) const noexcept { return span<const Scalar>(channels.data() + f * dofs, dofs); }
};

// Steps `ctrl` once by dt with `input` and returns the frame without storing it: `row` (ctrl.library().dof_count()
// values, zeroed first) receives the complete skeleton frame. Allocates nothing, so a walk can be streamed to disk frame by frame
// (io/motion_output.hpp: recording_stream_writer) in bounded memory.
template <class Scalar, class Skeleton, class FootLock>
recorded_frame<Scalar> step_frame(const controller<Scalar, Skeleton, FootLock>& ctrl, controller_context<Scalar, Skeleton>& ctx,
                                  Scalar dt, const std::array<Scalar, 3>& input, span<Scalar> row, double t) {
    for (Scalar& x : row) x = Scalar(0);  // DOFs the step does not write read 0, as in a fresh recording row
    recorded_frame<Scalar> f;
    f.t = t;
    f.report = ctrl.step(ctx, dt, input, row, f.root);
    ctrl.write_root_channels(f.root, row);
    f.ground = ctx.ground();
    return f;
}

// Steps `ctrl` once by dt with `input` and appends the frame to `rec` (step_frame, kept).
template <class Scalar, class Skeleton, class FootLock>
void record_step(const controller<Scalar, Skeleton, FootLock>& ctrl, controller_context<Scalar, Skeleton>& ctx, Scalar dt,
                 const std::array<Scalar, 3>& input, motion_recording<Scalar>& rec, double t) {
    const std::size_t dofs = ctrl.library().dof_count();
    rec.dofs = dofs;
    const std::size_t off = rec.channels.size();
    rec.channels.resize(off + dofs, Scalar(0));
    rec.frames.push_back(step_frame(ctrl, ctx, dt, input, span<Scalar>(rec.channels.data() + off, dofs), t));
}

}  // namespace loco

#endif

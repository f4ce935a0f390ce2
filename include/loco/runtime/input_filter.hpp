// Input filter: a critically damped spring per input axis with a rate limit, so a sudden joystick change becomes a
// natural acceleration without losing reactivity. For a target u held constant over dt the spring is integrated in
// closed form (exact for any dt, unconditionally stable):
//   e = x - u, x(t) = u + (e + (x' + w e) t) exp(-w t), x'(t) = (x' - w (x' + w e) t) exp(-w t),  w = 1 / time_constant
// then the change over the step is limited to |dx| <= rate_limit * dt and |x'| <= rate_limit.
// noexcept, no allocation, deterministic. On by default in the controller.
#ifndef LOCO_RUNTIME_INPUT_FILTER_HPP
#define LOCO_RUNTIME_INPUT_FILTER_HPP

#include <loco/core/strict_fp.hpp>

#include <array>
#include <cmath>
#include <cstddef>

namespace loco {

template <class Scalar>
struct input_filter_options {
    bool enabled = true;
    // Per axis (v or v_forward, omega, v_lateral): 1 / natural frequency in seconds. The step response reaches 90 %
    // after about 3.9 time constants (0.5 s with the default).
    std::array<Scalar, 3> time_constant{{Scalar(0.13), Scalar(0.13), Scalar(0.13)}};
    // Per axis: the largest rate of change of the filtered input (m/s^2, rad/s^2, m/s^2); <= 0 means no limit.
    std::array<Scalar, 3> rate_limit{{Scalar(1.5), Scalar(3.0), Scalar(1.5)}};
};

template <class Scalar>
class input_filter {
public:
    input_filter() = default;
    explicit input_filter(const input_filter_options<Scalar>& o) noexcept : m_options(o) {}

    const input_filter_options<Scalar>& options() const noexcept { return m_options; }
    void set_options(const input_filter_options<Scalar>& o) noexcept { m_options = o; }

    // Sets the filtered value (and zero rate) without filtering, e.g. at the start.
    void reset(const std::array<Scalar, 3>& value) noexcept {
        m_value = value;
        m_rate = {{0, 0, 0}};
        m_primed = true;
    }
    bool primed() const noexcept { return m_primed; }
    const std::array<Scalar, 3>& value() const noexcept { return m_value; }
    const std::array<Scalar, 3>& rate() const noexcept { return m_rate; }

    // Advances by dt (s, >= 0) towards `target` (finite) and returns the filtered value. The first call after
    // construction starts from the target (no ramp from zero unless reset({0,0,0}) was called).
    const std::array<Scalar, 3>& update(const std::array<Scalar, 3>& target, Scalar dt) noexcept {
        if (!m_primed) reset(target);
        if (!m_options.enabled) {
            m_value = target;
            m_rate = {{0, 0, 0}};
            return m_value;
        }
        for (std::size_t a = 0; a < 3; ++a) {
            const Scalar tc = m_options.time_constant[a];
            Scalar x = target[a], xd = 0;
            if (tc > Scalar(0)) {
                if (!(dt == m_decay_dt[a] && tc == m_decay_tc[a])) {  // exp only when dt or the time constant changes
                    m_inverse_tc[a] = Scalar(1) / tc;
                    m_decay[a] = std::exp(-m_inverse_tc[a] * dt);
                    m_decay_dt[a] = dt;
                    m_decay_tc[a] = tc;
                }
                const Scalar w = m_inverse_tc[a], e = m_value[a] - target[a], xd0 = m_rate[a];
                const Scalar decay = m_decay[a], h = xd0 + w * e;
                x = target[a] + (e + h * dt) * decay;
                xd = (xd0 - w * h * dt) * decay;
            }
            const Scalar lim = m_options.rate_limit[a];
            if (lim > Scalar(0)) {
                const Scalar dmax = lim * dt;
                Scalar dx = x - m_value[a];
                if (dx > dmax) dx = dmax;
                if (dx < -dmax) dx = -dmax;
                x = m_value[a] + dx;
                if (xd > lim) xd = lim;
                if (xd < -lim) xd = -lim;
            }
            // Settled: snap to the target so that a held command (e.g. a stop, v = 0) is reached exactly.
            if (std::abs(x - target[a]) < Scalar(1e-4) && std::abs(xd) < Scalar(1e-3)) {
                x = target[a];
                xd = 0;
            }
            m_value[a] = x;
            m_rate[a] = xd;
        }
        return m_value;
    }

private:
    input_filter_options<Scalar> m_options;
    std::array<Scalar, 3> m_value{{0, 0, 0}};
    std::array<Scalar, 3> m_rate{{0, 0, 0}};
    bool m_primed = false;
    std::array<Scalar, 3> m_decay{{1, 1, 1}};      // exp(-dt / time_constant) for the cached (dt, time constant)
    std::array<Scalar, 3> m_inverse_tc{{1, 1, 1}};  // 1 / time_constant for the cached time constant
    std::array<Scalar, 3> m_decay_dt{{-1, -1, -1}};
    std::array<Scalar, 3> m_decay_tc{{-1, -1, -1}};
};

}  // namespace loco

#endif

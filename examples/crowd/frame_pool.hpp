// A minimal fork-join pool on std::thread, the kind of job system an engine already has: run(task) calls
// task(part, parts) for part = 0 .. parts-1, part 0 on the calling thread and the others on parts-1 workers that
// live as long as the pool, and returns when all have finished. With loco::crowd, one frame is
//     pool.run([&](std::size_t part, std::size_t parts) { crowd.step(crowd.partition(part, parts), dt, inputs); });
// The workers sleep on a condition variable between frames (no spinning: fair on a loaded machine); a frame costs
// two wake-ups per worker. Not copyable; the destructor stops and joins the workers.
#ifndef LOCO_EXAMPLES_CROWD_FRAME_POOL_HPP
#define LOCO_EXAMPLES_CROWD_FRAME_POOL_HPP

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace loco_example {

class frame_pool {
public:
    explicit frame_pool(std::size_t threads) : m_parts(threads == 0 ? 1 : threads) {
        for (std::size_t k = 1; k < m_parts; ++k) m_workers.emplace_back([this, k] { work(k); });
    }
    frame_pool(const frame_pool&) = delete;
    frame_pool& operator=(const frame_pool&) = delete;
    ~frame_pool() {
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_stop = true;
        }
        m_wake.notify_all();
        for (auto& t : m_workers) t.join();
    }

    std::size_t parts() const noexcept { return m_parts; }

    // Runs task(part, parts) for every part and waits for all of them; task must not throw.
    template <class Task>
    void run(Task&& task) {
        if (m_parts == 1) {
            task(std::size_t(0), std::size_t(1));
            return;
        }
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_task = std::ref(task);
            m_pending = m_parts - 1;
            ++m_generation;
        }
        m_wake.notify_all();
        task(std::size_t(0), m_parts);
        std::unique_lock<std::mutex> lock(m_mutex);
        m_done.wait(lock, [this] { return m_pending == 0; });
        m_task = nullptr;
    }

private:
    void work(std::size_t part) {
        std::size_t seen = 0;
        for (;;) {
            std::function<void(std::size_t, std::size_t)> task;
            {
                std::unique_lock<std::mutex> lock(m_mutex);
                m_wake.wait(lock, [&] { return m_stop || m_generation != seen; });
                if (m_stop) return;
                seen = m_generation;
                task = m_task;
            }
            task(part, m_parts);
            std::lock_guard<std::mutex> lock(m_mutex);
            if (--m_pending == 0) m_done.notify_one();
        }
    }

    std::size_t m_parts;
    std::vector<std::thread> m_workers;
    std::mutex m_mutex;
    std::condition_variable m_wake, m_done;
    std::function<void(std::size_t, std::size_t)> m_task;  // the current frame's task (refers to the caller's)
    std::size_t m_pending = 0;
    std::size_t m_generation = 0;
    bool m_stop = false;
};

}  // namespace loco_example

#endif

// Counting replacement of the global operator new / delete (malloc-backed), for the tests that prove "no
// allocation" or bound the size of one. Include it from exactly ONE translation unit of an executable: a test file
// that includes it is built as an executable of its own (tests/CMakeLists.txt looks for this header's name), so the
// counters see only that file's tests. Counters are atomic (tests with threads, e.g. the crowd, stay exact).
#ifndef LOCO_TESTS_SUPPORT_ALLOC_COUNTER_HPP
#define LOCO_TESTS_SUPPORT_ALLOC_COUNTER_HPP

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace loco_test {
inline std::atomic<long> g_allocation_count{0};             // operator new / new[] calls since start
inline std::atomic<std::size_t> g_largest_allocation{0};    // largest single request (bytes) since the last reset

inline long allocation_count() noexcept { return g_allocation_count.load(); }
inline std::size_t largest_allocation() noexcept { return g_largest_allocation.load(); }
inline void reset_largest_allocation() noexcept { g_largest_allocation.store(0); }
}  // namespace loco_test

// The replacements pair malloc with free on purpose; GCC cannot see that they replace the global pair.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
    loco_test::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
    std::size_t seen = loco_test::g_largest_allocation.load(std::memory_order_relaxed);
    while (n > seen && !loco_test::g_largest_allocation.compare_exchange_weak(seen, n, std::memory_order_relaxed)) {
    }
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): every form a delete below may free comes
// from malloc here, so a sanitizer sees matching pairs.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return operator new(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return operator new(n, std::nothrow); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif

// The semi-synchronous method's access protocol to the backward photon maps of
// K synchronous groups (the paper's section 2.3), on one active-thread counter
// per group's maps and atomic operations only: no locks, no waiting.
//
//   owner opens    counter 0 -> 1, atomic increment, once its maps are built;
//   others gain    compare-and-swap c -> c + 1, only from a non-zero c;
//   others release atomic decrement;
//   owner closes   compare-and-swap 1 -> 0, which succeeds only when no other
//                  thread holds the maps; while it fails, the owner traces more
//                  forward rays against its own maps and tries again.
//
// Invariant: a counter of 0 means closed, and closed maps are touched by their
// owner alone, which may then form its image from them and rebuild them. Only
// the owner raises a counter from 0, so nobody can enter maps being rebuilt.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace spbpm {

class MapSharing {
public:
    explicit MapSharing(int groups) : groups_(groups), counters_(new Counter[size_t(groups)]) {}

    int groups() const { return groups_; }

    /// The owner marks its freshly built maps open (0 -> 1). The release makes
    /// the built maps visible to every thread that acquires them.
    void open(int owner) { counters_[owner].activeThreads.fetch_add(1, std::memory_order_release); }

    /// The owner's attempt to close (1 -> 0). On success every deposit of every
    /// thread that held the maps happened before (their releases are acquired).
    bool tryClose(int owner) {
        uint32_t expected = 1;
        return counters_[owner].activeThreads.compare_exchange_strong(expected, 0, std::memory_order_acq_rel,
                                                                      std::memory_order_relaxed);
    }

    /// Another thread's attempt to gain access: compare-and-swap from a non-zero
    /// value, retried while the value stays non-zero (another thread's gain or
    /// release in between is no reason to give up); never from 0.
    bool tryAcquire(int group) {
        std::atomic<uint32_t>& c = counters_[group].activeThreads;
        uint32_t seen = c.load(std::memory_order_relaxed);
        while (seen != 0)
            if (c.compare_exchange_weak(seen, seen + 1, std::memory_order_acquire, std::memory_order_relaxed)) return true;
        return false;
    }

    /// Releases maps gained with tryAcquire; the release publishes the deposits.
    void release(int group) { counters_[group].activeThreads.fetch_sub(1, std::memory_order_release); }

    /// Gains every other group's maps that are open at this moment, into `held`.
    void acquireOpen(int self, std::vector<int>& held) {
        held.clear();
        for (int g = 0; g < groups_; ++g)
            if (g != self && tryAcquire(g)) held.push_back(g);
    }
    void releaseAll(const std::vector<int>& held) {
        for (int g : held) release(g);
    }

    /// The counter's value now (for tests and statistics).
    uint32_t activeThreads(int group) const { return counters_[group].activeThreads.load(std::memory_order_relaxed); }

private:
    struct alignas(64) Counter {  // one per cache line: the counters are hot and shared
        std::atomic<uint32_t> activeThreads{0};
    };
    int groups_;
    std::unique_ptr<Counter[]> counters_;
};

}  // namespace spbpm

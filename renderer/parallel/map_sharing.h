// The semi-synchronous method's access protocol to the backward photon maps of
// K synchronous groups (the paper's section 2.3), on one active-thread counter
// per map set (a group's surface and volume maps of one iteration) and atomic
// operations only: no locks, no waiting. A counter's index is its slot.
//
//   owner opens    counter 0 -> 1, atomic increment, once the maps are built;
//   others gain    compare-and-swap c -> c + 1, only from a non-zero c;
//   others release atomic decrement;
//   owner closes   compare-and-swap 1 -> 0, which succeeds only when no other
//                  thread holds the maps; while it fails, the owner traces more
//                  forward rays against its own maps and tries again.
//
// One addition for overlapped sharing (see SynchronousGroup): the owner may
// *retire* open maps, a flag in the counter's top bit after which nobody gains
// them any more, so that the threads holding them leave within one block of
// rays and the close soon succeeds.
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
    /// Counters for `groups` groups of `mapsPerGroup` map sets each; set m of group g is slot g * mapsPerGroup + m.
    MapSharing(int groups, int mapsPerGroup)
        : groups_(groups), mapsPerGroup_(mapsPerGroup), counters_(new Counter[size_t(groups) * mapsPerGroup]) {}

    int slot(int group, int map) const { return group * mapsPerGroup_ + map; }
    int slots() const { return groups_ * mapsPerGroup_; }

    /// The owner marks its freshly built maps open (0 -> 1). The release makes
    /// the built maps visible to every thread that gains them.
    void open(int slot) { counters_[slot].value.fetch_add(1, std::memory_order_release); }

    /// The owner's notice that it will close: nobody gains the maps from now on.
    void retire(int slot) { counters_[slot].value.fetch_or(kRetired, std::memory_order_relaxed); }

    /// The owner's attempt to close (1 -> 0, retired or not). On success every
    /// deposit of every thread that held the maps happened before (their
    /// releases are acquired).
    bool tryClose(int slot) {
        std::atomic<uint32_t>& c = counters_[slot].value;
        uint32_t expected = (c.load(std::memory_order_relaxed) & kRetired) | 1;
        return c.compare_exchange_strong(expected, 0, std::memory_order_acq_rel, std::memory_order_relaxed);
    }

    /// Another thread's attempt to gain access: compare-and-swap from a non-zero
    /// value, retried while the value stays non-zero (another thread's gain or
    /// release in between is no reason to give up); never from 0, never retired maps.
    bool tryAcquire(int slot) {
        std::atomic<uint32_t>& c = counters_[slot].value;
        uint32_t seen = c.load(std::memory_order_relaxed);
        while (seen != 0 && !(seen & kRetired))
            if (c.compare_exchange_weak(seen, seen + 1, std::memory_order_acquire, std::memory_order_relaxed)) return true;
        return false;
    }

    /// Releases maps gained with tryAcquire; the release publishes the deposits.
    void release(int slot) { counters_[slot].value.fetch_sub(1, std::memory_order_release); }

    /// Gains, into `held`, an open map set of every other group that has one
    /// open at this moment: at most one per group, so that no ray is processed
    /// against two map sets of one group (two iterations of its pixels).
    void acquireOpen(int group, std::vector<int>& held) {
        held.clear();
        for (int g = 0; g < groups_; ++g)
            for (int m = 0; g != group && m < mapsPerGroup_; ++m)
                if (tryAcquire(slot(g, m))) {
                    held.push_back(slot(g, m));
                    break;
                }
    }
    void releaseAll(const std::vector<int>& held) {
        for (int s : held) release(s);
    }

    /// The number of threads in the maps now, the owner's 1 included (for tests and statistics).
    uint32_t activeThreads(int slot) const { return counters_[slot].value.load(std::memory_order_relaxed) & ~kRetired; }

private:
    static constexpr uint32_t kRetired = 1u << 31;
    struct alignas(64) Counter {  // one per cache line: the counters are hot and shared
        std::atomic<uint32_t> value{0};
    };
    int groups_, mapsPerGroup_;
    std::unique_ptr<Counter[]> counters_;
};

}  // namespace spbpm

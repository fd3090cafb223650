#pragma once
#include <chrono>

namespace spbpm {

/// Wall-clock seconds since construction (or the last reset).
class Timer {
public:
    double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
    void reset() { start_ = Clock::now(); }

private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point start_ = Clock::now();
};

}  // namespace spbpm

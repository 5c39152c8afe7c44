// Wall time for progress, budgets and the records of runs: the steady clock, which never jumps
// with the system time.
#pragma once

#include <chrono>

namespace synth {

using SteadyClock = std::chrono::steady_clock;

inline double SecondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

}  // namespace synth

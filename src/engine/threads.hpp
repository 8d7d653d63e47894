#pragma once
// The thread count of a parallel loop now (threads.hpp: why and how it adapts).
#include <cstddef>

namespace restitution::engine {

// Threads for a parallel loop about to start. Cheap: a clock read, and the controller's /proc
// reads at most every 0.1 s.
int loop_threads();

}  // namespace restitution::engine

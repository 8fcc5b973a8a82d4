// CPU priority of the live session's threads (Linux). The rebuild thread runs at a lower
// priority than the frame thread, and so do the threads the driver starts for a device built
// there (lavapipe's queue and rasterizer threads inherit their creator's nice value): on a CPU
// device a rebuild competes with the live frames for the same cores, and the live frames must
// win. Once the frame thread adopts the device, its driver threads get the frame thread's
// priority back (raising a priority may need CAP_SYS_NICE; without it they stay lower).
#pragma once

#include <vector>

namespace af::app {

// The calling thread's nice value becomes `nice` (a larger value is a lower priority).
void lowerThisThreadPriority(int nice);
// The ids of the process's threads now (/proc/self/task).
std::vector<int> processThreadIds();
// The threads in `after` but not in `before`.
std::vector<int> threadsStartedBetween(const std::vector<int>& before, const std::vector<int>& after);
// Gives these threads the calling thread's nice value; false when any could not be changed.
bool matchThisThreadPriority(const std::vector<int>& threads);

}  // namespace af::app

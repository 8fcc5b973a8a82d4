// Steal time: how long the hypervisor ran something else while this virtual machine's vCPUs had
// work. Frame-time checks report it beside their outliers, since no setting inside the guest
// can prevent it (docs/RELIABILITY.md, soak).
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace af {

// Seconds of steal summed over all vCPUs since boot (Linux /proc/stat, the aggregate "cpu"
// line's eighth field); 0 on a machine that reports none, -1 when /proc/stat is unreadable.
inline double machineStealSeconds() {
  std::ifstream stat("/proc/stat");
  std::string line;
  if (!std::getline(stat, line) || line.rfind("cpu ", 0) != 0) return -1.0;
  std::istringstream fields(line.substr(4));
  long long ticks[8] = {};
  for (long long& t : ticks)
    if (!(fields >> t)) return 0.0;  // an older kernel without the steal column
  const long ticksPerSecond = sysconf(_SC_CLK_TCK);
  return ticksPerSecond > 0 ? double(ticks[7]) / double(ticksPerSecond) : -1.0;
}

}  // namespace af

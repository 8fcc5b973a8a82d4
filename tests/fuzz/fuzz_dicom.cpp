// DICOM series reader on a one-file series: the input becomes IM1.dcm in an otherwise empty
// folder and is read both as the folder and as the file, through the production path (GDCM in a
// forked child). A parser abort (signal) is an expected, reported Result; a child that exits
// without an answer means our code in the child failed (an ASan report there ends it with exit
// code 1), so that is turned into a finding here.
// Coverage note: the child's coverage counters are not seen by libFuzzer (copy-on-write memory),
// so this target mutates mostly blind; the seeds carry it.
#include <pthread.h>

#include <cstring>
#include <iterator>

#include "fuzz_util.h"
#include "io/dicom_series.h"

// The production reader caps the child's address space (RLIMIT_AS), which ASan builds cannot
// use; here ASan's allocation limit plays that part: an allocation over 64 MB kills the child
// with an "out-of-memory" / "allocation-size-too-big" report (ASan's operator new cannot throw
// bad_alloc) instead of being zeroed for seconds. To tell that expected death from a real
// finding in the child, sanitizer reports go to files (scratch/asan.<pid>), which are read
// after a child that ended without an answer. symbolize=0: an expected child OOM must not
// spawn llvm-symbolizer (hundreds of ms); re-run a finding with ASAN_OPTIONS=symbolize=1.
extern "C" const char* __asan_default_options() { return "max_allocation_size_mb=64:symbolize=0"; }
extern "C" void __sanitizer_set_report_path(const char* path);
extern "C" void __sanitizer_set_death_callback(void (*callback)(void));

namespace {

std::string childReports() {
  std::string all;
  const std::string mine = "asan." + std::to_string(::getpid());
  for (const auto& e : std::filesystem::directory_iterator(af::fuzz::scratchDir())) {
    const std::string name = e.path().filename().string();
    if (name.rfind("asan.", 0) != 0 || name == mine) continue;
    std::ifstream f(e.path());
    all += std::string(std::istreambuf_iterator<char>(f), {});
    std::filesystem::remove(e.path());
  }
  return all;
}

void check(const af::Result<af::Volume>& r) {
  if (r.ok()) return;
  const std::string& m = r.error().message;
  if (m.find("exited with status") == std::string::npos && m.find("from the parser process") == std::string::npos) return;
  const std::string report = childReports();
  const bool expectedOom = report.find("ERROR: AddressSanitizer: out of memory") != std::string::npos ||
                           report.find("allocator is out of memory") != std::string::npos ||
                           report.find("requested allocation size") != std::string::npos;
  if (expectedOom) return;
  std::fprintf(stderr, "DICOM child failed: %s\n%s\n", m.c_str(), report.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Only the reader's children report to files, and libFuzzer's death callback (which would
  // save the parent's current input as a "crash" for an expected child OOM) is removed there.
  static const bool childHooks = [] {
    static std::string path = af::fuzz::scratchDir() + "/asan";
    ::pthread_atfork(nullptr, nullptr, [] {
      __sanitizer_set_death_callback(nullptr);
      __sanitizer_set_report_path(path.c_str());
    });
    return true;
  }();
  (void)childHooks;
  const std::string dir = af::fuzz::scratchDir() + "/series";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/IM1.dcm";
  af::fuzz::writeFile(file, data, size);
  af::fuzz::noThrow("readDicomSeries", [&] {
    check(af::io::readDicomSeries(dir));
    check(af::io::readDicomSeriesOfFile(file));
  });
  return 0;
}

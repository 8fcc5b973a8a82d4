// Shared by the libFuzzer targets: a private scratch folder per process and file writing.
// Readers are called exactly as the engine calls them; a Result error is the expected outcome
// for most inputs, an exception escaping a reader (they promise none) is a finding (abort()).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace af::fuzz {

inline const std::string& scratchDir() {
  static const std::string dir = [] {
    const char* base = std::getenv("AF_FUZZ_TMP");
    std::string d = std::string(base ? base : "/tmp") + "/af_fuzz_" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline void writeFile(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

// Runs a reader; an escaping exception is reported as a finding.
template <typename F>
void noThrow(const char* what, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s threw: %s\n", what, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s threw a non-std exception\n", what);
    std::abort();
  }
}

}  // namespace af::fuzz

// Walks an injected read failure (core/read_faults.h) through every file read of one reader
// call: the fault at read 1, 2, ... must each come back as an IoError naming the file and
// saying it was injected, until the call makes fewer reads than the countdown and succeeds.
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "core/read_faults.h"

namespace af::test {

template <typename ReadCall>
int walkReadFaults(const std::string& what, const std::string& pathFragment, ReadCall read) {
  int failures = 0;
  for (int k = 1; k <= 256; ++k) {
    injectReadFaultAfter(k);
    auto r = read();
    injectReadFaultAfter(0);  // a forked reader (DICOM) consumes the fault in its child only
    if (r.ok()) break;
    INFO(what << ", fault at read " << k << ": " << r.error().message);
    CHECK(r.error().code == ErrorCode::IoError);
    CHECK(r.error().message.find("injected fault") != std::string::npos);
    CHECK(r.error().message.find(pathFragment) != std::string::npos);
    ++failures;
  }
  INFO(what);
  CHECK(failures >= 1);    // the reader checks before its first read
  CHECK(failures < 256);   // and finishes once the countdown is past its last read
  CHECK(read().ok());      // nothing stays broken afterwards
  WARN(what << ": a fault at each of its " << failures << " checked reads came back as an IoError");
  return failures;
}

}  // namespace af::test

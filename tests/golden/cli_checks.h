// Catch2 checks of a command-line run shared by the end-to-end tests.
#pragma once

#include <catch2/catch.hpp>

#include <string>

#include "golden/cli_runner.h"

namespace af::test {

// The run exited with exactly this code (stdout and stderr shown when not).
inline void requireExit(const CliResult& r, int code) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  REQUIRE(r.exitCode == code);
}

// An error exit (not a crash: below 128) whose message contains fragment.
inline void requireFailure(const CliResult& r, const std::string& fragment) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  CHECK(r.exitCode != 0);
  CHECK(r.exitCode < 128);
  CHECK(r.err.find(fragment) != std::string::npos);
}

}  // namespace af::test

// Checks every command-line program applies to every option value, whatever the option. CLI11
// takes `--upper ''` for "not given" when the option is a std::optional, and its Range checks
// let NaN through (`--soak-minutes nan` passed `CLI::Range(0.5, 600)`, since every comparison
// with NaN is false); a per-option check would have to be remembered for each new option.
#pragma once

#include <CLI/CLI.hpp>

namespace af::app {

// Adds to every value-taking option of `app` and its subcommands (call after all options are
// added): an empty value is an error, and for floating-point options a value that reads as NaN
// or infinity ("nan", "inf", "1e999") is an error. The messages name the option and the value.
void refuseEmptyAndNonFiniteValues(CLI::App& app);

}  // namespace af::app

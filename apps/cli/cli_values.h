// Checks every command-line program applies to every option value, whatever the option. CLI11
// takes `--upper ''` for "not given" when the option is a std::optional, and its Range checks
// let NaN through (`--soak-minutes nan` passed `CLI::Range(0.5, 600)`, since every comparison
// with NaN is false); a per-option check would have to be remembered for each new option.
#pragma once

#include <CLI/CLI.hpp>

#include "core/input_range.h"

namespace af::app {

// Adds to every value-taking option of `app` and its subcommands (call after all options are
// added): an empty value is an error, and for floating-point options a value that reads as NaN
// or infinity ("nan", "inf", "1e999") is an error. The messages name the option and the value.
void refuseEmptyAndNonFiniteValues(CLI::App& app);

// The option check for a documented range (core/input_range.h), the same definition the JSON
// readers use: a value that reads as a number outside the range (NaN and inf included) is refused
// as "--opt: <value as typed> is outside the valid range [min, max] unit (why)". Text that is not
// a number is left to CLI11's conversion, which names the option and the text.
CLI::Validator inRange(const InputRange& range);

}  // namespace af::app

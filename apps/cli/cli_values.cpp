#include "apps/cli/cli_values.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace af::app {

namespace {

// True when the whole text reads as a number that is not finite. strtod accepts what CLI11's
// conversion accepts for doubles ("nan", "inf", "infinity", "1e999" as HUGE_VAL).
bool readsAsNonFinite(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  return end && *end == '\0' && !std::isfinite(v);
}

void addChecks(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size_max() == 0) continue;  // flags take no value
    const bool floating = opt->get_type_name().rfind("FLOAT", 0) == 0;
    opt->check(CLI::Validator(
        [floating](std::string& value) -> std::string {
          if (value.empty()) return "an empty value is not allowed (leave the option out to use its default)";
          if (floating && readsAsNonFinite(value)) return "'" + value + "' is not a finite number";
          return {};
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands({})) addChecks(*sub);
}

}  // namespace

void refuseEmptyAndNonFiniteValues(CLI::App& app) { addChecks(app); }

CLI::Validator inRange(const InputRange& range) {
  return CLI::Validator(
      [range](std::string& value) -> std::string {
        if (value.empty()) return {};
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (!end || *end != '\0') return {};  // not a number: CLI11's conversion says so
        if (af::inRange(v, range)) return {};
        return outOfRangeProblem(value, range);
      },
      describeRange(range));
}

}  // namespace af::app

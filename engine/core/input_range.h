// The documented valid range of one physical quantity, count or size taken as input (on the
// command line or in a JSON file). docs/INPUT_RANGES.md lists every one; the module that owns a
// quantity defines its range once, and both its JSON reader and the command-line option check
// against that definition, so the two cannot drift and every refusal reads the same:
//     "<field>: <value> is outside the valid range [<min>, <max>] <unit> (<why>)"
#pragma once

#include <string>

#include "core/result.h"

namespace af {

struct InputRange {
  double min = 0.0;
  double max = 0.0;
  const char* unit = "";     // "mm", "deg", "px", ... ("" for a plain count or fraction)
  const char* why = "";      // the physical or memory reason, shown in the message
  bool integer = false;      // a count: shown without a decimal point, fractions refused
};

// True when v is finite and min <= v <= max (and whole, for an integer range). False for NaN.
bool inRange(double v, const InputRange& r);

// "[0.01, 10] mm": the range as the documentation and the messages write it.
std::string describeRange(const InputRange& r);

// The shortest text that reads back as v ("0.3", "1e-320", "nan", "inf").
std::string formatValue(double v);

// "<valueText> is outside the valid range [min, max] unit (why)": the problem without the field.
std::string outOfRangeProblem(const std::string& valueText, const InputRange& r);

// Ok when inRange(v, r); otherwise `code` with "<field>: " + outOfRangeProblem(formatValue(v), r).
Status checkRange(double v, const InputRange& r, const std::string& field,
                  ErrorCode code = ErrorCode::InvalidArgument);

// checkRange on each of the n components of a vector field, the message naming the component
// ("pixel_mm[1]: 0 is outside ..."); with n == 1 the field alone.
Status checkEachInRange(const double* v, int n, const InputRange& r, const std::string& field,
                        ErrorCode code = ErrorCode::InvalidArgument);

}  // namespace af

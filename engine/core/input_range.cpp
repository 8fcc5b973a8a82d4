#include "core/input_range.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace af {

bool inRange(double v, const InputRange& r) {
  if (!(v >= r.min && v <= r.max)) return false;  // NaN fails both comparisons
  return !r.integer || std::floor(v) == v;
}

std::string formatValue(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[40];
  if (std::floor(v) == v && std::abs(v) < 1e15) {  // whole numbers as written: 100000, not 1e+05
    std::snprintf(text, sizeof text, "%.0f", v);
    return text;
  }
  for (int digits = 6; digits <= 17; ++digits) {  // fewest significant digits that read back as v
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

std::string describeRange(const InputRange& r) {
  // Appended piece by piece: "[" + std::string(...) trips GCC 12's false -Wrestrict (PR 105329).
  std::string text = "[";
  text += formatValue(r.min);
  text += ", ";
  text += formatValue(r.max);
  text += "]";
  if (r.unit && *r.unit) {
    text += ' ';
    text += r.unit;
  }
  return text;
}

std::string outOfRangeProblem(const std::string& valueText, const InputRange& r) {
  std::string text = valueText + " is outside the valid range " + describeRange(r);
  const bool why = r.why && *r.why;
  if (r.integer) return text + " (whole numbers" + (why ? std::string("; ") + r.why : std::string()) + ")";
  return why ? text + " (" + r.why + ")" : text;
}

Status checkRange(double v, const InputRange& r, const std::string& field, ErrorCode code) {
  if (inRange(v, r)) return {};
  return makeError(code, field + ": " + outOfRangeProblem(formatValue(v), r));
}

Status checkEachInRange(const double* v, int n, const InputRange& r, const std::string& field, ErrorCode code) {
  if (n == 1) return checkRange(v[0], r, field, code);
  for (int k = 0; k < n; ++k) {
    std::string component = field;  // appended piece by piece (GCC 12's false -Wrestrict)
    component += '[';
    component += std::to_string(k);
    component += ']';
    AF_TRY(checkRange(v[k], r, component, code));
  }
  return {};
}

}  // namespace af

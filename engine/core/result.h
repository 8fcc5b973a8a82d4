// Result<T>: the return type of every operation that can fail for an expected reason
// (bad file, bad parameter, missing device). Unexpected failures (a VkResult error) throw.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace af {

enum class ErrorCode {
  InvalidArgument,   // a parameter or command-line value is out of range or malformed
  InvalidFile,       // a file exists but its content is malformed or inconsistent
  IoError,           // a file could not be opened, read or written
  Unsupported,       // valid input that this build cannot handle (datatype, transfer syntax)
  DeviceUnavailable, // no Vulkan device or a missing feature
  DeviceLost,        // a Vulkan call failed at run time (device lost, out of memory)
  NumericalFailure,  // a computation would produce NaN/inf or has no defined result
  NotConverged,      // an iterative method stopped without meeting its criterion
  Cancelled,         // the caller asked to stop
};

const char* errorCodeName(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::InvalidArgument;
  std::string message;

  // Prefixes context ("reading 'x.nii': ") so that messages name the file and the step.
  Error withContext(const std::string& context) const { return {code, context + ": " + message}; }
};

inline Error makeError(ErrorCode code, std::string message) { return {code, std::move(message)}; }

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}
  Result(Error error) : state_(std::move(error)) {}

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { assert(ok()); return std::get<0>(state_); }
  const T& value() const& { assert(ok()); return std::get<0>(state_); }
  T&& value() && { assert(ok()); return std::get<0>(std::move(state_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { assert(!ok()); return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

// Status is Result<void>: success or an Error.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), failed_(true) {}
  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const Error& error() const { assert(failed_); return error_; }

 private:
  Error error_;
  bool failed_ = false;
};

using Status = Result<void>;

}  // namespace af

// Propagates an error from an expression returning Result<T> or Status.
#define AF_TRY(expr)                                     \
  do {                                                   \
    auto&& afTryResult_ = (expr);                        \
    if (!afTryResult_.ok()) return afTryResult_.error(); \
  } while (0)

#define AF_CONCAT_INNER(a, b) a##b
#define AF_CONCAT(a, b) AF_CONCAT_INNER(a, b)
// AF_ASSIGN(auto v, expr): declares v from a Result's value or returns its error.
#define AF_ASSIGN(decl, expr) AF_ASSIGN_IMPL(AF_CONCAT(afAssign_, __LINE__), decl, expr)
#define AF_ASSIGN_IMPL(tmp, decl, expr)        \
  auto tmp = (expr);                           \
  if (!tmp.ok()) return tmp.error();           \
  decl = std::move(tmp).value()

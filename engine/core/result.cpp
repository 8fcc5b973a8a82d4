#include "core/result.h"

namespace af {

const char* errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::InvalidFile: return "invalid_file";
    case ErrorCode::IoError: return "io_error";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::DeviceUnavailable: return "device_unavailable";
    case ErrorCode::DeviceLost: return "device_lost";
    case ErrorCode::NumericalFailure: return "numerical_failure";
    case ErrorCode::NotConverged: return "not_converged";
    case ErrorCode::Cancelled: return "cancelled";
  }
  return "unknown";
}

}  // namespace af

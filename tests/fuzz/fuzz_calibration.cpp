// C-arm calibration table JSON (parseCalibrationJson takes the text itself).
#include "fuzz_util.h"
#include "geometry/calibration_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  af::fuzz::noThrow("parseCalibrationJson", [&] {
    auto table = af::geometry::parseCalibrationJson(text, "fuzz.json");
    if (table.ok()) (void)af::geometry::calibrationToJson(table.value());
  });
  return 0;
}

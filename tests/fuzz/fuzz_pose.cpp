// C-arm pose JSON (carmPoseFromJson on the parsed document).
#include <nlohmann/json.hpp>

#include "fuzz_util.h"
#include "geometry/carm_pose_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto json = nlohmann::json::parse(data, data + size, nullptr, false);
  if (json.is_discarded()) return 0;
  af::fuzz::noThrow("carmPoseFromJson", [&] {
    auto pose = af::geometry::carmPoseFromJson(json, "fuzz.json", af::fuzz::scratchDir());
    if (pose.ok()) (void)af::geometry::carmPoseToJson(pose.value().pose).dump();
  });
  return 0;
}

// Scene JSON: parsed in memory (sceneFromJson), relative paths resolving into the scratch folder.
#include <nlohmann/json.hpp>

#include "fuzz_util.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto json = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) return 0;
  af::fuzz::noThrow("sceneFromJson", [&] {
    auto scene = af::scene::sceneFromJson(json, "fuzz.json", af::fuzz::scratchDir());
    if (scene.ok()) (void)af::scene::sceneToJson(scene.value()).dump();
  });
  return 0;
}

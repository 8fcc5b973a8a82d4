// Transfer-function files and presets (points, gradient factors, 2-D widgets, defaults) and the
// volume view's render description, resolved against a small vessel volume as vr and a scene's
// volume view resolve them. A render description that names a TF file is not resolved (the
// fuzzer's text must not become a path to read).
#include <cmath>

#include "core/volume.h"
#include "fuzz_util.h"
#include "render/volume/render_spec.h"
#include "render/volume/tf_presets.h"
#include "render/volume/transfer_tables.h"

namespace {

// A bright tube on a dark background with some spread: the automatic vessel thresholds (relative
// units) resolve on it.
const af::Volume& vesselVolume() {
  static const af::Volume v = [] {
    af::Volume vol = af::Volume::create({16, 16, 16}, af::VoxelType::Float32, af::Mat4(1.0)).value();
    for (int64_t k = 0; k < 16; ++k)
      for (int64_t j = 0; j < 16; ++j)
        for (int64_t i = 0; i < 16; ++i) {
          const double r = std::hypot(double(i) - 8.0, double(j) - 8.0);
          vol.setStored(vol.index(i, j, k), 1000.0 / (1.0 + std::exp(2.0 * (r - 4.0))) + double((i * 7 + j * 3 + k) % 5));
        }
    return vol;
  }();
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto json = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) return 0;
  af::fuzz::noThrow("transferPresetFromJson", [&] {
    auto preset = af::render::transferPresetFromJson(json, vesselVolume(), "fuzz.json");
    if (!preset.ok()) return;
    const af::render::TransferFunction tf = af::render::coveringWidgets(preset->transferFunction, preset->widgets);
    const std::vector<float> table = af::render::transferTable(tf, 64);
    (void)af::render::visibilityPrefix(table, tf, preset->widgets);
    for (double v : {tf.valueMin(), 0.5 * (tf.valueMin() + tf.valueMax()), tf.valueMax()})
      (void)preset->widgets.evaluate(v, 0.5 * preset->widgets.gradientMax());
    (void)preset->widgets.toJson().dump();
  });
  af::fuzz::noThrow("renderSpecFromJson", [&] {
    auto spec = af::render::renderSpecFromJson(json, "fuzz.json", af::fuzz::scratchDir());
    if (!spec.ok()) return;
    (void)af::render::renderSpecToJson(*spec).dump();
    const bool namesFile = spec->inlineTf.is_null() && (spec->tf.find('/') != std::string::npos || spec->tf.find('.') != std::string::npos);
    if (namesFile) return;
    auto resolved = af::render::resolveRenderSpec(*spec, vesselVolume());
    if (resolved.ok()) (void)af::render::validateRenderSettings(resolved->settings);
  });
  return 0;
}

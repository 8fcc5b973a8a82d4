// angiofuse info --in VOLUME: grid, spacing, placement, world bounds and value range.
#include <chrono>
#include <memory>

#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "io/volume_reader.h"

namespace af::app {

void registerInfoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Print a volume's dims, spacing, world bounds and value range");
  auto in = std::make_shared<std::string>();
  cmd->add_option("--in", *in, "volume: .nii / .nii.gz, a DICOM series folder, or a raw volume's .json sidecar")
      ->required();
  cmd->callback([in] {
    const auto start = std::chrono::steady_clock::now();
    const Volume volume = unwrap(io::readVolume(*in));
    nlohmann::json result = io::volumeInfoJson(volume);
    result["file"] = *in;
    result["read_ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    printResult(result);
  });
}

}  // namespace af::app

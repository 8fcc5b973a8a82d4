// angiofuse mpr: multiplanar reformation (axial, coronal, sagittal, oblique, or all three
// standard planes through one cursor), thin or thick slab, to grey PNG with the pixel geometry.
#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/cli/cli_values.h"
#include "apps/angiofuse/commands.h"
#include "apps/angiofuse/json_output.h"
#include "geometry/carm_pose.h"
#include "io/image_io.h"
#include "io/volume_reader.h"
#include "render/volume/mpr.h"
#include "vk/context.h"

namespace af::app {

namespace {

constexpr const char* kMprHelp = R"(Reformats VOLUME on a plane through --cursor X Y Z (world mm; default the volume's centre):
axial (seen from the feet), coronal (from the front), sagittal (from the patient's left), all
(the three, sharing the cursor: OUT becomes OUT_axial.png, OUT_coronal.png, OUT_sagittal.png),
or oblique (--normal, the viewing direction, and --up). Radiological convention: the patient's
right on the image's left. --thickness-mm T > 0 makes a thick slab: --slab mip, minip or average
over T across the plane, sampled every --step-mm. Pixels are --pixel-mm apart (default the
smallest voxel spacing). The PNG shows --window LOW HIGH (default the volume's range);
--values FILE.nii.gz also writes the physical values (float, pixel spacing in mm). Prints, per
plane, the world position of pixel (0, 0), the world step per pixel along a row and down a
column, the pixel spacing and the cursor's pixel.)";

struct MprArgs {
  std::string in, out, plane = "axial", slab = "mip", interpolation = "linear", values, device;
  std::vector<double> cursor, normal, up, window;
  double pixelMm = 0.0, thicknessMm = 0.0, stepMm = 0.0;
  int width = 0, height = 0;
};

Vec3 vec3Of(const std::vector<double>& v, const char* option) {
  const Vec3 r(v[0], v[1], v[2]);
  if (!allFinite(r)) throw CommandError(std::string("mpr: ") + option + " must be finite");
  return r;
}

std::string outputFor(const std::string& out, const std::string& plane, bool several) {
  if (!several) return out;
  const size_t dot = out.rfind('.');
  const std::string stem = dot == std::string::npos ? out : out.substr(0, dot);
  return stem + "_" + plane + (dot == std::string::npos ? ".png" : out.substr(dot));
}

void runMpr(const MprArgs& a) {
  auto volume = io::readVolume(a.in);
  if (!volume.ok()) throw CommandError("mpr: --in: " + volume.error().message);
  const Vec3 cursor = a.cursor.size() == 3 ? vec3Of(a.cursor, "--cursor") : volume->centerWorld();
  std::vector<render::MprOrientation> planes;
  if (a.plane == "all") planes = {render::MprOrientation::Axial, render::MprOrientation::Coronal, render::MprOrientation::Sagittal};
  else planes = {unwrap(render::mprOrientationFromName(a.plane))};
  if (planes[0] == render::MprOrientation::Oblique && (a.normal.size() != 3 || a.up.size() != 3))
    throw CommandError("mpr: --plane oblique needs --normal X Y Z and --up X Y Z");
  if (planes.size() > 1 && !a.values.empty()) throw CommandError("mpr: --values writes one plane (not with --plane all)");

  vk::ContextOptions options;
  options.device = a.device;
  auto ctx = vk::Context::create(options);
  if (!ctx.ok()) throw CommandError("mpr: " + ctx.error().message);
  auto renderer = unwrap(render::VolumeRenderer::create(**ctx));
  const Status uploaded = renderer->setVolume(*volume);
  if (!uploaded.ok()) throw CommandError("mpr: uploading '" + a.in + "': " + uploaded.error().message);
  const ValueRange range = volume->valueRange();
  io::PngWindow window{range.min, range.max > range.min ? range.max : range.min + 1.0};
  if (a.window.size() == 2) {
    if (!std::isfinite(a.window[0]) || !std::isfinite(a.window[1]) || !(a.window[0] < a.window[1]))
      throw CommandError("mpr: --window needs finite LOW < HIGH");
    window = {a.window[0], a.window[1]};
  }

  nlohmann::ordered_json result;
  result["cursor_mm"] = vecJson(cursor);
  nlohmann::json outPlanes = nlohmann::json::array();
  for (render::MprOrientation o : planes) {
    auto covering = o == render::MprOrientation::Oblique
                        ? render::mprViewCovering(cursor, vec3Of(a.normal, "--normal"), vec3Of(a.up, "--up"), *volume,
                                                  a.pixelMm, a.width, a.height)
                        : render::standardMprView(o, cursor, *volume, a.pixelMm, a.width, a.height);
    if (!covering.ok()) throw CommandError("mpr: " + covering.error().message);
    render::MprView view = *covering;
    view.thicknessMm = a.thicknessMm;
    if (a.stepMm > 0.0) view.stepMm = a.stepMm;
    view.slab = a.slab == "minip" ? ProjectionMode::Minimum : a.slab == "average" ? ProjectionMode::Mean : ProjectionMode::Maximum;
    view.interpolation = unwrap(render::interpolationFromName(a.interpolation));
    auto image = render::renderMpr(*renderer, *volume, view, range.min);
    if (!image.ok()) throw CommandError("mpr: " + image.error().message);
    const std::string out = outputFor(a.out, render::mprOrientationName(o), planes.size() > 1);
    check(io::writePng(image->values, out, window, 8));
    if (!a.values.empty()) {
      Volume values = unwrap(Volume::create({view.width, view.height, 1}, VoxelType::Float32,
                                            Volume::axisAlignedWorldFromVoxel({view.pixelMm, view.pixelMm, 1.0}, Vec3(0.0))));
      std::copy(image->values.pixels.begin(), image->values.pixels.end(), values.data<float>());
      const Status written = io::writeVolume(values, a.values);
      if (!written.ok()) throw CommandError("mpr: --values: " + written.error().message);
    }
    outPlanes.push_back({{"plane", render::mprOrientationName(o)},
                         {"out", out},
                         {"width", view.width},
                         {"height", view.height},
                         {"pixel_mm", view.pixelMm},
                         {"origin_mm", vecJson(image->originMm)},
                         {"du_mm", vecJson(image->duMm)},
                         {"dv_mm", vecJson(image->dvMm)},
                         {"cursor_px", {image->cursorPx.x, image->cursorPx.y}},
                         {"thickness_mm", view.thicknessMm},
                         {"gpu_ms", image->stats.gpuMs}});
  }
  result["planes"] = outPlanes;
  if (a.thicknessMm > 0.0) result["slab"] = a.slab;
  result["window"] = {window.low, window.high};
  result["device"] = (*ctx)->deviceName();
  printResult(nlohmann::json(result));
}

}  // namespace

void registerMprCommand(CLI::App& app) {
  auto a = std::make_shared<MprArgs>();
  CLI::App* cmd = app.add_subcommand("mpr", "multiplanar reformation (axial, coronal, sagittal, oblique; thick slab) to PNG");
  cmd->footer(kMprHelp);
  cmd->add_option("--in", a->in, "volume (NIfTI, DICOM folder, raw + JSON)")->required();
  cmd->add_option("--out", a->out, "output PNG (8-bit grey)")->required();
  cmd->add_option("--plane", a->plane, "axial | coronal | sagittal | oblique | all (default axial)")
      ->check(CLI::IsMember({"axial", "coronal", "sagittal", "oblique", "all"}));
  cmd->add_option("--cursor", a->cursor, "world point X Y Z (mm) the planes pass through (default: the volume's centre)")
      ->expected(3)
      ->check(inRange(geometry::kPositionMmRange));
  cmd->add_option("--normal", a->normal, "oblique: viewing direction X Y Z")->expected(3);
  cmd->add_option("--up", a->up, "oblique: image up X Y Z")->expected(3);
  cmd->add_option("--pixel-mm", a->pixelMm, "pixel spacing (default: the smallest voxel spacing)")
      ->check(inRange(render::kMprPixelMmRange));
  cmd->add_option("--width", a->width, "image width (default: covers the volume)")->check(inRange(geometry::kCameraPxRange));
  cmd->add_option("--height", a->height, "image height (default: covers the volume)")->check(inRange(geometry::kCameraPxRange));
  cmd->add_option("--thickness-mm", a->thicknessMm, "thick slab across the plane, mm (default 0: the plane)")
      ->check(inRange(render::kMprSlabThicknessMmRange));
  cmd->add_option("--slab", a->slab, "thick slab: mip | minip | average (default mip)")->check(CLI::IsMember({"mip", "minip", "average"}));
  cmd->add_option("--step-mm", a->stepMm, "thick slab sample spacing (default: half the smallest voxel spacing)")
      ->check(inRange(render::kRayStepMmRange));
  cmd->add_option("--interpolation", a->interpolation, "nearest | linear | cubic (default linear)")
      ->check(CLI::IsMember({"nearest", "linear", "cubic"}));
  cmd->add_option("--window", a->window, "values shown black and white (default: the volume's range)")->expected(2);
  cmd->add_option("--values", a->values, "also write the physical values as float NIfTI (.nii/.nii.gz)");
  cmd->add_option("--device", a->device, "Vulkan device name substring or index (default: $ANGIOFUSE_DEVICE, GPU, lavapipe)");
  cmd->callback([a]() { runMpr(*a); });
}

}  // namespace af::app

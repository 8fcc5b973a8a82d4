#include "apps/viewer/viewer_faults.h"

#include <unistd.h>

#include <filesystem>

#include "apps/viewer/viewer_session.h"
#include "io/mesh_io.h"
#include "io/nifti_writer.h"
#include "vk/vk_check.h"

namespace af::app {

namespace {
bool isLayerLoad(InjectedFault f) { return f == InjectedFault::MeshLoad || f == InjectedFault::VolumeLoad; }
}  // namespace

Result<std::unique_ptr<ViewerFaults>> ViewerFaults::create(ViewerFaultOptions o, const FusedInputs& in) {
  std::unique_ptr<ViewerFaults> f(new ViewerFaults());
  for (const std::string& name : o.session) {
    AF_ASSIGN(const InjectedFault kind, injectedFaultNamed(name));
    // The layer faults act on a layer that is there: a mesh to read or build a pipeline for, a volume to read.
    if ((kind == InjectedFault::MeshLoad || kind == InjectedFault::ShaderBuild) && !in.mesh)
      return makeError(ErrorCode::InvalidArgument, "--inject-fault " + name + ": the fused view has no vessel mesh");
    if (isLayerLoad(kind) && (!in.mesh || !in.softTissue || !in.softTissue->volume))
      return makeError(ErrorCode::InvalidArgument, "--inject-fault " + name + " needs both the vessel mesh and the slab layer");
    f->faults_.push_back(kind);
  }
  if (!o.window.empty()) {
    AF_ASSIGN(const InjectedFault kind, injectedFaultNamed(o.window));
    switch (kind) {
      case InjectedFault::DeviceLost: f->windowResult_ = VK_ERROR_DEVICE_LOST; break;
      case InjectedFault::OutOfDeviceMemory: f->windowResult_ = VK_ERROR_OUT_OF_DEVICE_MEMORY; break;
      case InjectedFault::OutOfHostMemory: f->windowResult_ = VK_ERROR_OUT_OF_HOST_MEMORY; break;
      default:
        return makeError(ErrorCode::InvalidArgument, "--inject-window-fault " + o.window +
                                                         ": only device_lost, out_of_device_memory, out_of_host_memory");
    }
  }
  f->injector_.vulkanCallsAfter = o.vulkanCallsAfter;
  f->injector_.recoveryFaults = o.recoveryFaults;
  f->o_ = std::move(o);
  return f;
}

ViewerFaults::~ViewerFaults() {
  std::error_code ec;
  if (removeLayerDir_) std::filesystem::remove_all(layerDir_, ec);
}

Result<std::unique_ptr<LayerSource>> ViewerFaults::layerSource(const FusedInputs& in) {
  bool files = false;
  for (InjectedFault k : faults_) files = files || isLayerLoad(k);
  if (!files) return std::unique_ptr<LayerSource>();
  removeLayerDir_ = o_.outDir.empty();
  layerDir_ = removeLayerDir_ ? (std::filesystem::temp_directory_path() /
                                 ("angiofuse-viewer-layers-" + std::to_string(::getpid()))).string()
                              : o_.outDir + "/layers";
  std::error_code ec;
  std::filesystem::create_directories(layerDir_, ec);
  if (ec) return makeError(ErrorCode::IoError, "'" + layerDir_ + "': cannot create the folder: " + ec.message());
  const FileLayerSource::Paths paths{layerDir_ + "/vessels.ply", layerDir_ + "/vessels_preview.ply", layerDir_ + "/ct.nii"};
  AF_TRY(io::writeMesh(*in.mesh, paths.mesh));
  AF_TRY(io::writeMesh(in.previewMesh ? *in.previewMesh : *in.mesh, paths.previewMesh));
  AF_TRY(io::writeNifti(*in.softTissue->volume, paths.volume));
  return std::unique_ptr<LayerSource>(std::make_unique<FileLayerSource>(paths, *sessionLayersOf(in, false)));
}

void ViewerFaults::beforeFrame(int frame, ViewerSession& fused, ViewerLiveLog& log) {
  if (next_ >= faults_.size() || frame < o_.firstFrame + int(next_) * o_.framesPerFault) return;
  if (fused.live().status().state != LiveState::Full) return;  // the previous one has not recovered yet
  log.onFault(o_.session[next_], fused.live().failures().size());
  const InjectedFault kind = faults_[next_++];
  fused.beforeNextDelivery([this, kind](LiveSession& s, const LiveInput& in) { injector_.inject(kind, s, in); });
}

void ViewerFaults::beforePresent(int frame) {
  if (!windowResult_ || windowArmed_ || frame < o_.firstFrame) return;
  vk::injectFaultOnThisThreadAfter(1, *windowResult_);
  windowArmed_ = true;
}

bool ViewerFaults::done(const ViewerSession& fused) const {
  return next_ >= faults_.size() && fused.live().status().state == LiveState::Full;
}

}  // namespace af::app

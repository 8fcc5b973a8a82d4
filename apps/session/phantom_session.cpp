#include "core/timing.h"
#include "apps/session/phantom_session.h"

#include <chrono>

#include "core/log.h"
#include "registration/registration.h"
#include "registration/target_error.h"
#include "segmentation/mesh_decimation.h"
#include "vk/context.h"

namespace af::app {

Mat4 sessionMovingFromFixed() {
  return rigidFromRotationVector(glm::normalize(Vec3(0.3, 1.0, 0.2)) * degToRad(6.0), {8.0, -5.0, 4.0});
}

render::SoftTissueLayer PhantomSession::softTissueLayer() const {
  render::SoftTissueLayer layer;
  layer.volume = &ct.volume;
  layer.movingFromFixed = movingFromFixed;
  layer.transferFunction = transferFunction;
  layer.slab = slab;
  return layer;
}

std::shared_ptr<SessionLayers> PhantomSession::liveLayers(bool withData) const {
  auto layers = std::make_shared<SessionLayers>();
  if (withData) {
    layers->mesh = vessels.mesh;
    layers->previewMesh = previewMesh;
    layers->volume = ct.volume;
  }
  const render::SoftTissueLayer layer = softTissueLayer();
  layers->movingFromFixed = layer.movingFromFixed;
  layers->transferFunction = layer.transferFunction;
  layers->samplesPerVoxel = layer.samplesPerVoxel;
  return layers;
}

Result<std::unique_ptr<PhantomSession>> buildPhantomSession(const vk::Context& ctx, const PhantomSessionOptions& o) {
  auto s = std::make_unique<PhantomSession>();
  auto t0 = std::chrono::steady_clock::now();
  sim::PhantomOptions angio;
  angio.kind = sim::PhantomKind::Angio;
  angio.size = o.gridSize;
  AF_ASSIGN(s->angio, sim::generatePhantom(angio));
  s->timingsMs["phantom_angio"] = millisecondsSince(t0);

  t0 = std::chrono::steady_clock::now();
  sim::PhantomOptions ct = angio;
  ct.kind = sim::PhantomKind::Ct;
  ct.movingFromFixed = s->trueMovingFromFixed = sessionMovingFromFixed();
  AF_ASSIGN(s->ct, sim::generatePhantom(ct));
  s->ctInFixedWorld = s->ct.volume;
  s->ctInFixedWorld.setWorldFromVoxel(s->ct.fixedFromVoxel);
  s->timingsMs["phantom_ct"] = millisecondsSince(t0);

  s->movingFromFixed = s->trueMovingFromFixed;
  if (o.registerVolumes) {
    t0 = std::chrono::steady_clock::now();
    registration::RegistrationOptions ro;
    AF_ASSIGN(registration::RegistrationResult r, registration::registerRigid(s->angio.volume, s->ct.volume, ro, &ctx));
    const auto tre = registration::targetRegistrationError(r.movingFromFixed, s->trueMovingFromFixed,
                                                            registration::targetPointsInFixed(s->angio.volume));
    s->movingFromFixed = r.movingFromFixed;
    s->registration = {{"converged", r.converged}, {"evaluations", r.evaluations}, {"seconds", r.seconds},
                       {"value", r.value}, {"mean_tre_mm", tre.meanMm}, {"max_tre_mm", tre.maxMm},
                       {"verdict", r.verdict.reason}, {"confidence", r.verdict.confidence}};
    s->registrationUnconfirmed = !r.verdict.confirmed;
    s->timingsMs["registration"] = millisecondsSince(t0);
    if (!r.verdict.confirmed)
      logWarn("registration is not confirmed (" + r.verdict.detail + "); the fused view marks it as unconfirmed");
  }

  seg::VesselSegmentationOptions so;
  so.maxTriangles = o.maxTriangles;
  AF_ASSIGN(s->vessels, seg::segmentVessels(s->angio.volume, so));
  s->timingsMs["segmentation"] = s->vessels.totalMs;
  // Moving frames draw a decimated mesh: llvmpipe's vertex and triangle set-up cost per
  // triangle regardless of resolution, so the level of detail follows the resolution drop.
  t0 = std::chrono::steady_clock::now();
  s->previewMesh = s->vessels.mesh;
  if (o.previewTriangles > 0 && int64_t(s->previewMesh.triangleCount()) > o.previewTriangles) {
    seg::DecimationOptions d;
    d.maxTriangles = o.previewTriangles;
    AF_TRY(seg::decimateToBudget(s->previewMesh, d));
    computeVertexNormals(s->previewMesh);
  }
  s->timingsMs["preview_mesh"] = millisecondsSince(t0);

  geometry::CarmPose& pose = s->pose;
  pose.primaryDeg = 20.0;
  pose.secondaryDeg = 10.0;
  pose.detectorWidthPx = o.detectorWidthPx;
  pose.detectorHeightPx = o.detectorHeightPx;
  pose.pixelPitchMm = Vec2(o.detectorMm / o.detectorWidthPx);
  AF_TRY(geometry::validateCarmPose(pose));
  // A 20 mm slab through the tumour, parallel to the detector at the start pose (the usual
  // clinical set-up: the slab shows the anatomy around the pathology in the projection plane).
  AF_ASSIGN(geometry::CarmGeometry startGeometry, geometry::computeCarmGeometry(pose));
  s->slab = {{-28.0, 25.0, 28.0}, startGeometry.detectorNormalWorld, 20.0};

  t0 = std::chrono::steady_clock::now();
  fluoro::FluoroSimulatorOptions fo;
  fo.frameCount = o.fluoroFrames;
  fo.framesPerSecond = o.framesPerSecond;
  AF_ASSIGN(fluoro::GuidewirePath path, fluoro::guidewirePathTo(s->angio.anatomy.vessels, fluoro::VesselTarget::Aneurysm));
  const int sweepFrames = o.sweepFrames > 0 ? std::min(o.sweepFrames, o.fluoroFrames) : o.fluoroFrames;
  const fluoro::PoseAtFrame sweep = fluoro::primarySweep(pose, o.sweepDeg, sweepFrames);
  const fluoro::PoseAtFrame poses = [sweep, sweepFrames](int i) { return sweep(std::min(i, sweepFrames - 1)); };
  AF_ASSIGN(s->fluoro, fluoro::FluoroSimulator::create(ctx, s->ctInFixedWorld, std::move(path), poses, std::nullopt, fo));
  s->timingsMs["fluoro_setup"] = millisecondsSince(t0);
  return s;
}

}  // namespace af::app

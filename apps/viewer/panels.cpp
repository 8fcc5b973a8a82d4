#include "apps/viewer/panels.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/volume/tf_presets.h"

namespace af::app {

namespace {

void report(PanelState& st, const Status& s) {
  if (s.ok()) return;
  st.message = s.error().message;
  std::fprintf(stderr, "angiofuse-viewer: %s\n", st.message.c_str());
}

bool comboOf(const char* label, std::string& value, const std::vector<std::string>& options) {
  bool changed = false;
  if (ImGui::BeginCombo(label, value.c_str())) {
    for (const std::string& o : options)
      if (ImGui::Selectable(o.c_str(), o == value)) value = o, changed = true;
    ImGui::EndCombo();
  }
  return changed;
}

bool dragVec3(const char* label, Vec3& v, float speed) {
  float f[3] = {float(v.x), float(v.y), float(v.z)};
  if (!ImGui::DragFloat3(label, f, speed)) return false;
  v = Vec3(f[0], f[1], f[2]);
  return true;
}

// A unit direction as two angles (azimuth about +z from +y, elevation towards +z).
bool directionAngles(const char* label, Vec3& dir) {
  const Vec3 d = glm::normalize(dir);
  float az = float(radToDeg(std::atan2(-d.x, d.y))), el = float(radToDeg(std::asin(std::clamp(d.z, -1.0, 1.0))));
  float a[2] = {az, el};
  if (!ImGui::SliderFloat2(label, a, -180.0f, 180.0f, "%.0f deg")) return false;
  a[1] = std::clamp(a[1], -90.0f, 90.0f);
  const double azr = degToRad(a[0]), elr = degToRad(a[1]);
  dir = Vec3(-std::sin(azr) * std::cos(elr), std::cos(azr) * std::cos(elr), std::sin(elr));
  return true;
}

void viewsPanel(PanelState& st, const PanelTargets&) {
  int m = int(st.mode);
  const char* names[] = {"grid (all four)", "fused C-arm", "volume rendering", "MPR", "angioscopy"};
  for (int i = 0; i < 5; ++i) {
    if (ImGui::RadioButton(names[i], m == i)) st.mode = ViewMode(i);
    if (i % 2 == 0 && i < 4) ImGui::SameLine();
  }
}

// The patient-motion check's verdict: red when the patient moved or the check cannot tell.
void motionLine(const MotionVerdict& v) {
  if (!v.known) {
    ImGui::TextDisabled("patient motion: checking...");
    return;
  }
  const ImVec4 colour = v.moved ? ImVec4(1.0f, 0.25f, 0.2f, 1.0f) : ImVec4(0.4f, 0.9f, 0.4f, 1.0f);
  ImGui::TextColored(colour, "patient motion: %s", v.text.c_str());
  ImGui::TextDisabled("  shift %.2f mm at the isocentre, similarity %.3f (frame at %.1f s)", v.displacementMm, v.similarity,
                      v.atSeconds);
}

// The live session's state: green while the fused view is shown, amber while the live frames
// come from the device's fluoroscopy-only renderer, red from the CPU (the banner's colours).
void liveLine(const LiveStatus& s) {
  if (s.path == LivePath::Fused) {
    ImGui::TextColored(ImVec4(0.4f, 0.9f, 0.4f, 1.0f), "live: fused view (3-D layers on)");
    return;
  }
  const ImVec4 colour = s.path == LivePath::CpuFluoroOnly ? ImVec4(1.0f, 0.25f, 0.2f, 1.0f) : ImVec4(1.0f, 0.7f, 0.0f, 1.0f);
  ImGui::TextColored(colour, "live: %s, %s", liveStateName(s.state), livePathName(s.path));
  ImGui::TextColored(colour, "  3-D layers off: %s, rebuild attempt %d", liveFailureName(s.failure), s.attempt);
  ImGui::TextWrapped("  %s", s.text.c_str());
}

void fusedPanel(PanelState& st, ViewerSession& f) {
  FusedLayers layers = f.layers();
  bool changed = ImGui::Checkbox("vessel mesh", &layers.mesh);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("slab", &layers.slab);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("fluoroscopy", &layers.fluoro);
  if (changed) report(st, f.setLayers(layers));
  geometry::CarmPose pose = f.pose();
  float angles[2] = {float(pose.primaryDeg), float(pose.secondaryDeg)};
  float sid = float(pose.sidMm);
  bool poseChanged = ImGui::SliderFloat2("LAO/RAO, CRA/CAU", angles, -90.0f, 90.0f, "%.1f deg");
  poseChanged |= ImGui::SliderFloat("SID mm", &sid, float(pose.sodMm) + 50.0f, 2000.0f, "%.0f");
  if (poseChanged) {
    pose.primaryDeg = angles[0];
    pose.secondaryDeg = std::clamp(double(angles[1]), -89.0, 89.0);
    pose.sidMm = sid;
    f.setPose(pose);
  }
  if (f.hasSlab()) {
    render::Slab slab = f.slab();
    bool slabChanged = dragVec3("slab centre mm", slab.centerMm, 0.5f);
    slabChanged |= directionAngles("slab normal az/el", slab.normal);
    float thickness = float(slab.thicknessMm);
    if (ImGui::SliderFloat("slab thickness mm", &thickness, 1.0f, 100.0f, "%.1f")) slab.thicknessMm = thickness, slabChanged = true;
    if (slabChanged) report(st, f.setSlab(slab));
  }
  if (f.registrationUnconfirmed()) ImGui::TextColored(ImVec4(1.0f, 0.7f, 0.0f, 1.0f), "registration NOT confirmed (striped border)");
  ImGui::TextDisabled("drag: C-arm angles; wheel: slab; space: pause; R: reset");
}

void volumePanel(PanelState& st, VolumeViews& v) {
  render::RenderSpec spec = v.vr().spec;
  bool changed = comboOf("mode", spec.mode, {"dvr", "mip", "minip", "xray", "xraysum", "cvp", "iso"});
  changed |= comboOf("method", spec.method, {"raycast", "slicing"});
  // Classification and step show what is in use (the preset's defaults until the user picks).
  const render::VolumeRenderSettings& inUse = v.vr().resolved.settings;
  std::string classification = spec.classification.value_or(render::classificationName(inUse.classification));
  if (comboOf("classification", classification, {"post", "pre", "preintegrated"})) spec.classification = classification, changed = true;
  changed |= comboOf("interpolation", spec.interpolation, {"nearest", "linear", "cubic"});
  float step = float(spec.stepMm.value_or(inUse.stepMm));
  if (ImGui::SliderFloat("step mm", &step, 0.05f, 4.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) spec.stepMm = step, changed = true;
  changed |= ImGui::Checkbox("shading", &spec.shading);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("empty-space skipping", &spec.skipping);
  const ValueRange r = v.range();
  if (spec.mode != "dvr" && spec.mode != "iso") {
    const auto& s = v.vr().resolved.settings;
    float w[2] = {float(s.windowLow), float(s.windowHigh)};
    if (ImGui::DragFloat2("window", w, float((r.max - r.min) / 500.0)) && w[0] < w[1])
      spec.window = std::array<double, 2>{w[0], w[1]}, changed = true;
  }
  if (spec.mode == "iso") {
    float iso = float(v.vr().resolved.settings.isoValue);
    if (ImGui::SliderFloat("iso value", &iso, float(r.min), float(r.max))) spec.iso = iso, changed = true;
    // The search between samples for surfaces the step misses (render_settings.h); 0: off.
    float refine = float(spec.isoRefineMm);
    if (ImGui::SliderFloat("search between samples mm", &refine, 0.0f, 1.0f, "%.2f"))
      spec.isoRefineMm = refine, changed = true;
  }
  std::vector<std::string> presets = render::transferPresetNames();
  const bool presetChanged = comboOf("TF preset", st.tfPreset, presets);
  if (presetChanged) spec.tf = st.tfPreset, spec.inlineTf = nullptr;
  if (changed || presetChanged) {
    const Status s = v.applySpec(spec, presetChanged);
    report(st, s);
    if (s.ok() && presetChanged) loadTfIntoEditor(st, v);
  }
  if (spec.mode == "dvr") {
    if (st.tfPoints.empty()) loadTfIntoEditor(st, v);
    if (editTransferFunction(st.tfEditor, st.tfPoints, v.histogram(), r)) {
      auto tf = render::TransferFunction::create(st.tfPoints);
      if (tf.ok()) v.setEditedTf(*tf);
      else report(st, tf.error());
    }
  }
  ImGui::TextDisabled("drag: orbit; wheel: zoom");
}

void mprPanel(PanelState&, VolumeViews& v) {
  MprState& m = v.mpr();
  bool changed = false;
  int o = int(m.orientation);
  const char* planes[] = {"axial", "coronal", "sagittal", "oblique"};
  if (ImGui::Combo("plane", &o, planes, 4)) m.orientation = render::MprOrientation(o), changed = true;
  changed |= dragVec3("cursor mm", m.cursorMm, 0.5f);
  if (m.orientation == render::MprOrientation::Oblique) {
    changed |= directionAngles("normal az/el", m.obliqueNormal);
    const Vec3 n = glm::normalize(m.obliqueNormal), z(0.0, 0.0, 1.0), y(0.0, 1.0, 0.0);
    const Vec3 helper = std::abs(glm::dot(n, z)) < 0.95 ? z : y;
    m.obliqueUp = glm::normalize(helper - glm::dot(helper, n) * n);
  }
  float thickness = float(m.thicknessMm);
  if (ImGui::SliderFloat("slab thickness mm", &thickness, 0.0f, 50.0f, "%.1f")) m.thicknessMm = thickness, changed = true;
  int slab = int(m.slab);
  const char* slabs[] = {"MIP", "MinIP", "average"};
  if (m.thicknessMm > 0.0 && ImGui::Combo("thick slab", &slab, slabs, 3)) m.slab = ProjectionMode(slab), changed = true;
  const ValueRange r = v.range();
  float w[2] = {float(m.windowLow), float(m.windowHigh)};
  if (ImGui::DragFloat2("window", w, float((r.max - r.min) / 500.0)) && w[0] < w[1])
    m.windowLow = w[0], m.windowHigh = w[1], changed = true;
  if (changed) v.touchMpr();
  ImGui::Text("pixel %.2f mm   %d x %d", v.mprView().pixelMm, v.mprView().width, v.mprView().height);
  ImGui::TextDisabled("drag: move the shared cursor; wheel: through the planes");
}

void angioscopyPanel(PanelState& st, AngioscopyView& a) {
  AngioscopyControls& c = a.controls();
  float fov = float(c.fovDeg), thrust = float(c.thrust), fps = float(c.targetFps);
  if (ImGui::SliderFloat("field of view", &fov, 10.0f, 120.0f, "%.0f deg")) c.fovDeg = fov;
  if (ImGui::SliderFloat("thrust", &thrust, -60.0f, 60.0f, "%.0f mm/s^2")) c.thrust = thrust;
  ImGui::Checkbox("zoom rendering while moving", &c.zoomRendering);
  if (ImGui::SliderFloat("target fps", &fps, 5.0f, 60.0f, "%.0f")) c.targetFps = fps;
  if (ImGui::IsItemDeactivatedAfterEdit()) report(st, a.applyControls());  // a new zoom policy
  float thresholds[2] = {float(c.pick.opacityThreshold), float(c.pick.sampleOpacityThreshold)};
  if (ImGui::SliderFloat2("pick / sample opacity", thresholds, 0.01f, 0.99f, "%.2f"))
    c.pick.opacityThreshold = thresholds[0], c.pick.sampleOpacityThreshold = std::min(thresholds[1], 0.98f);
  float speed = float(c.flySpeedMmPerS);
  if (ImGui::SliderFloat("fly speed", &speed, -40.0f, 40.0f, "%.0f mm/s")) c.flySpeedMmPerS = speed;
  if (!a.flying() && ImGui::Button("fly along the nearest centreline")) report(st, a.startFlyThrough());
  if (a.flying() && ImGui::Button("stop flying")) a.stopFlyThrough();
  if (ImGui::Button("reset camera")) report(st, a.resetPose());
  ImGui::SameLine();
  ImGui::Checkbox("ruler mode (click twice)", &st.rulerMode);
  const angioscopy::CameraState& s = a.state();
  ImGui::Text("eye %.1f %.1f %.1f mm", s.positionMm.x, s.positionMm.y, s.positionMm.z);
  ImGui::Text("speed %.1f mm/s   zoom scale %.2f", glm::length(s.velocityMmPerS), a.lastScale());
  for (size_t i = 0; i < a.rulers().size(); ++i) ImGui::Text("ruler %zu: %.2f mm", i + 1, a.rulers()[i].lengthMm());
  if (!a.rulers().empty() && ImGui::Button("clear rulers")) a.clearRulers();
  ImGui::TextDisabled("wheel: push forward/back; drag: turn");
}

void timingsPanel(const FrameTimings& t) {
  for (const auto& [name, values] : t.ms) {
    if (values.empty()) continue;
    std::vector<float> sorted(values.begin(), values.end());
    std::sort(sorted.begin(), sorted.end());
    const std::vector<float> line(values.begin(), values.end());
    ImGui::Text("%s: last %.1f ms, p50 %.1f ms (%zu frames)", name.c_str(), double(values.back()),
                double(sorted[sorted.size() / 2]), values.size());
    ImGui::PushID(name.c_str());
    ImGui::PlotLines("", line.data(), int(line.size()), 0, nullptr, 0.0f, std::max(1.0f, sorted.back()),
                     ImVec2(ImGui::GetContentRegionAvail().x, 28.0f));
    ImGui::PopID();
  }
}

}  // namespace

void FrameTimings::add(const std::string& what, double milliseconds) {
  std::deque<float>& d = ms[what];
  d.push_back(float(milliseconds));
  if (d.size() > kHistory) d.pop_front();
}

void loadTfIntoEditor(PanelState& st, const VolumeViews& v) {
  const VrState& vr = v.vr();
  const render::TransferFunction& tf = vr.editedTf ? *vr.editedTf : vr.resolved.settings.transferFunction;
  st.tfPoints = tf.points();
  st.tfEditor = {};
  st.tfEditor.tauScale = tauScaleFor(st.tfPoints);
}

void drawPanels(PanelState& st, const PanelTargets& t, float left, float height) {
  ImGui::SetNextWindowPos(ImVec2(left, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(float(kPanelWidthPx), height));
  ImGui::Begin("angiofuse", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::TextWrapped("%s on %s", t.source.c_str(), t.device.c_str());
  if (ImGui::CollapsingHeader("Views", ImGuiTreeNodeFlags_DefaultOpen)) viewsPanel(st, t);
  if (t.fused && ImGui::CollapsingHeader("Fused C-arm view", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (t.live) liveLine(*t.live);
    fusedPanel(st, *t.fused);
    if (t.motion) motionLine(*t.motion);
  }
  if (t.volumes && ImGui::CollapsingHeader("Volume rendering")) volumePanel(st, *t.volumes);
  if (t.volumes && ImGui::CollapsingHeader("MPR")) mprPanel(st, *t.volumes);
  if (t.angioscopy && ImGui::CollapsingHeader("Angioscopy")) angioscopyPanel(st, *t.angioscopy);
  if (t.timings && ImGui::CollapsingHeader("Frame timings", ImGuiTreeNodeFlags_DefaultOpen)) timingsPanel(*t.timings);
  if (!st.message.empty()) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "%s", st.message.c_str());
  ImGui::End();
}

}  // namespace af::app

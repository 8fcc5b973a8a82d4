#include "fluoro/guidewire_path.h"

#include <algorithm>
#include <string>

namespace af::fluoro {

const char* vesselTargetName(VesselTarget target) {
  return target == VesselTarget::Aneurysm ? "aneurysm" : "avm";
}

Result<VesselTarget> vesselTargetFromName(const std::string& name) {
  if (name == "avm") return VesselTarget::AvmFeeder;
  if (name == "aneurysm") return VesselTarget::Aneurysm;
  return makeError(ErrorCode::InvalidArgument, "unknown vessel target '" + name + "' (expected avm or aneurysm)");
}

Vec3 GuidewirePath::pointAt(double sMm) const {
  if (pointsMm.empty()) return Vec3(0.0);
  if (!(sMm > 0.0)) return pointsMm.front();
  if (sMm >= lengthMm()) return pointsMm.back();
  // First point with arc length > s: the tip lies on the segment ending there.
  const size_t i = size_t(std::upper_bound(arcLengthMm.begin(), arcLengthMm.end(), sMm) - arcLengthMm.begin());
  const double f = (sMm - arcLengthMm[i - 1]) / (arcLengthMm[i] - arcLengthMm[i - 1]);
  return pointsMm[i - 1] + f * (pointsMm[i] - pointsMm[i - 1]);
}

std::vector<Vec3> GuidewirePath::inserted(double insertedMm) const {
  std::vector<Vec3> out;
  if (pointsMm.size() < 2 || !(insertedMm > 0.0)) return out;
  const double s = std::min(insertedMm, lengthMm());
  for (size_t i = 0; i < pointsMm.size() && arcLengthMm[i] < s; ++i) out.push_back(pointsMm[i]);
  out.push_back(pointAt(s));
  // A tip that lands within rounding of the last kept point would make a zero-length piece.
  if (out.size() > 2 && glm::length(out.back() - out[out.size() - 2]) < 1e-9) out.erase(out.end() - 2);
  return out;
}

Result<GuidewirePath> makeGuidewirePath(const std::vector<Vec3>& pointsMm) {
  GuidewirePath path;
  for (const Vec3& p : pointsMm) {
    if (!allFinite(p)) return makeError(ErrorCode::InvalidArgument, "guidewire path has a non-finite point");
    if (!path.pointsMm.empty() && glm::length(p - path.pointsMm.back()) < 1e-9) continue;
    path.arcLengthMm.push_back(path.pointsMm.empty() ? 0.0
                                                     : path.arcLengthMm.back() + glm::length(p - path.pointsMm.back()));
    path.pointsMm.push_back(p);
  }
  if (path.pointsMm.size() < 2)
    return makeError(ErrorCode::InvalidArgument, "guidewire path needs at least two distinct points");
  return path;
}

Result<GuidewirePath> guidewirePathToSegmentEnd(const sim::VesselTree& tree, int segment) {
  const int count = int(tree.segments.size());
  if (segment < 0 || segment >= count)
    return makeError(ErrorCode::InvalidArgument, "vessel segment " + std::to_string(segment) + " does not exist (tree has " +
                                                     std::to_string(count) + ")");
  // Chain root ... target; each entry's end index is the point where the next one branches off.
  std::vector<int> chain;
  for (int s = segment; s >= 0; s = tree.segments[size_t(s)].parent) {
    if (int(chain.size()) > count) return makeError(ErrorCode::InvalidArgument, "vessel tree has a parent cycle");
    chain.push_back(s);
  }
  std::reverse(chain.begin(), chain.end());
  std::vector<Vec3> points;
  for (size_t c = 0; c < chain.size(); ++c) {
    const sim::VesselSegment& seg = tree.segments[size_t(chain[c])];
    const size_t last = c + 1 < chain.size() ? size_t(tree.segments[size_t(chain[c + 1])].parentPointIndex)
                                             : seg.pointsMm.size() - 1;
    if (last >= seg.pointsMm.size()) return makeError(ErrorCode::InvalidArgument, "vessel tree has a bad parentPointIndex");
    // The child's first point repeats the branch point; makeGuidewirePath drops the duplicate.
    for (size_t i = 0; i <= last; ++i) points.push_back(seg.pointsMm[i]);
  }
  return makeGuidewirePath(points);
}

Result<GuidewirePath> guidewirePathTo(const sim::VesselTree& tree, VesselTarget target) {
  if (target == VesselTarget::AvmFeeder) {
    if (tree.nidus.feederSegment < 0) return makeError(ErrorCode::InvalidArgument, "vessel tree has no AVM feeder");
    return guidewirePathToSegmentEnd(tree, tree.nidus.feederSegment);
  }
  const sim::Aneurysm& a = tree.aneurysm;
  if (a.radiusMm <= 0.0 || a.segment < 0 || a.segment >= int(tree.segments.size()))
    return makeError(ErrorCode::InvalidArgument, "vessel tree has no aneurysm");
  const sim::VesselSegment& seg = tree.segments[size_t(a.segment)];
  AF_ASSIGN(GuidewirePath toSegment, guidewirePathToSegmentEnd(tree, a.segment));
  // Cut the route at the neck, then leave the parent vessel for the sac centre.
  const Vec3 neck = seg.pointsMm[size_t(std::clamp(a.pointIndex, 0, int(seg.pointsMm.size()) - 1))];
  std::vector<Vec3> points;
  for (const Vec3& p : toSegment.pointsMm) {
    points.push_back(p);
    if (p == neck) break;
  }
  points.push_back(a.centerMm);
  return makeGuidewirePath(points);
}

GuidewirePath transformPath(const GuidewirePath& path, const Mat4& aFromB) {
  std::vector<Vec3> points;
  points.reserve(path.pointsMm.size());
  for (const Vec3& p : path.pointsMm) points.push_back(transformPoint(aFromB, p));
  // A rigid map keeps lengths, so this cannot fail for a path that was valid.
  return makeGuidewirePath(points).value();
}

}  // namespace af::fluoro

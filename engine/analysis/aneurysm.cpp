#include "analysis/aneurysm.h"

#include "analysis/field_sampler.h"
#include "segmentation/parallel.h"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>

namespace af::analysis {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Eigenvector of the smallest eigenvalue of a symmetric 3x3 matrix (cyclic Jacobi).
Vec3 smallestEigenvector(double a[3][3]) {
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (std::abs(a[p][q]) < 1e-300) continue;
        const double theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; ++k) {  // A = J^T A J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (a[i][i] < a[best][best]) best = i;
  return glm::normalize(Vec3(v[0][best], v[1][best], v[2][best]));
}

double largestDistance(const std::vector<Vec3>& p) {
  double best = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) best = std::max(best, glm::length(p[i] - p[j]));
  return best;
}

struct SacContext {
  const CentrelineGraph& graph;
  const Volume& labels;
  const Volume& field;
  const AneurysmOptions& o;
  std::vector<double> segmentRadius;             // median radius per segment
  std::vector<std::vector<Vec3>> tubePoints;     // the parent tube's ball centres per segment
  std::vector<double> tubeRadius;                // their radius per segment
  std::vector<std::pair<Vec3, Vec3>> tubeBounds; // the box around each segment's balls (skips the far ones)
};

int64_t roundIndex(double v) { return int64_t(std::floor(v + 0.5)); }

Result<AneurysmMeasures> measureSac(const SacContext& ctx, int sacSegment, const Vec3& startMm, double sacRadiusMm,
                                    std::vector<int64_t>* sacVoxelsOut = nullptr, bool strictStart = false) {
  const Volume& labels = ctx.labels;
  const Dims3& d = labels.dims();
  const Vec3 sp = labels.spacingMm();
  const Vec3 sv = transformPoint(labels.voxelFromWorld(), startMm);
  const int64_t si0 = roundIndex(sv.x), sj0 = roundIndex(sv.y), sk0 = roundIndex(sv.z);
  if (si0 < 0 || sj0 < 0 || sk0 < 0 || si0 >= d.x || sj0 >= d.y || sk0 >= d.z)
    return makeError(ErrorCode::InvalidArgument, "aneurysm: the seed point lies outside the volume");
  int64_t lo[3], hi[3];
  const int64_t c[3] = {si0, sj0, sk0};
  for (int a = 0; a < 3; ++a) {
    const int64_t ext = int64_t(std::ceil(ctx.o.boxRadii * sacRadiusMm / sp[a])) + 2;
    lo[a] = std::max<int64_t>(0, c[a] - ext);
    hi[a] = std::min<int64_t>(d[a] - 1, c[a] + ext);
  }
  const Dims3 b{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
  auto boxIndex = [&](int64_t i, int64_t j, int64_t k) { return size_t((i - lo[0]) + b.x * ((j - lo[1]) + b.y * (k - lo[2]))); };
  const uint8_t* lab = labels.data<uint8_t>();
  // The parent tube: balls of each other segment's median radius.
  std::vector<uint8_t> tube(size_t(b.count()), 0);
  Vec3 boxMinMm = transformPoint(labels.worldFromVoxel(), Vec3(double(lo[0]), double(lo[1]), double(lo[2])));
  Vec3 boxMaxMm = transformPoint(labels.worldFromVoxel(), Vec3(double(hi[0]), double(hi[1]), double(hi[2])));
  const Vec3 bmin = glm::min(boxMinMm, boxMaxMm), bmax = glm::max(boxMinMm, boxMaxMm);
  for (size_t segId = 0; segId < ctx.tubePoints.size(); ++segId) {
    const double r = ctx.tubeRadius[segId];
    const auto& [tlo, thi] = ctx.tubeBounds[segId];
    if (glm::any(glm::lessThan(thi, bmin)) || glm::any(glm::greaterThan(tlo, bmax))) continue;
    for (const Vec3& p : ctx.tubePoints[segId]) {
      if (glm::any(glm::lessThan(p + Vec3(r), bmin)) || glm::any(glm::greaterThan(p - Vec3(r), bmax))) continue;
      const Vec3 pv = transformPoint(labels.voxelFromWorld(), p);
      int64_t plo[3], phi[3];
      for (int a = 0; a < 3; ++a) {
        plo[a] = std::max(lo[a], int64_t(std::floor(pv[a] - r / sp[a])));
        phi[a] = std::min(hi[a], int64_t(std::ceil(pv[a] + r / sp[a])));
      }
      const Mat4& w = labels.worldFromVoxel();
      const Vec3 ax(w[0]);
      const double r2 = r * r;
      for (int64_t k = plo[2]; k <= phi[2]; ++k)
        for (int64_t j = plo[1]; j <= phi[1]; ++j) {
          const Vec3 rowStart = transformPoint(w, Vec3(double(plo[0]), double(j), double(k))) - p;
          for (int64_t i = plo[0]; i <= phi[0]; ++i) {
            const Vec3 q = rowStart + double(i - plo[0]) * ax;
            if (glm::dot(q, q) <= r2) tube[boxIndex(i, j, k)] = 1;
          }
        }
    }
  }
  // Vessel voxels here are those inside the wall (labelled and at or above the half-maximum):
  // the selection reaches below the wall, and that thin shell outside the parent's balls would
  // connect the sac to every vessel around it.
  const FieldSampler fs(ctx.field);
  auto vessel = [&](int64_t x, int64_t y, int64_t z) {
    const int64_t idx = labels.index(x, y, z);
    return lab[idx] != 0 && fs.at(idx) >= 0.5;
  };
  int64_t si = si0, sj = sj0, sk = sk0;
  if (strictStart && (!vessel(si, sj, sk) || tube[boxIndex(si, sj, sk)]))
    return makeError(ErrorCode::InvalidArgument, "aneurysm: the seed point is not in a vessel outside the parent vessel's tube");
  if (!vessel(si, sj, sk) || tube[boxIndex(si, sj, sk)]) {
    // The centreline point of a sac crossed by its parent's path may lie in the parent's tube:
    // start from the nearest vessel voxel outside it within the sac's radius.
    double best = std::numeric_limits<double>::infinity();
    const Vec3 start = transformPoint(labels.worldFromVoxel(), Vec3(double(si0), double(sj0), double(sk0)));
    for (int64_t k = lo[2]; k <= hi[2]; ++k)
      for (int64_t j = lo[1]; j <= hi[1]; ++j)
        for (int64_t i = lo[0]; i <= hi[0]; ++i) {
          if (tube[boxIndex(i, j, k)] || !vessel(i, j, k)) continue;
          const double dd = glm::length(transformPoint(labels.worldFromVoxel(), Vec3(double(i), double(j), double(k))) - start);
          if (dd < best && dd <= sacRadiusMm) best = dd, si = i, sj = j, sk = k;
        }
    if (!std::isfinite(best))
      return makeError(ErrorCode::InvalidArgument, "aneurysm: no vessel voxel outside the parent vessel within " +
                                                       std::to_string(sacRadiusMm) + " mm of the start point (it lies in the parent vessel)");
  }
  // The sac: vessel voxels outside the tube, 6-connected to the start.
  std::vector<uint8_t> sac(size_t(b.count()), 0);
  std::vector<std::array<int64_t, 3>> voxels{{si, sj, sk}};
  sac[boxIndex(si, sj, sk)] = 1;
  bool touchesBox = false;
  const int64_t nb[6][3] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  for (size_t head = 0; head < voxels.size(); ++head) {
    const auto [i, j, k] = voxels[head];
    for (const auto& n : nb) {
      const int64_t x = i + n[0], y = j + n[1], z = k + n[2];
      if (x < lo[0] || y < lo[1] || z < lo[2] || x > hi[0] || y > hi[1] || z > hi[2]) {
        touchesBox = true;
        continue;
      }
      const size_t bi = boxIndex(x, y, z);
      if (sac[bi] || tube[bi] || !vessel(x, y, z)) continue;
      sac[bi] = 1;
      voxels.push_back({x, y, z});
    }
  }
  if (touchesBox)
    return makeError(ErrorCode::InvalidArgument, "aneurysm: the region outside the parent vessel reaches the search box "
                                                 "(a vessel, not a saccular aneurysm)");
  // Neck: faces between the sac and vessel voxels of the parent tube.
  std::vector<Vec3> neck;
  Vec3 sacCentroid(0.0);
  for (const auto& [i, j, k] : voxels) {
    const Vec3 p = transformPoint(labels.worldFromVoxel(), Vec3(double(i), double(j), double(k)));
    sacCentroid += p;
    for (const auto& n : nb) {
      const int64_t x = i + n[0], y = j + n[1], z = k + n[2];
      if (x < lo[0] || y < lo[1] || z < lo[2] || x > hi[0] || y > hi[1] || z > hi[2]) continue;
      if (tube[boxIndex(x, y, z)] && vessel(x, y, z))
        neck.push_back(transformPoint(labels.worldFromVoxel(), Vec3(double(i) + 0.5 * double(n[0]), double(j) + 0.5 * double(n[1]),
                                                                    double(k) + 0.5 * double(n[2]))));
    }
  }
  sacCentroid /= double(voxels.size());
  if (neck.size() < 3)
    return makeError(ErrorCode::InvalidArgument, "aneurysm: the region has no neck on a parent vessel");
  AneurysmMeasures m;
  m.segment = sacSegment;
  m.sacVoxels = int64_t(voxels.size());
  Vec3 centre(0.0);
  for (const Vec3& p : neck) centre += p;
  centre /= double(neck.size());
  double cov[3][3] = {};
  for (const Vec3& p : neck) {
    const Vec3 q = p - centre;
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) cov[r][s] += q[r] * q[s];
  }
  Vec3 normal = smallestEigenvector(cov);
  if (glm::dot(normal, sacCentroid - centre) < 0.0) normal = -normal;
  m.neckCentreMm = centre;
  m.neckNormal = normal;
  m.neckWidthMm = largestDistance(neck);
  // Dome: wall points along rays from the sac centroid (Fibonacci sphere directions).
  const double minSp = std::min({sp.x, sp.y, sp.z}), step = 0.2 * minSp;
  auto fieldAt = [&](const Vec3& mm) { return fs.atWorld(mm); };
  auto inTube = [&](const Vec3& mm) {
    const Vec3 v = transformPoint(labels.voxelFromWorld(), mm);
    const int64_t x = roundIndex(v.x), y = roundIndex(v.y), z = roundIndex(v.z);
    if (x < lo[0] || y < lo[1] || z < lo[2] || x > hi[0] || y > hi[1] || z > hi[2]) return false;
    return tube[boxIndex(x, y, z)] != 0;
  };
  std::vector<Vec3> dome;
  const double maxReach = 2.0 * ctx.o.boxRadii * sacRadiusMm;
  for (int r = 0; r < ctx.o.domeRays; ++r) {
    const double zc = 1.0 - 2.0 * (double(r) + 0.5) / double(ctx.o.domeRays);
    const double ring = std::sqrt(std::max(0.0, 1.0 - zc * zc)), phi = double(r) * kPi * (3.0 - std::sqrt(5.0));
    const Vec3 dir(ring * std::cos(phi), ring * std::sin(phi), zc);
    double prev = fieldAt(sacCentroid);
    if (prev < 0.5) continue;
    for (double s = step; s <= maxReach; s += step) {
      const Vec3 p = sacCentroid + s * dir;
      if (inTube(p)) break;  // through the neck into the parent: not the dome
      const double v = fieldAt(p);
      if (v < 0.5) {
        const double w = (prev - 0.5) / (prev - v);
        const Vec3 wall = sacCentroid + (s - step + w * step) * dir;
        if (glm::dot(wall - centre, normal) > 0.0) dome.push_back(wall);
        break;
      }
      prev = v;
    }
  }
  if (dome.empty()) return makeError(ErrorCode::InvalidArgument, "aneurysm: no dome wall found beyond the neck plane");
  std::vector<Vec3> projected;
  for (const Vec3& p : dome) {
    const double h = glm::dot(p - centre, normal);
    m.domeHeightMm = std::max(m.domeHeightMm, h);
    projected.push_back(p - h * normal);
  }
  m.domeWidthMm = largestDistance(projected);
  m.aspectRatio = m.neckWidthMm > 0.0 ? m.domeHeightMm / m.neckWidthMm : 0.0;
  const double voxelMm3 = std::abs(glm::determinant(Mat3(labels.worldFromVoxel())));
  int64_t above = 0;
  for (const auto& [i, j, k] : voxels) {
    const Vec3 p = transformPoint(labels.worldFromVoxel(), Vec3(double(i), double(j), double(k)));
    if (glm::dot(p - centre, normal) > 0.0 && fs.at(i, j, k) >= 0.5) ++above;
  }
  m.volumeMm3 = double(above) * voxelMm3;
  // A bump at a bifurcation or a knot of the nidus is not a saccular aneurysm: the dome must
  // rise a sac's diameter above its neck.
  if (m.domeHeightMm < 2.0 * ctx.o.minSacRadiusMm)
    return makeError(ErrorCode::InvalidArgument, "aneurysm: the dome rises only " + std::to_string(m.domeHeightMm) +
                                                     " mm above its neck (under " + std::to_string(2.0 * ctx.o.minSacRadiusMm) + " mm)");
  if (sacVoxelsOut)
    for (const auto& [i, j, k] : voxels) sacVoxelsOut->push_back(labels.index(i, j, k));
  return m;
}


bool isTerminal(const CentrelineGraph& g, const CentrelineSegment& s, int& branchNode) {
  const NodeKind a = g.nodes[size_t(s.fromNode)].kind, b = g.nodes[size_t(s.toNode)].kind;
  if (a == NodeKind::End && b == NodeKind::Branch) return branchNode = s.toNode, true;
  if (b == NodeKind::End && a == NodeKind::Branch) return branchNode = s.fromNode, true;
  return false;
}

// The parent tube of every segment not excluded: balls of its median radius (plus a quarter
// voxel, so that wall voxels just beyond the median do not read as sac) around its points,
// leaving out the points whose lumen is inflated (> 1.25 x the median: where the normal plane
// cuts the sac) and bridging them by the straight line between the clean points on either side.
SacContext makeContext(const CentrelineGraph& graph, const Volume& labels, const Volume& field, const AneurysmOptions& o,
                       const std::vector<uint8_t>& excluded) {
  SacContext ctx{graph, labels, field, o, {}, {}, {}};
  const Vec3 sp = labels.spacingMm();
  const double minSp = std::min({sp.x, sp.y, sp.z});
  for (const CentrelineSegment& s : graph.segments) ctx.segmentRadius.push_back(median(s.radiusMm));
  for (const CentrelineSegment& s : graph.segments) {
    std::vector<Vec3> pts;
    const double med = ctx.segmentRadius[size_t(s.id)];
    if (!excluded[size_t(s.id)]) {
      // A segment that ends in a tree end inside a sac: past the sac's widest part its cross-
      // sections shrink again, but they are the dome's, not a vessel's. When the stretch after
      // its last inflated point is shorter than twice the largest radius there, the tube stops
      // at that inflated run.
      int branchNode = -1;
      const bool terminal = isTerminal(graph, s, branchNode);
      const bool reversed = terminal && s.toNode == branchNode;
      std::vector<size_t> order(s.pointsMm.size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = reversed ? order.size() - 1 - i : i;
      size_t stop = order.size();
      if (terminal) {
        size_t last = order.size();
        for (size_t k = 0; k < order.size(); ++k)
          if (s.radiusMm[order[k]] > 1.25 * med) last = k;
        if (last < order.size()) {
          size_t first = last;
          double widest = 0.0;
          while (first > 0 && s.radiusMm[order[first - 1]] > 1.25 * med) --first;
          for (size_t k = first; k <= last; ++k) widest = std::max(widest, s.radiusMm[order[k]]);
          double tail = 0.0;
          for (size_t k = last + 1; k < order.size(); ++k) tail += glm::length(s.pointsMm[order[k]] - s.pointsMm[order[k - 1]]);
          if (tail < 2.0 * widest) stop = first;
        }
      }
      int lastClean = -1;
      for (size_t k = 0; k < stop; ++k) {
        const size_t i = order[k];
        if (s.radiusMm[i] > 1.25 * med) continue;
        if (lastClean >= 0 && (std::max(size_t(lastClean), i) - std::min(size_t(lastClean), i)) > 1) {
          const Vec3 a = s.pointsMm[size_t(lastClean)], b = s.pointsMm[i];
          const int steps = int(std::ceil(glm::length(b - a) / (0.5 * minSp)));
          for (int k = 1; k < steps; ++k) pts.push_back(a + (b - a) * (double(k) / steps));
        }
        pts.push_back(s.pointsMm[i]);
        lastClean = int(i);
      }
    }
    const double r = med + 0.25 * minSp;
    Vec3 tlo(std::numeric_limits<double>::infinity()), thi(-std::numeric_limits<double>::infinity());
    for (const Vec3& p : pts) tlo = glm::min(tlo, p - Vec3(r)), thi = glm::max(thi, p + Vec3(r));
    ctx.tubeBounds.push_back({tlo, thi});
    ctx.tubePoints.push_back(std::move(pts));
    ctx.tubeRadius.push_back(r);
  }
  return ctx;
}

bool inputsUsable(const Volume& labels, const Volume& field) {
  return labels.type() == VoxelType::UInt8 && labels.dims() == field.dims() && labels.voxelCount() > 0 &&
         field.bytes().size() == size_t(field.voxelCount()) * field.voxelSize();
}

}  // namespace

std::vector<AneurysmMeasures> findAneurysms(const CentrelineGraph& graph, const Volume& labels, const Volume& field,
                                            const AneurysmOptions& o) {
  std::vector<AneurysmMeasures> out;
  if (!inputsUsable(labels, field)) return out;
  struct Candidate {
    double radius;
    int segment;
    size_t index;
  };
  std::vector<Candidate> candidates;
  std::vector<uint8_t> excluded(graph.segments.size(), 0);
  std::vector<double> medians;
  for (const CentrelineSegment& s : graph.segments) medians.push_back(median(s.radiusMm));
  for (const CentrelineSegment& s : graph.segments) {
    if (s.pointsMm.size() < 2) continue;
    size_t deepest = 0;
    for (size_t i = 0; i < s.radiusMm.size(); ++i)
      if (s.radiusMm[i] > s.radiusMm[deepest]) deepest = i;
    const double maxR = s.radiusMm[deepest];
    if (maxR < o.minSacRadiusMm) continue;
    int branch = -1;
    if (isTerminal(graph, s, branch) && segmentLengthMm(s) <= o.maxLengthRadii * maxR) {
      // A short spur into a sac: its own median is the sac's; compare with the vessels it leaves.
      std::vector<double> parentRadii;
      for (const CentrelineSegment& other : graph.segments)
        if (other.id != s.id && (other.fromNode == branch || other.toNode == branch)) parentRadii.push_back(medians[size_t(other.id)]);
      const double parent = median(parentRadii);
      if (parent > 0.0 && maxR >= o.minRadiusRatio * parent) {
        excluded[size_t(s.id)] = 1;
        candidates.push_back({maxR, s.id, deepest});
        continue;
      }
    }
    // A sac beside a vessel whose path crosses it: the lumen inflates along the path.
    if (medians[size_t(s.id)] > 0.0 && maxR >= o.minRadiusRatio * medians[size_t(s.id)]) candidates.push_back({maxR, s.id, deepest});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.radius != b.radius ? a.radius > b.radius : a.segment != b.segment ? a.segment < b.segment : a.index < b.index;
  });
  const SacContext ctx = makeContext(graph, labels, field, o, excluded);
  // The candidates' sacs are measured on the threads (measureSac only reads the context), then
  // taken in candidate order, a candidate inside an earlier sac skipped: the same result as one
  // after the other, for the few skipped candidates measured in vain.
  struct Measured {
    Result<AneurysmMeasures> sac = makeError(ErrorCode::InvalidArgument, "not measured");
    std::vector<int64_t> voxels;
  };
  std::vector<Measured> measured(candidates.size());
  seg::parallelChunks(int64_t(candidates.size()), 1, seg::resolveThreads(o.threads), [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const Candidate& c = candidates[size_t(i)];
      const Vec3 p = graph.segments[size_t(c.segment)].pointsMm[c.index];
      measured[size_t(i)].sac = measureSac(ctx, excluded[size_t(c.segment)] ? c.segment : -1, p, c.radius, &measured[size_t(i)].voxels);
    }
  });
  std::vector<int64_t> taken;  // voxels of the sacs found so far, sorted
  for (size_t ci = 0; ci < candidates.size(); ++ci) {
    const Candidate& c = candidates[ci];
    const Vec3 p = graph.segments[size_t(c.segment)].pointsMm[c.index];
    const Vec3 v = transformPoint(labels.voxelFromWorld(), p);
    const int64_t idx = labels.index(std::clamp<int64_t>(roundIndex(v.x), 0, labels.dims().x - 1),
                                     std::clamp<int64_t>(roundIndex(v.y), 0, labels.dims().y - 1),
                                     std::clamp<int64_t>(roundIndex(v.z), 0, labels.dims().z - 1));
    if (std::binary_search(taken.begin(), taken.end(), idx)) continue;
    if (!measured[ci].sac.ok()) continue;
    out.push_back(*measured[ci].sac);
    taken.insert(taken.end(), measured[ci].voxels.begin(), measured[ci].voxels.end());
    std::sort(taken.begin(), taken.end());
  }
  return out;
}

Result<AneurysmMeasures> measureAneurysmAt(const CentrelineGraph& graph, const Volume& labels, const Volume& field,
                                           const Vec3& seedMm, const AneurysmOptions& o) {
  if (!inputsUsable(labels, field))
    return makeError(ErrorCode::InvalidArgument, "aneurysm: the labels (uint8) and the wall field must share one non-empty grid");
  if (!allFinite(seedMm)) return makeError(ErrorCode::InvalidArgument, "aneurysm: the seed point is not finite");
  int nearest = -1;
  double best = std::numeric_limits<double>::infinity();
  for (const CentrelineSegment& s : graph.segments)
    for (const Vec3& p : s.pointsMm)
      if (glm::length(p - seedMm) < best) best = glm::length(p - seedMm), nearest = s.id;
  std::vector<uint8_t> excluded(graph.segments.size(), 0);
  int branch = -1;
  int sacSegment = -1;
  double sacRadius = 0.0;
  if (nearest >= 0) {
    const CentrelineSegment& s = graph.segments[size_t(nearest)];
    for (double r : s.radiusMm) sacRadius = std::max(sacRadius, r);
    if (isTerminal(graph, s, branch) && segmentLengthMm(s) <= o.maxLengthRadii * sacRadius) {
      sacSegment = nearest;
      excluded[size_t(nearest)] = 1;
    }
  }
  // The seed is the start itself: only a seed inside the parent's tube is refused.
  const SacContext ctx = makeContext(graph, labels, field, o, excluded);
  return measureSac(ctx, sacSegment, seedMm, std::max(sacRadius, 1.0), nullptr, true);
}

}  // namespace af::analysis

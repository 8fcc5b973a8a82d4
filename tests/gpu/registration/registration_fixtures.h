// Phantom pairs for the registration tests: a 3DRA-like fixed volume and a CT-like or MR-like
// moving volume placed under a known rigid movingFromFixed (the ground truth). Generated once
// per (kind, size, truth) and cached: the tests share them.
#pragma once

#include <catch2/catch.hpp>

#include <map>
#include <tuple>

#include "core/math.h"
#include "sim/phantom.h"

namespace af::test {

// The transform of the tests: a rotation of angleDeg about a tilted axis and a
// translation of translationMm along another direction.
inline Mat4 knownRigid(double angleDeg, double translationMm) {
  const Vec3 axis = glm::normalize(Vec3(0.3, -0.5, 0.8));
  const Vec3 direction = glm::normalize(Vec3(0.6, 0.7, -0.4));
  return rigidFromRotationVector(axis * degToRad(angleDeg), direction * translationMm);
}

inline const sim::Phantom& cachedPhantom(sim::PhantomKind kind, int size, const Mat4& movingFromFixed,
                                         const Vec3& originOffsetMm = Vec3(0.0)) {
  using Key = std::tuple<int, int, std::array<double, 19>>;
  static std::map<Key, sim::Phantom> cache;
  std::array<double, 19> id{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) id[size_t(c * 4 + r)] = movingFromFixed[c][r];
  id[16] = originOffsetMm.x;
  id[17] = originOffsetMm.y;
  id[18] = originOffsetMm.z;
  const Key key{int(kind), size, id};
  auto it = cache.find(key);
  if (it == cache.end()) {
    sim::PhantomOptions o;
    o.kind = kind;
    o.size = size;
    o.movingFromFixed = movingFromFixed;
    o.originOffsetMm = originOffsetMm;
    auto ph = sim::generatePhantom(o);
    if (!ph.ok()) FAIL("generatePhantom: " << ph.error().message);
    it = cache.emplace(key, std::move(ph).value()).first;
  }
  return it->second;
}

}  // namespace af::test

// Benchmark of the vessel segmentation: automatic thresholds + hysteresis + mesh for the 256^3
// angio phantom and for ../shared/data/avm_angio.nii.gz, and the mesh step alone on avm_angio
// at a fixed iso-value (no mask), the workload tools/bench/vtk_flying_edges.py times in VTK.
//
//   bench_segmentation [--avm PATH] [--iso 150] [--repeats 7] [--threads 2] [--phantom-size 256]
//
// Prints one JSON object: per case the min and median milliseconds of every step over the
// repeats (after one warm-up run), and the mesh size.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_stat.h"

#include "io/volume_reader.h"
#include "segmentation/marching_cubes.h"
#include "segmentation/vessel_pipeline.h"
#include "sim/phantom.h"

using namespace af;
using Clock = std::chrono::steady_clock;

namespace {

using bench::Stat;

nlohmann::json benchPipeline(const Volume& volume, int repeats, int threads) {
  seg::VesselSegmentationOptions o;
  o.threads = threads;
  Stat th, hy, me, total;
  nlohmann::json last;
  for (int r = 0; r <= repeats; ++r) {
    auto result = seg::segmentVessels(volume, o);
    if (!result.ok()) return {{"error", result.error().message}};
    if (r == 0) continue;  // warm-up
    th.v.push_back(result->thresholdsMs);
    hy.v.push_back(result->hysteresisMs);
    me.v.push_back(result->meshMs);
    total.v.push_back(result->thresholdsMs + result->hysteresisMs + result->meshMs);
    last = {{"lower", result->lower}, {"upper", result->upper}, {"vessel_voxels", result->hysteresis.vesselVoxels},
            {"triangles", result->mesh.triangleCount()}, {"vertices", result->mesh.vertexCount()}};
  }
  last["thresholds"] = th.json();
  last["hysteresis"] = hy.json();
  last["mesh"] = me.json();
  last["total"] = total.json();
  last["threads"] = threads;
  return last;
}

nlohmann::json benchIso(const Volume& volume, double iso, int repeats, int threads) {
  seg::IsoSurfaceOptions o;
  o.threads = threads;
  Stat s;
  size_t tris = 0, verts = 0;
  for (int r = 0; r <= repeats; ++r) {
    const auto t = Clock::now();
    auto mesh = seg::extractIsoSurface(volume, iso, o);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    if (!mesh.ok()) return {{"error", mesh.error().message}};
    if (r > 0) s.v.push_back(ms);
    tris = mesh->triangleCount();
    verts = mesh->vertexCount();
  }
  nlohmann::json j = s.json();
  j["triangles"] = tris;
  j["vertices"] = verts;
  j["threads"] = threads;
  j["iso"] = iso;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::string avm = "../shared/data/avm_angio.nii.gz";
  double iso = 150.0;
  int repeats = 7, threads = 2, phantomSize = 256;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--avm") avm = argv[i + 1];
    else if (a == "--iso") iso = std::stod(argv[i + 1]);
    else if (a == "--repeats") repeats = std::stoi(argv[i + 1]);
    else if (a == "--threads") threads = std::stoi(argv[i + 1]);
    else if (a == "--phantom-size") phantomSize = std::stoi(argv[i + 1]);
  }
  nlohmann::json out;
  out["repeats"] = repeats;
  sim::PhantomOptions po;
  po.size = phantomSize;
  auto phantom = sim::generatePhantom(po);
  if (!phantom.ok()) {
    std::cerr << phantom.error().message << "\n";
    return 1;
  }
  out["phantom"] = benchPipeline(phantom->volume, repeats, threads);
  out["phantom"]["size"] = phantomSize;
  auto volume = io::readVolume(avm);
  if (volume.ok()) {
    out["avm_angio"] = benchPipeline(*volume, repeats, threads);
    out["avm_angio_iso"] = benchIso(*volume, iso, repeats, threads);
    out["avm_angio_iso_1thread"] = benchIso(*volume, iso, repeats, 1);
  } else {
    out["avm_angio"] = {{"error", volume.error().message}};
  }
  std::cout << out.dump() << std::endl;
  return 0;
}

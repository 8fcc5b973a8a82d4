#include "apps/trace/trace_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/output_file.h"

namespace af::trace {

Status writeJsonAtomic(const nlohmann::json& doc, const std::string& path) {
  return io::writeFileAtomically(path, doc.dump(2));
}

nlohmann::json summaryJson(const std::vector<FrameRecord>& frames) {
  std::map<std::string, std::vector<double>> cpu, gpu;
  std::vector<double> errors, psnr;
  for (const FrameRecord& f : frames) {
    cpu[f.category].push_back(f.cpuMs);
    gpu[f.category].push_back(f.gpuMs);
    if (f.errorMeanAbs >= 0.0) {
      errors.push_back(f.errorMeanAbs);
      psnr.push_back(f.errorPsnrDb);
    }
  }
  nlohmann::json j;
  j["frames"] = frames.size();
  for (const char* c : {"moving", "still", "fluoro_only"}) {
    const Percentiles pc = percentiles(cpu[c]), pg = percentiles(gpu[c]);
    j[c] = {{"p50_ms", pc.p50}, {"p95_ms", pc.p95}, {"p99_ms", pc.p99}, {"max_ms", pc.max}, {"frames", pc.count},
            {"fps_at_p50", pc.p50 > 0 ? 1000.0 / pc.p50 : 0.0},
            {"gpu_p50_ms", pg.p50}, {"gpu_p95_ms", pg.p95}};
  }
  if (!errors.empty()) {
    const Percentiles pe = percentiles(errors), pp = percentiles(psnr);
    j["moving_error_vs_full"] = {{"mean_abs_p50", pe.p50}, {"mean_abs_max", pe.max}, {"psnr_db_p50", pp.p50},
                                 {"frames_measured", pe.count}};
  }
  return j;
}

Status writeCsv(const std::vector<FrameRecord>& frames, const std::string& path) {
  std::ostringstream out;
  out << "index,phase,category,cpu_ms,gpu_ms,mesh_ms,slab_ms,blend_ms,copy_ms,slices,error_mean_abs,error_psnr_db,process_cpu_ms\n";
  for (const FrameRecord& f : frames)
    out << f.index << ',' << f.phase << ',' << f.category << ',' << f.cpuMs << ',' << f.gpuMs << ','
        << f.meshMs << ',' << f.slabMs << ',' << f.blendMs << ',' << f.copyMs << ',' << f.slices << ','
        << f.errorMeanAbs << ',' << f.errorPsnrDb << ',' << f.processCpuMs << '\n';
  return io::writeFileAtomically(path, out.str());
}

namespace {
const cv::Scalar kColours[] = {{200, 80, 30}, {40, 160, 40}, {30, 60, 220}, {160, 40, 160}, {0, 140, 200}};

Status savePlot(const cv::Mat& canvas, const std::string& path) {
  AF_ASSIGN(io::OutputFile out, io::OutputFile::begin(path, io::OutputFile::TempName::KeepExtension));
  bool ok = false;
  try {
    ok = cv::imwrite(out.tempPath(), canvas);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) return makeError(ErrorCode::IoError, "cannot write plot '" + path + "'");
  return out.commit();
}

void axes(cv::Mat& c, int left, int top, int w, int h, const std::string& xLabel, const std::string& yLabel, double xMax,
          double yMax) {
  cv::rectangle(c, {left, top}, {left + w, top + h}, {0, 0, 0}, 1);
  cv::putText(c, xLabel, {left + w / 2 - 60, top + h + 40}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1);
  cv::putText(c, yLabel, {10, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1);
  for (int t = 0; t <= 4; ++t) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.3g", yMax * t / 4.0);
    const int y = top + h - h * t / 4;
    cv::line(c, {left - 4, y}, {left, y}, {0, 0, 0});
    cv::putText(c, buf, {5, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1);
    std::snprintf(buf, sizeof(buf), "%.3g", xMax * t / 4.0);
    const int x = left + w * t / 4;
    cv::putText(c, buf, {x - 10, top + h + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1);
  }
}
}  // namespace

Status plotFrameTimes(const std::vector<FrameRecord>& frames, const std::string& path) {
  const int left = 70, top = 40, w = 900, h = 360;
  cv::Mat c(h + 100, w + 110, CV_8UC3, cv::Scalar(255, 255, 255));
  double yMax = 1.0;
  for (const FrameRecord& f : frames) yMax = std::max(yMax, f.cpuMs);
  yMax *= 1.1;
  axes(c, left, top, w, h, "frame index", "frame time (ms, CPU wall)", double(frames.size()), yMax);
  std::map<std::string, int> phaseColour;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto it = phaseColour.emplace(frames[i].phase, int(phaseColour.size())).first;
    const cv::Scalar col = kColours[it->second % 5];
    const int x = left + int(double(w) * double(i) / std::max<size_t>(1, frames.size()));
    const int y = top + h - int(double(h) * frames[i].cpuMs / yMax);
    cv::circle(c, {x, y}, 2, col, cv::FILLED);
  }
  int row = 0;
  for (const auto& [phase, colour] : phaseColour) {
    cv::circle(c, {left + w - 160, top + 15 + 18 * row}, 4, kColours[colour % 5], cv::FILLED);
    cv::putText(c, phase, {left + w - 150, top + 20 + 18 * row}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
    ++row;
  }
  return savePlot(c, path);
}

Status plotTimeAgainstError(const std::vector<QualityPoint>& points, const std::string& path) {
  const int left = 70, top = 40, w = 600, h = 360;
  cv::Mat c(h + 100, w + 110, CV_8UC3, cv::Scalar(255, 255, 255));
  double xMax = 1e-6, yMax = 1.0;
  for (const QualityPoint& p : points) {
    xMax = std::max(xMax, p.meanAbsError);
    yMax = std::max(yMax, p.ms);
  }
  xMax *= 1.2;
  yMax *= 1.2;
  axes(c, left, top, w, h, "mean |error| vs full frame", "frame time (ms)", xMax, yMax);
  for (size_t i = 0; i < points.size(); ++i) {
    const int x = left + int(double(w) * points[i].meanAbsError / xMax);
    const int y = top + h - int(double(h) * points[i].ms / yMax);
    cv::circle(c, {x, y}, 5, kColours[i % 5], cv::FILLED);
    cv::putText(c, points[i].label, {x + 8, y - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
  }
  return savePlot(c, path);
}

}  // namespace af::trace

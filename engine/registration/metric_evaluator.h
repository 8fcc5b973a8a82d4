// One interface for the two ways of computing a level's joint histogram under a transform:
// the compute-shader path (gpu_metric.h) and the double-precision CPU reference
// (cpu_metric.h). The optimizer only sees this, so it runs unchanged on either.
#pragma once

#include <memory>
#include <string>

#include "core/math.h"
#include "registration/joint_histogram.h"
#include "registration/sample_lattice.h"

namespace af::registration {

class MetricEvaluator {
 public:
  virtual ~MetricEvaluator() = default;
  virtual Result<JointHistogram> histogram(const Mat4& movingFromFixed) = 0;
  virtual const MetricLevel& level() const = 0;
  virtual std::string backendName() const = 0;

  // histogram() then metricFromHistogram() with the level's overlap threshold.
  Result<MetricValue> evaluate(const Mat4& movingFromFixed, MetricKind kind) {
    AF_ASSIGN(const JointHistogram h, histogram(movingFromFixed));
    return metricFromHistogram(h, kind, level().spec.minOverlapFraction);
  }
};

}  // namespace af::registration

#include "motion/motion_solver.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace af::motion {

namespace {

constexpr int kReweightings = 4;
constexpr double kHuber = 2.0;        // in robust sigmas
constexpr double kTikhonov = 1e-6;    // of the largest diagonal entry of the dp block
constexpr int kMinPixels = 64;

using Matrix = std::vector<std::vector<double>>;

// Gauss-Jordan inverse with partial pivoting; false when singular.
bool invert(Matrix a, Matrix& inverse) {
  const size_t n = a.size();
  inverse.assign(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i) inverse[i][i] = 1.0;
  for (size_t c = 0; c < n; ++c) {
    size_t pivot = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    if (!(std::abs(a[pivot][c]) > 1e-300)) return false;
    std::swap(a[c], a[pivot]);
    std::swap(inverse[c], inverse[pivot]);
    const double d = a[c][c];
    for (size_t k = 0; k < n; ++k) a[c][k] /= d, inverse[c][k] /= d;
    for (size_t r = 0; r < n; ++r)
      if (r != c && a[r][c] != 0.0) {
        const double f = a[r][c];
        for (size_t k = 0; k < n; ++k) a[r][k] -= f * a[c][k], inverse[r][k] -= f * inverse[c][k];
      }
  }
  return true;
}

struct Row {
  int view;
  double target, model;
  double jacobian[6];  // d prediction / d dp (world), before beta
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

double huberLoss(double r, double limit) {
  const double a = std::abs(r);
  return a <= limit ? 0.5 * r * r : limit * (a - 0.5 * limit);
}

}  // namespace

double alignmentCost(const std::vector<const AnalysedView*>& views, const std::vector<Gradients>& models,
                     double residualScale) {
  const double limit = kHuber * residualScale;
  double total = 0.0;
  for (size_t v = 0; v < views.size(); ++v) {
    const AnalysedView& view = *views[v];
    const Gradients& model = models[v];
    double beta = 0.0;
    for (int pass = 0; pass < 3; ++pass) {
      double sfm = 0.0, smm = 0.0;
      for (int y = 2; y + 2 < view.frame.height; ++y)
        for (int x = 2; x + 2 < view.frame.width; ++x) {
          const size_t i = size_t(y) * view.frame.width + x;
          if (!view.mask[i]) continue;
          for (int c = 0; c < 2; ++c) {
            const double f = c ? view.frame.dy[i] : view.frame.dx[i], m = c ? model.dy[i] : model.dx[i];
            const double r = std::abs(f - beta * m);
            const double w = pass == 0 || r <= limit || limit <= 0.0 ? 1.0 : limit / r;
            sfm += w * f * m, smm += w * m * m;
          }
        }
      beta = smm > 0.0 ? sfm / smm : 0.0;
    }
    for (int y = 2; y + 2 < view.frame.height; ++y)
      for (int x = 2; x + 2 < view.frame.width; ++x) {
        const size_t i = size_t(y) * view.frame.width + x;
        if (!view.mask[i]) continue;
        total += huberLoss(view.frame.dx[i] - beta * model.dx[i], limit) + huberLoss(view.frame.dy[i] - beta * model.dy[i], limit);
      }
  }
  return total;
}

Result<MotionStep> solveMotionStep(const std::vector<StackedView>& views, const MotionParameters& prior) {
  const int nv = int(views.size());
  const int n = nv + 6;
  std::vector<Row> rows;
  std::vector<double> beta0(size_t(nv), 0.0);
  for (int v = 0; v < nv; ++v) {
    const LinearizedView& lin = *views[size_t(v)].linearized;
    const AnalysedView& view = *lin.view;
    const ParameterMap& a = views[size_t(v)].viewFromWorld;
    double sfm = 0.0, smm = 0.0;
    const size_t first = rows.size();
    for (int y = 2; y + 2 < view.frame.height; ++y)
      for (int x = 2; x + 2 < view.frame.width; ++x) {
        const size_t i = size_t(y) * view.frame.width + x;
        if (!view.mask[i]) continue;
        for (int c = 0; c < 2; ++c) {
          Row r{v, c ? view.frame.dy[i] : view.frame.dx[i], c ? lin.model.dy[i] : lin.model.dx[i], {}};
          for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 6; ++k)
              r.jacobian[j] += (c ? lin.columns[size_t(k)].dy[i] : lin.columns[size_t(k)].dx[i]) * a[size_t(k)][size_t(j)];
          sfm += r.target * r.model, smm += r.model * r.model;
          rows.push_back(r);
        }
      }
    if (int(rows.size() - first) < 2 * kMinPixels)
      return makeError(ErrorCode::NumericalFailure,
                       "view " + std::to_string(v + 1) + ": too few pixels of the frame inside its display window");
    beta0[size_t(v)] = smm > 0.0 ? sfm / smm : 0.0;
    if (!(beta0[size_t(v)] > 0.0))
      return makeError(ErrorCode::NumericalFailure,
                       "view " + std::to_string(v + 1) + ": the frame does not resemble the DRR of the volume "
                       "(their gradients are not positively related)");
  }

  std::vector<double> weight(rows.size(), 1.0), residual(rows.size(), 0.0), x(size_t(n), 0.0);
  MotionStep step;
  Matrix normalInverse;
  for (int pass = 0; pass < kReweightings; ++pass) {
    Matrix normal(size_t(n), std::vector<double>(size_t(n), 0.0));
    std::vector<double> rhs(size_t(n), 0.0);
    for (size_t r = 0; r < rows.size(); ++r) {
      double design[12] = {};
      design[rows[r].view] = rows[r].model;
      for (int j = 0; j < 6; ++j) design[nv + j] = beta0[size_t(rows[r].view)] * rows[r].jacobian[j];
      const double w = weight[r];
      for (int p = 0; p < n; ++p) {
        if (design[p] == 0.0) continue;
        rhs[size_t(p)] += w * design[p] * rows[r].target;
        for (int q = 0; q < n; ++q) normal[size_t(p)][size_t(q)] += w * design[p] * design[q];
      }
    }
    double largest = 0.0;
    for (int j = 0; j < 6; ++j) largest = std::max(largest, normal[size_t(nv + j)][size_t(nv + j)]);
    for (int j = 0; j < 6; ++j) {
      normal[size_t(nv + j)][size_t(nv + j)] += kTikhonov * largest;
      rhs[size_t(nv + j)] -= kTikhonov * largest * prior[size_t(j)];
    }
    if (!invert(normal, normalInverse))
      return makeError(ErrorCode::NumericalFailure, "the frames hold no gradient the motion could explain");
    for (int p = 0; p < n; ++p) {
      x[size_t(p)] = 0.0;
      for (int q = 0; q < n; ++q) x[size_t(p)] += normalInverse[size_t(p)][size_t(q)] * rhs[size_t(q)];
    }
    std::vector<double> magnitude(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) {
      double prediction = x[size_t(rows[r].view)] * rows[r].model;
      for (int j = 0; j < 6; ++j) prediction += beta0[size_t(rows[r].view)] * rows[r].jacobian[j] * x[size_t(nv + j)];
      residual[r] = rows[r].target - prediction;
      magnitude[r] = std::abs(residual[r]);
    }
    step.residualScale = 1.4826 * median(magnitude);
    const double limit = kHuber * step.residualScale;
    for (size_t r = 0; r < rows.size(); ++r)
      weight[r] = magnitude[r] <= limit || limit <= 0.0 ? 1.0 : limit / magnitude[r];
  }
  step.contrast.assign(x.begin(), x.begin() + nv);
  for (int j = 0; j < 6; ++j) {
    step.update[size_t(j)] = x[size_t(nv + j)];
    step.standardError[size_t(j)] = step.residualScale * std::sqrt(std::max(0.0, normalInverse[size_t(nv + j)][size_t(nv + j)]));
  }
  step.pixels = int(rows.size() / 2);
  return step;
}

}  // namespace af::motion

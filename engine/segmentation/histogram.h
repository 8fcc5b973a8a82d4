// Histogram of a volume's physical values (after rescale), the input of the automatic
// thresholds. Integer volumes are counted per stored value in one pass and then grouped into
// at most `maxBins` bins of whole stored steps, so no bin is aliased; float volumes take a
// min/max pass and a binning pass. Non-finite voxels are ignored.
#pragma once

#include <cstdint>
#include <vector>

#include "core/volume.h"

namespace af::seg {

struct Histogram {
  double minValue = 0.0;  // lower edge of bin 0 (physical units)
  double binWidth = 1.0;
  std::vector<uint64_t> counts;
  uint64_t total = 0;     // finite voxels counted

  int bins() const { return int(counts.size()); }
  double binCenter(int b) const { return minValue + (double(b) + 0.5) * binWidth; }
  double maxValue() const { return minValue + double(counts.size()) * binWidth; }
};

// Errors: empty volume, no finite voxel, maxBins < 16.
Result<Histogram> physicalHistogram(const Volume& volume, int maxBins = 1024, int threads = 0);

// Noise standard deviation (physical units) from neighbouring-voxel differences: the median of
// |v(i+1) - v(i)| along x over a fixed sample of pairs, divided by 0.6745 * sqrt(2). Structure
// edges are a minority of pairs, so the median sees only noise; unlike a histogram peak width it
// is not fooled by a background clipped at the type's floor. 0 for noise-free data.
double estimateNoiseSigma(const Volume& volume);

}  // namespace af::seg

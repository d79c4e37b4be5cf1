#include "compare/statistics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace qflow::compare {

BlockEstimate block_average(const std::vector<double>& samples, std::size_t blocks) {
  if (blocks < 2 || samples.size() < blocks) {
    throw std::invalid_argument("block average: " + std::to_string(samples.size()) +
                                " samples cannot fill " + std::to_string(blocks) + " blocks");
  }
  const std::size_t length = samples.size() / blocks;
  const std::size_t first = samples.size() - length * blocks;  // drop the oldest remainder
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < length; ++i) sum += samples[first + b * length + i];
    means[b] = sum / static_cast<double>(length);
  }
  double mean = 0.0;
  for (double m : means) mean += m;
  mean /= static_cast<double>(blocks);
  double squares = 0.0;
  for (double m : means) squares += (m - mean) * (m - mean);
  const double variance_of_block_means = squares / static_cast<double>(blocks - 1);
  return {mean, std::sqrt(variance_of_block_means / static_cast<double>(blocks)), length * blocks,
          blocks};
}

}  // namespace qflow::compare

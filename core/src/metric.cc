#include "vantage/metric.h"

#include <cmath>

namespace vantage {

double Entropy(double probability) {
  if (probability <= 0.0 || probability >= 1.0) return 0.0;
  return -probability * std::log(probability) - (1.0 - probability) * std::log1p(-probability);
}

}  // namespace vantage

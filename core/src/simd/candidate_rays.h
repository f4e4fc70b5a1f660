// The rays of a view that may meet a box: the walks skip the others, which trace nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/sensor.h"
#include "vantage/visibility.h"

namespace vantage::internal {

// The rays of `band` of `sensor` at `pose` whose pixels may see the box `bounds`, numbered from
// the band's first: those of the bounding rectangle of its corners' projections, a pixel wider on
// each side. A ray outside it cannot meet the box (in front of the camera, the box projects to the
// convex hull of its corners), so it traces nothing. With a corner not in front of the camera,
// every ray of the band.
void CandidateRays(const Sensor& sensor, const Pose& pose, const Box& bounds, RowBand band,
                   std::vector<std::uint32_t>* rays);

}  // namespace vantage::internal

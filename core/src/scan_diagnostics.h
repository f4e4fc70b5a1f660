// What looks like a caller's mistake in a scan, judged against the session's sensor and
// workspace: points in another unit, another frame, a transposed quaternion, misses not sent.
// Warnings never refuse a scan.
#pragma once

#include "vantage/partial_model.h"
#include "vantage/sensor.h"
#include "vantage/session.h"

namespace vantage::internal {

// Appends to stats->warnings what `scan` (already integrated, with `stats` its figures) looks
// like it got wrong.
void AddScanWarnings(const PreparedScan& scan, const SensorConfig& sensor, const Box& workspace,
                     bool first_scan, IntegrationStats* stats);

}  // namespace vantage::internal

// vantage-bench --durability: what the state directory costs. IntegrateScan's latency under each
// fsync policy and journal codec (640x480 scans at 1 cm), the bytes journaled per scan, a
// compaction's time, and a start that restores 64 sessions of 20 scans each.
#pragma once

namespace vantage::bench {

// 0 when every restored model equals the one before the restart.
int RunDurability(bool quick);

}  // namespace vantage::bench

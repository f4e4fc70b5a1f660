// vantage-bench --ray-stride: what planning on a thinned ray set (PlanRequest::ray_stride) costs
// in ranking and saves in time. The bunny reconstructed along the full sensor's best views; at
// each step the 64 view-sphere candidates are ranked with every ray and with strides 2, 4 (the
// automatic one for 640x480) and 8: the plan's time, whether the best view is the full ranking's,
// how many of the full top 5 the thinned top 5 holds, and the full score of the thinned best view
// against the full best (the share of the best gain kept).
#pragma once

namespace vantage::bench {

// 0 when every plan ran.
int RunRayStride(bool quick);

}  // namespace vantage::bench

// The registry table of metrics: one line per metric, VANTAGE_METRIC(Name) for a function
// `MetricInfo Name##Metric()` defined in metrics/<name>.cc.
VANTAGE_METRIC(AverageEntropy)
VANTAGE_METRIC(Fig)
VANTAGE_METRIC(OcclusionAware)
VANTAGE_METRIC(ProximityCount)
VANTAGE_METRIC(RearSideEntropy)
VANTAGE_METRIC(Rsv)
VANTAGE_METRIC(Sig)
VANTAGE_METRIC(UnobservedVoxel)
VANTAGE_METRIC(VoxelAmountTradeoff)
VANTAGE_METRIC(Vuv)

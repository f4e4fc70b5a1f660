// The registry table of synthesis methods: one line per method, VANTAGE_SYNTHESIS(Name) for a
// function `SynthesisInfo Name##Synthesis()` defined in synthesis/<name>.cc.
VANTAGE_SYNTHESIS(FrontierNormals)
VANTAGE_SYNTHESIS(Random)
VANTAGE_SYNTHESIS(ViewSphere)

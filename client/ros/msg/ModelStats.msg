# The model after a cloud was integrated: header.stamp is the cloud's stamp.
Header header
uint64 occupied
uint64 free
uint64 unknown
uint64 visible_unknown
uint64 frontier_unknown
uint64 scans
uint64 points       # of this cloud, integrated as hits
uint64 misses       # of this cloud, NaN points sent as rays without a return
uint64 clouds_dropped  # so far, for want of a transform or a readable layout

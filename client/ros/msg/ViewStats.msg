# Distinct voxels a view sees, by class, and its rays.
uint64 occupied
uint64 free
uint64 unknown
uint64 rays
uint64 rays_hit_occupied

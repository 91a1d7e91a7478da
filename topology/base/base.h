// The base room's public face: errors, all-or-nothing output files, per-voxel arrays, hashing,
// progress and cancellation, and the vector type the rooms share.
#pragma once

#include "topology/base/atomic_file.h"
#include "topology/base/error.h"
#include "topology/base/hash.h"
#include "topology/base/large_vector.h"
#include "topology/base/memory.h"
#include "topology/base/progress.h"
#include "topology/base/vec3.h"

// The input room's public face: the Volume type, raw files, the generators, and reading any
// supported file by its extension, and the structure check of OpenVDB files.
#pragma once

#include "topology/input/generate.h"
#include "topology/input/raw_io.h"
#include "topology/input/vdb_header.h"
#include "topology/input/volume.h"
#include "topology/input/volume_file.h"

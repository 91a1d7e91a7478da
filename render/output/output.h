// The output room's public face: image files and the VDB export for Blender.
#pragma once

#include "render/output/image_file.h"
#include "render/output/vdb_export.h"

// The scene room's public face: the scene description and its files, transfer functions and their
// edits, the segment -> group map, the camera, and prepareScene (volume -> tree -> segments).
#pragma once

#include "render/scene/camera.h"
#include "render/scene/scene_data.h"
#include "render/scene/scene_defaults.h"
#include "render/scene/scene_description.h"
#include "render/scene/scene_edit.h"
#include "render/scene/scene_segments.h"
#include "render/scene/transfer_function.h"

// What work may allocate: the memory the machine has available (MemAvailable), or less if
// $TOPOVOL_MEMORY_LIMIT (bytes) says so, so that oversized input is refused before allocating.
#pragma once

#include <cstdint>
#include <string>

namespace topovol {

// Bytes work may allocate; INT64_MAX when it cannot be told (no /proc/meminfo).
int64_t memoryAvailable();

// Throws InputError ("WHAT: needs about X GiB for HOW, and Y GiB are available", MiB below a GiB) when `bytes`
// exceed memoryAvailable().
void checkMemory(double bytes, const std::string& what, const std::string& how);

}  // namespace topovol

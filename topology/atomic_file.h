// Writing output files so that a failure never leaves a partial file nor destroys an old one.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace topovol {

// Calls write(stream) on a temporary file in the folder of `path`, then renames it to `path`.
// If write throws or the stream fails, the temporary file is removed and InputError is thrown
// (naming `path`); an existing file at `path` is left untouched.
// Throws InputError unless `path` could be written: its folder exists and it is not a folder.
// Commands call it before long work so a typo fails at once.
void checkOutputPath(const std::string& path);

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace topovol

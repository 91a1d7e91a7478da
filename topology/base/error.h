// The error every layer throws for bad user input: its message names the input (a file, a key, an
// argument) and what is wrong with it; the command line turns it into exit status 2.
#pragma once

#include <stdexcept>

namespace topovol {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace topovol

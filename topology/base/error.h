// The error every layer throws for bad user input: its message names the input (a file, a key, an
// argument) and what is wrong with it; the command line turns it into exit status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace topovol {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A number in a message: six significant digits, never hundreds of them.
std::string shortNumber(double x);

}  // namespace topovol

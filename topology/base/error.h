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

// A value in a message: up to 200 characters as it is, a longer one cut in the middle.
std::string shortText(const std::string& text);

// A message with every word (run of non-blanks) longer than 200 characters cut as shortText does
// (a 50 MB path or value is not echoed whole), on one printable line: line breaks become spaces,
// control characters and bytes that are not UTF-8 (a corrupt file's, quoted) \xHH.
std::string shortMessage(const std::string& message);

}  // namespace topovol

// A read-only stream over pieces of a file and bytes of our own, one after another, ending after
// the last piece: OpenVDB's stream reader is handed the file's header and the chosen grid only,
// each at the place checkVdbFile checked, and any read past them fails.
#pragma once

#include <cstdint>
#include <fstream>
#include <streambuf>
#include <string>
#include <vector>

namespace topovol {

struct FilePiece {
  int64_t begin = 0, end = 0;  // a byte range of the file
  std::string bytes;           // or, when not empty, these bytes
};

class FilePiecesBuffer : public std::streambuf {
 public:
  FilePiecesBuffer(const std::string& path, std::vector<FilePiece> pieces);

 protected:
  int_type underflow() override;

 private:
  std::ifstream file_;
  std::vector<FilePiece> pieces_;
  std::size_t piece_ = 0;
  int64_t at_ = 0;  // the next byte's offset in the current piece
  std::vector<char> buffer_;
};

}  // namespace topovol

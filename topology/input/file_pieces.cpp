// Reading a file's pieces in turn through one buffer.
#include "topology/input/file_pieces.h"

#include <algorithm>
#include <cstring>

namespace topovol {

FilePiecesBuffer::FilePiecesBuffer(const std::string& path, std::vector<FilePiece> pieces)
    : file_(path, std::ios::binary), pieces_(std::move(pieces)), buffer_(std::size_t(1) << 16) {}

FilePiecesBuffer::int_type FilePiecesBuffer::underflow() {
  for (; piece_ < pieces_.size(); ++piece_, at_ = 0) {
    const FilePiece& p = pieces_[piece_];
    const int64_t length = p.bytes.empty() ? p.end - p.begin : int64_t(p.bytes.size());
    if (at_ >= length) continue;
    const int64_t n = std::min<int64_t>(length - at_, int64_t(buffer_.size()));
    if (!p.bytes.empty()) {
      std::memcpy(buffer_.data(), p.bytes.data() + at_, std::size_t(n));
    } else {
      file_.seekg(p.begin + at_);
      file_.read(buffer_.data(), n);
      if (file_.gcount() != n) return traits_type::eof();
    }
    at_ += n;
    setg(buffer_.data(), buffer_.data(), buffer_.data() + n);
    return traits_type::to_int_type(buffer_[0]);
  }
  return traits_type::eof();
}

}  // namespace topovol

// The undo and redo stacks.
#include "ui/edit_history.h"

#include <algorithm>

namespace topovol {

void EditHistory::reset(Classification state) {
  done_ = {std::move(state)};
  undone_.clear();
}

void EditHistory::record(Classification state, bool sameGesture) {
  if (sameGesture && done_.size() > 1)
    done_.back() = std::move(state);
  else
    done_.push_back(std::move(state));
  undone_.clear();
  trim();
}

bool EditHistory::undo() {
  if (done_.size() < 2) return false;
  undone_.push_back(std::move(done_.back()));
  done_.pop_back();
  return true;
}

bool EditHistory::redo() {
  if (undone_.empty()) return false;
  done_.push_back(std::move(undone_.back()));
  undone_.pop_back();
  return true;
}

void EditHistory::trim() {
  auto segmentations = [&] {
    std::vector<const Segmentation*> seen;
    for (const Classification& c : done_)
      if (std::find(seen.begin(), seen.end(), c.on.get()) == seen.end()) seen.push_back(c.on.get());
    return seen.size();
  };
  while (done_.size() > 1 && (done_.size() > kMaxEntries || segmentations() > kMaxSegmentations))
    done_.erase(done_.begin());
}

}  // namespace topovol

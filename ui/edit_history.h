// Undo and redo of the classification and transfer-function edits (Ctrl-Z, Ctrl-Shift-Z, the
// script's undo and redo): each entry the whole Classification after an edit, on the segmentation
// it was made on, so that undoing across a change of threshold carries it to today's segments.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "ui/classification.h"

namespace topovol {

class EditHistory {
 public:
  // At most this many entries, and entries on at most kMaxSegmentations distinct segmentations
  // (each holds 4 bytes a voxel): the oldest go first.
  static constexpr size_t kMaxEntries = 256, kMaxSegmentations = 4;

  // Forgets everything and starts from `state` (a newly opened scene).
  void reset(Classification state);
  // The state after an edit; with `sameGesture` (a drag still going on) it replaces the last edit.
  // Drops what could be redone.
  void record(Classification state, bool sameGesture);
  const Classification& current() const { return done_.back(); }
  // Steps back (forth); false if there is nothing to undo (redo).
  bool undo();
  bool redo();
  size_t undoable() const { return done_.size() - 1; }
  size_t redoable() const { return undone_.size(); }

 private:
  void trim();
  std::vector<Classification> done_{Classification{}};  // back(): the current state
  std::vector<Classification> undone_;                  // back(): the next redo
};

}  // namespace topovol

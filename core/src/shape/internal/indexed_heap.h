// The priority queue of fast marching: a 4-ary min-heap of (distance, vertex) with
// decrease-key, so a vertex is in the heap at most once (a lazy heap with duplicates
// pops about twice as many entries). Storage belongs to the caller (the Workspace of
// GeodesicDistance); `position` must be -1 for every vertex not in the heap, which
// holds again once the heap has been emptied.
#ifndef CMAPS_SHAPE_INTERNAL_INDEXED_HEAP_H_
#define CMAPS_SHAPE_INTERNAL_INDEXED_HEAP_H_

#include <utility>
#include <vector>

namespace cmaps::internal {

class IndexedHeap {
 public:
  IndexedHeap(std::vector<std::pair<double, int>>& entries, std::vector<int>& position)
      : entries_(entries), position_(position) {}

  bool empty() const { return entries_.empty(); }

  // Inserts `vertex` with `key`, or lowers its key (the caller only ever lowers).
  void Push(int vertex, double key) {
    int i = position_[vertex];
    if (i < 0) {
      i = static_cast<int>(entries_.size());
      entries_.emplace_back(key, vertex);
    } else {
      entries_[i].first = key;
    }
    SiftUp(i, key, vertex);
  }

  // Removes and returns the entry of smallest key.
  std::pair<double, int> Pop() {
    const std::pair<double, int> top = entries_.front();
    position_[top.second] = -1;
    const std::pair<double, int> last = entries_.back();
    entries_.pop_back();
    if (!entries_.empty()) SiftDown(0, last);
    return top;
  }

 private:
  static constexpr int kArity = 4;

  void SiftUp(int i, double key, int vertex) {
    while (i > 0) {
      const int parent = (i - 1) / kArity;
      if (!(key < entries_[parent].first)) break;
      entries_[i] = entries_[parent];
      position_[entries_[i].second] = i;
      i = parent;
    }
    entries_[i] = {key, vertex};
    position_[vertex] = i;
  }

  void SiftDown(int i, const std::pair<double, int>& item) {
    const int n = static_cast<int>(entries_.size());
    while (true) {
      const int first = kArity * i + 1;
      if (first >= n) break;
      int best = first;
      const int end = first + kArity < n ? first + kArity : n;
      for (int c = first + 1; c < end; ++c) {
        if (entries_[c].first < entries_[best].first) best = c;
      }
      if (!(entries_[best].first < item.first)) break;
      entries_[i] = entries_[best];
      position_[entries_[i].second] = i;
      i = best;
    }
    entries_[i] = item;
    position_[item.second] = i;
  }

  std::vector<std::pair<double, int>>& entries_;
  std::vector<int>& position_;
};

}  // namespace cmaps::internal

#endif  // CMAPS_SHAPE_INTERNAL_INDEXED_HEAP_H_

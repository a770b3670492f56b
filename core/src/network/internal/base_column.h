// Distances of G to one target shape S_j for the greedy augmentation of M_seed
// (Sec. 5.3), stored at base points only.
//
// Every edge of G leaves a base point or enters one, and the out-edges of a non-base
// vertex v all end at base points (its Y maps). So, outside S_j,
//   d_j(v) = min over out-edges (v -> u) of w + d_j(u),
// and v's image is that of the minimising u. A column keeps d_j and the image at the
// |B| M base points (instead of every vertex of G: n M), and derives a non-base vertex's
// value from its out-edges when asked. The image rule at a tie of w + d_j(u) is the
// smallest d_j(u), then the smallest vertex id of u: the order in which a reverse
// Dijkstra over all of G settles the u, so a full Solve gives the images of
// TargetColumn::Solve exactly.
//
// Solve and AddEdges run the reverse multi-source Dijkstra of TargetColumn step for step
// (same heap, same relaxations, same strict comparisons); non-base vertices enter the
// heap as before, but their values live in a per-thread ColumnScratch for the length of
// one call. Base points therefore get the values TargetColumn would give them, as long
// as the non-base values they start from agree. They always agree in distance; in image
// they can differ only at an exact float tie of two out-edges, where TargetColumn keeps
// whichever edge relaxed v first over the whole history of updates and this column
// applies the rule above (see DECISIONS.md).
#ifndef CMAPS_NETWORK_INTERNAL_BASE_COLUMN_H_
#define CMAPS_NETWORK_INTERNAL_BASE_COLUMN_H_

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "cmaps/network/query_index.h"
#include "network/internal/greedy_graph.h"

namespace cmaps::network_internal {

struct ColumnValue {
  float distance;
  int image;  // sample of S_j or kUnmapped
};

// Working memory of one Solve or AddEdges call (one per thread): O(n M) entries, reset
// in O(1) by an epoch stamp.
struct ColumnScratch {
  explicit ColumnScratch(const VertexLayout& layout);
  void NextEpoch();
  size_t MemoryBytes() const;

  uint32_t epoch = 0;
  // Per vertex (used for non-base vertices), side by side for one cache line per
  // vertex: the value before the update (computed when first read), the value set
  // during the update, a relaxation that tied with the value, the number of out-edges
  // that the update added. A field counts when its stamp equals `epoch`.
  struct Vertex {
    uint32_t before_at = 0, during_at = 0, tie_at = 0, pending_at = 0;
    ColumnValue before{}, during{};
    int pending = 0;
  };
  std::vector<Vertex> vertex;
  std::vector<int> read;  // non-base vertices whose value before was computed
  // Per base point: its value before the update, once changed.
  struct Base {
    uint32_t at = 0;
    ColumnValue before{};
  };
  std::vector<Base> base;
  std::vector<std::pair<float, int>> heap;  // min-heap on distance
};

class BaseColumn {
 public:
  // `layout` must outlive the column.
  BaseColumn(const VertexLayout& layout, int target);

  // Full solve from the samples of S_j over `graph`.
  void Solve(const GreedyGraph& graph, ColumnScratch& scratch);
  // `added` were just appended to `graph`: relaxes them and propagates the decreases,
  // logging each changed base point for Undo(). Fills *changed with (vertex, image
  // before) of every vertex of G, base or not, whose image changed, sorted by vertex.
  void AddEdges(const GreedyGraph& graph, std::span<const GraphEdge> added,
                ColumnScratch& scratch, std::vector<std::pair<int, int>>* changed);
  void Undo();
  void ClearLog() { log_.clear(); }

  int target() const { return target_; }
  // d_j(v) and its image for any vertex v of G (derived for non-base vertices; the graph
  // must be the one the column was last updated with).
  ColumnValue Value(const GreedyGraph& graph, int v) const;
  int Image(const GreedyGraph& graph, int v) const { return Value(graph, v).image; }
  // Image() of every sample of shape i, into out (M_i entries).
  void Map(const GreedyGraph& graph, int i, std::span<int> out) const;
  size_t MemoryBytes() const;

 private:
  struct Change {
    int base_point;
    ColumnValue before;
  };
  // The rule of the header over the out-edges of non-base v outside S_j but its last
  // `skip`, with the value of base point u given by base(u).
  template <class BaseValue>
  ColumnValue Derive(const GreedyGraph& graph, int v, int skip, BaseValue base) const;
  // The value of v during a call: base points from the column, non-base vertices from
  // the scratch (fresh: +inf before being reached, as in a first solve).
  ColumnValue Get(const GreedyGraph& graph, ColumnScratch& s, int v, bool fresh);
  void Set(ColumnScratch& s, int v, float d, int image, bool log);
  void Propagate(const GreedyGraph& graph, ColumnScratch& s, bool fresh);

  const VertexLayout& layout_;
  int target_;
  std::vector<ColumnValue> value_;  // per base point
  std::vector<Change> log_;         // first change of each base point since ClearLog
};

}  // namespace cmaps::network_internal

#endif  // CMAPS_NETWORK_INTERNAL_BASE_COLUMN_H_

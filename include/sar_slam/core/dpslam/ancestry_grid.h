// DP-SLAM's shared map (Eliazar & Parr, "DP-SLAM: Fast, Robust Simultaneous Localization and
// Mapping Without Predetermined Landmarks", IJCAI 2003, section 3): one occupancy grid for all
// particles instead of one map per particle. Each cell keeps the observations made by the particles'
// ancestors, keyed by their node in the particle ancestry tree; a particle sees, in each cell, the
// entry of its nearest ancestor (itself included) that observed the cell. Each tree node keeps the
// list of cells it observed, so that removing or merging a node touches only those cells.
//
// The tree is kept minimal after every resampling (Prune): a node with no living descendant is
// removed together with its grid entries, and a node with a single child is merged with it. With P
// particles the tree then has P leaves and at most 2P - 1 nodes, and one filter step costs O(P B)
// grid accesses for B cells observed per particle, instead of copying P maps.
#pragma once

#include "sar_slam/core/common/binary_io.h"
#include "sar_slam/core/dpslam/cell_table.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace sar_slam::core {

/// A node of the ancestry tree. Ids are reused after a node is removed.
using NodeId = std::uint32_t;
constexpr NodeId kNoNode = std::numeric_limits<NodeId>::max();

/// DP-SLAM 2.0's laser-penetration statistics of one cell (Eliazar & Parr, ICRA 2004, section 3):
/// the total distance laser beams travelled through the cell and how many of them stopped in it.
/// Their ratio is the cell's mean free path; see penetration_model.h.
struct CellEvidence {
  float distance = 0.0f;  ///< metres travelled inside the cell, summed over beams
  float stops = 0.0f;     ///< beams that ended in the cell
  bool operator==(const CellEvidence& o) const { return distance == o.distance && stops == o.stops; }
};

/// `now` (nullptr: a cell never observed) with `delta` added: what a grid's Accumulate writes.
inline CellEvidence AddedEvidence(const CellEvidence* now, const CellEvidence& delta) {
  CellEvidence next = now != nullptr ? *now : CellEvidence{};
  next.distance += delta.distance;
  next.stops += delta.stops;
  return next;
}

/// A cell of the global lattice: (floor(x / resolution), floor(y / resolution)).
using LatticeCell = Eigen::Vector2i;

/// The growth rule of the grids' dense lattice boxes: the box [*min, *min + *size) grown to hold
/// `cell`, with a margin of 64 cells beyond it on each side it grows (an empty box, size 0, becomes
/// the cell and its margin), so that a box is reallocated every few metres of travel, not every scan.
void GrowLatticeBox(const LatticeCell& cell, LatticeCell* min, LatticeCell* size);

/// What one scan adds to one particle's map, cell by cell (each cell at most once): distance
/// travelled and stops, to be added to what the particle's map holds there. Grouped by stripe of
/// lattice rows, so that a grid can add several particles' increments in parallel, stripe by stripe,
/// with each cell's entries touched by one thread only.
class CellIncrements {
 public:
  static constexpr int kStripes = 16;
  struct Item {
    LatticeCell cell;
    CellEvidence delta;
  };
  /// The stripe of `cell`: rows in bands of 8, the bands dealt round the stripes.
  static int Stripe(const LatticeCell& cell) { return (cell.y() >> 3) & (kStripes - 1); }

  CellIncrements() = default;
  /// The increments of `items` (each cell once), grouped by stripe.
  explicit CellIncrements(const std::vector<Item>& items);
  /// Adds one cell's increment (the caller adds each cell once).
  void Add(const LatticeCell& cell, const CellEvidence& delta);
  const std::vector<Item>& stripe(int s) const { return stripes_[static_cast<std::size_t>(s)]; }
  std::size_t size() const { return size_; }
  /// The lattice box [min, max] of the cells (meaningless when size() is 0).
  const LatticeCell& min() const { return min_; }
  const LatticeCell& max() const { return max_; }

 private:
  std::vector<Item> stripes_[kStripes];
  std::size_t size_ = 0;
  LatticeCell min_ = LatticeCell::Zero(), max_ = LatticeCell::Zero();
};

/// Sums one scan's increments cell by cell, for CellIncrements: a dense index over a lattice box
/// (4 bytes a cell, so that a scan's box stays in the cache) into the list of the cells in the order
/// they were first touched; cells outside the box go to a hash table. Kept from scan to scan: Reset
/// forgets the last scan's cells in time proportional to their number, not to the box.
class CellIncrementSums {
 public:
  /// Forgets every sum; the dense index then covers the cells [min, max].
  void Reset(const LatticeCell& min, const LatticeCell& max);
  /// Adds `delta` to the sum of `cell`.
  void Add(const LatticeCell& cell, const CellEvidence& delta) {
    std::int32_t* dense = DenseSlot(cell);
    std::int32_t& slot =
        dense != nullptr ? *dense : far_.GetOrCompute(cell.x(), cell.y(), [] { return std::int32_t{-1}; });
    if (slot < 0) {
      slot = static_cast<std::int32_t>(items_.size());
      items_.push_back({cell, delta});
    } else {
      CellEvidence& sum = items_[static_cast<std::size_t>(slot)].delta;
      sum = AddedEvidence(&sum, delta);
    }
  }
  /// The sums, in the order their cells were first touched.
  CellIncrements Build() const { return CellIncrements(items_); }

 private:
  // The dense index's slot of `cell`, or nullptr outside the box.
  std::int32_t* DenseSlot(const LatticeCell& cell) {
    const LatticeCell rel = cell - min_;
    if (rel.x() < 0 || rel.y() < 0 || rel.x() >= size_.x() || rel.y() >= size_.y()) return nullptr;
    return &index_[static_cast<std::size_t>(rel.y()) * size_.x() + rel.x()];
  }

  LatticeCell min_ = LatticeCell::Zero(), size_ = LatticeCell::Zero();
  std::vector<std::int32_t> index_;  // -1: not touched since the last Reset
  CellTable<std::int32_t> far_{16};
  std::vector<CellIncrements::Item> items_;
};

class AncestryGrid {
 public:
  /// A write to a node shows in the view of each of its descendants that has no entry of its own in
  /// the cell, so a scan common to all of a node's children can go into the node once (MapCopyGrid,
  /// whose children hold copies, has false).
  static constexpr bool kChildrenSeeWrites = true;

  /// @param resolution  cell size in metres (> 0; throws std::invalid_argument otherwise).
  explicit AncestryGrid(double resolution);

  double resolution() const { return resolution_; }
  LatticeCell WorldToCell(const Eigen::Vector2d& p) const;

  // ---- the tree ------------------------------------------------------------------------------

  /// A new root (the first particle, or a particle of a fresh filter).
  NodeId AddRoot();
  /// A new leaf below `parent` (a particle drawn from `parent` in resampling).
  /// @throws std::invalid_argument if `parent` is not a node.
  NodeId AddChild(NodeId parent);
  NodeId parent(NodeId node) const { return nodes_[node].parent; }
  std::size_t children(NodeId node) const { return nodes_[node].children; }
  bool IsNode(NodeId node) const { return node < nodes_.size() && nodes_[node].in_use; }
  /// How many cells `node` has an entry in.
  std::size_t cell_count(NodeId node) const { return nodes_[node].CellCount(); }

  /// Keeps exactly the ancestries of `particles` (distinct leaves): every node that is not an
  /// ancestor-or-self of one of them is removed with all its grid entries, and every node with a
  /// single child is merged with that child (the child's entries are the newer ones and win). The
  /// smaller of the two cell lists is moved, so a long unbranched lineage costs one scan's cells per
  /// step, not its whole history. @return the particles' node ids after merging, in the same order.
  /// Runs on as many threads as the last Accumulate; the result does not depend on their number.
  /// @throws std::invalid_argument when a particle is not a node, is not a leaf or appears twice.
  std::vector<NodeId> Prune(const std::vector<NodeId>& particles);

  // ---- the grid -----------------------------------------------------------------------------

  /// Sets `node`'s entry for `cell` (adds it to the node's cell list the first time).
  void Write(NodeId node, const LatticeCell& cell, const CellEvidence& evidence);

  /// What one particle sees: for every node, its distance up the tree from the particle's leaf
  /// (0 for the leaf itself), or -1 when it is not an ancestor. Build one per particle per step.
  class View {
   public:
    NodeId leaf() const { return leaf_; }

   private:
    friend class AncestryGrid;
    NodeId leaf_ = kNoNode;
    std::vector<std::int32_t> distance_;
    std::vector<NodeId> ancestors_;  // leaf first, root last
  };
  View MakeView(NodeId leaf) const;

  /// The entry of the nearest ancestor-or-self of view.leaf() that observed `cell`, or nullptr.
  const CellEvidence* Find(const View& view, const LatticeCell& cell) const;

  /// One scan into several particles' maps: for every k and every cell of increments[k], the node
  /// views[k].leaf() gets Find(views[k], cell) + the increment. The nodes must be distinct and none
  /// an ancestor of another, so that no view reads what another writes; usually they are the
  /// particles' leaves, but a node whose children all take the same increments can take them for
  /// them (kChildrenSeeWrites). Runs on up to `threads` threads, stripe by stripe of cells; the
  /// result, cell lists included, does not depend on the thread count.
  /// @throws std::invalid_argument when a node is missing, repeated or another's ancestor.
  void Accumulate(const std::vector<View>& views, const std::vector<CellIncrements>& increments, int threads);

  /// The lattice box that holds every entry: cells [min, min + size). Empty (size 0) before any write.
  const LatticeCell& bounds_min() const { return min_; }
  const LatticeCell& bounds_size() const { return size_; }

  // ---- state files --------------------------------------------------------------------------

  /// Writes the whole tree and grid (node ids, free list and entries exactly, so a loaded grid
  /// continues exactly as this one would).
  void Save(BinaryWriter& out) const;
  /// Reads what Save wrote; on a truncated or inconsistent input returns the problem and leaves
  /// nothing half loaded.
  static Result<AncestryGrid> Load(BinaryReader& in);

  // ---- statistics and checks ----------------------------------------------------------------

  std::size_t node_count() const { return nodes_.size() - free_.size(); }
  std::size_t entry_count() const { return entries_; }
  /// Longest leaf-to-root path, in edges.
  std::size_t MaxDepth() const;
  /// Bytes held by the tree and the grid (cell vectors, entries, node cell lists).
  std::size_t MemoryBytes() const;
  /// Checks every structural invariant (entries and cell lists agree, child counts, sorted cells);
  /// returns "" when all hold, else the first violation. For tests and debugging.
  std::string CheckInvariants() const;

 private:
  struct Entry {
    NodeId node;
    CellEvidence evidence;
  };
  struct Node {
    NodeId parent = kNoNode;
    std::uint32_t children = 0;
    bool in_use = false;
    // The cells this node has an entry in, by stripe (CellIncrements::Stripe): one thread works on
    // one stripe's cells of every node, so removals and merges run in parallel like Accumulate.
    std::vector<LatticeCell> cells[CellIncrements::kStripes];
    std::size_t CellCount() const;
    void ClearCells();
  };

  NodeId NewNode(NodeId parent);
  // Removes the nodes with all their grid entries (stripes in parallel).
  void RemoveNodes(const std::vector<NodeId>& nodes);
  // Merges the only child of `node` with it; returns the id that survives.
  NodeId MergeWithOnlyChild(NodeId node, NodeId child);
  // Moves every entry of `from` onto `to` (stripes in parallel); `from_is_newer` says whose entry
  // wins when both have one.
  void MoveEntries(NodeId from, NodeId to, bool from_is_newer);
  // The entry of the nearest ancestor-or-self of view.leaf() among one cell's entries, or nullptr;
  // with skip_leaf, of the nearest proper ancestor (the caller knows the leaf has none there).
  static const CellEvidence* Nearest(const View& view, const std::vector<Entry>& entries, bool skip_leaf);
  std::vector<Entry>* CellEntries(const LatticeCell& cell);
  const std::vector<Entry>* CellEntries(const LatticeCell& cell) const;
  std::vector<Entry>& GrowTo(const LatticeCell& cell);
  // Sets node's entry in one cell's list; true when it was new (the caller lists the cell).
  static bool SetEntry(std::vector<Entry>& entries, NodeId node, const CellEvidence& evidence);

  double resolution_;
  std::vector<Node> nodes_;
  std::vector<NodeId> free_;
  std::size_t entries_ = 0;
  // Dense cells over the lattice box [min_, min_ + size_), each a vector of entries sorted by node.
  LatticeCell min_ = LatticeCell::Zero();
  LatticeCell size_ = LatticeCell::Zero();
  std::vector<std::vector<Entry>> cells_;
  int threads_ = 1;  // for Prune's stripes: the last Accumulate's thread count
};

}  // namespace sar_slam::core

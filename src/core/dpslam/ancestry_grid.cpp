#include "sar_slam/core/dpslam/ancestry_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sar_slam::core {

namespace {

// Entry lists shrink when most of their room is unused: a cell every particle once observed keeps
// room for 2P entries after the lineages died out otherwise, and the memory figure counts it.
template <typename Entries>
void ReleaseSpare(Entries& entries) {
  if (entries.capacity() > 2 * entries.size() + 4) entries.shrink_to_fit();
}

// The order of a cell's entries, for std::lower_bound by node id.
constexpr auto ByNode = [](const auto& e, NodeId id) { return e.node < id; };

template <typename Entries>
auto LowerBound(Entries& entries, NodeId node) {
  auto base = entries.begin();
  std::size_t n = entries.size();
  if (n == 0) return base;
  while (n > 1) {
    const std::size_t half = n / 2;
    base = base[static_cast<std::ptrdiff_t>(half) - 1].node < node ? base + static_cast<std::ptrdiff_t>(half) : base;
    n -= half;
  }
  return base->node < node ? base + 1 : base;
}

template <typename Entries>
auto FindEntry(Entries& entries, NodeId node) {
  auto it = LowerBound(entries, node);
  return (it != entries.end() && it->node == node) ? it : entries.end();
}

}  // namespace

void GrowLatticeBox(const LatticeCell& cell, LatticeCell* min, LatticeCell* size) {
  constexpr int kGrowthMargin = 64;
  const bool empty = size->x() == 0;
  LatticeCell lo = empty ? cell : *min;
  LatticeCell hi = empty ? LatticeCell(cell + LatticeCell(1, 1)) : LatticeCell(*min + *size);
  for (int axis = 0; axis < 2; ++axis) {
    if (cell[axis] < lo[axis] || empty) lo[axis] = cell[axis] - kGrowthMargin;
    if (cell[axis] >= hi[axis] || empty) hi[axis] = cell[axis] + 1 + kGrowthMargin;
  }
  *min = lo;
  *size = hi - lo;
}

CellIncrements::CellIncrements(const std::vector<Item>& items) {
  std::size_t counts[kStripes] = {};
  for (const Item& item : items) ++counts[Stripe(item.cell)];
  for (int s = 0; s < kStripes; ++s) stripes_[s].reserve(counts[s]);
  for (const Item& item : items) Add(item.cell, item.delta);
}

void CellIncrements::Add(const LatticeCell& cell, const CellEvidence& delta) {
  if (size_ == 0) {
    min_ = max_ = cell;
  } else {
    min_ = min_.cwiseMin(cell);
    max_ = max_.cwiseMax(cell);
  }
  stripes_[Stripe(cell)].push_back({cell, delta});
  ++size_;
}

void CellIncrementSums::Reset(const LatticeCell& min, const LatticeCell& max) {
  for (const CellIncrements::Item& item : items_) {
    if (std::int32_t* slot = DenseSlot(item.cell)) *slot = -1;
  }
  items_.clear();
  if (far_.size() > 0) far_ = CellTable<std::int32_t>(16);
  min_ = min;
  size_ = (max - min + LatticeCell(1, 1)).cwiseMax(0);
  const std::size_t cells = static_cast<std::size_t>(size_.x()) * static_cast<std::size_t>(size_.y());
  if (cells > index_.size()) index_.assign(cells, -1);
}

AncestryGrid::AncestryGrid(double resolution) : resolution_(resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("AncestryGrid resolution must be positive");
  }
}

LatticeCell AncestryGrid::WorldToCell(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor(p.x() / resolution_)), static_cast<int>(std::floor(p.y() / resolution_))};
}

NodeId AncestryGrid::NewNode(NodeId parent) {
  NodeId id;
  if (!free_.empty()) {
    id = free_.back();
    free_.pop_back();
  } else {
    id = static_cast<NodeId>(nodes_.size());
    nodes_.emplace_back();
  }
  Node& n = nodes_[id];
  n.parent = parent;
  n.children = 0;
  n.in_use = true;
  n.ClearCells();
  return id;
}

NodeId AncestryGrid::AddRoot() { return NewNode(kNoNode); }

NodeId AncestryGrid::AddChild(NodeId parent) {
  if (!IsNode(parent)) throw std::invalid_argument("AddChild: parent " + std::to_string(parent) + " is not a node");
  const NodeId id = NewNode(parent);
  ++nodes_[parent].children;
  return id;
}

std::vector<AncestryGrid::Entry>* AncestryGrid::CellEntries(const LatticeCell& cell) {
  const LatticeCell rel = cell - min_;
  if (rel.x() < 0 || rel.y() < 0 || rel.x() >= size_.x() || rel.y() >= size_.y()) return nullptr;
  return &cells_[static_cast<std::size_t>(rel.y()) * size_.x() + rel.x()];
}

const std::vector<AncestryGrid::Entry>* AncestryGrid::CellEntries(const LatticeCell& cell) const {
  return const_cast<AncestryGrid*>(this)->CellEntries(cell);
}

std::vector<AncestryGrid::Entry>& AncestryGrid::GrowTo(const LatticeCell& cell) {
  if (std::vector<Entry>* existing = CellEntries(cell)) return *existing;
  LatticeCell lo = min_, new_size = size_;
  GrowLatticeBox(cell, &lo, &new_size);
  std::vector<std::vector<Entry>> grown(static_cast<std::size_t>(new_size.x()) * new_size.y());
  const LatticeCell shift = min_ - lo;
  for (int row = 0; row < size_.y(); ++row) {
    for (int col = 0; col < size_.x(); ++col) {
      grown[static_cast<std::size_t>(row + shift.y()) * new_size.x() + col + shift.x()] =
          std::move(cells_[static_cast<std::size_t>(row) * size_.x() + col]);
    }
  }
  cells_.swap(grown);
  min_ = lo;
  size_ = new_size;
  return *CellEntries(cell);
}

bool AncestryGrid::SetEntry(std::vector<Entry>& entries, NodeId node, const CellEvidence& evidence) {
  auto it = LowerBound(entries, node);
  if (it != entries.end() && it->node == node) {
    it->evidence = evidence;
    return false;
  }
  entries.insert(it, Entry{node, evidence});
  return true;
}

void AncestryGrid::Write(NodeId node, const LatticeCell& cell, const CellEvidence& evidence) {
  if (SetEntry(GrowTo(cell), node, evidence)) {
    nodes_[node].cells[CellIncrements::Stripe(cell)].push_back(cell);
    ++entries_;
  }
}

void AncestryGrid::Accumulate(const std::vector<View>& views, const std::vector<CellIncrements>& increments,
                              int threads) {
  if (views.size() != increments.size()) throw std::invalid_argument("Accumulate: one increment list per view");
  // Mark the written nodes, then walk up from each: meeting a mark is a write another view reads.
  std::vector<char> written(nodes_.size(), 0);
  for (const View& v : views) {
    if (!IsNode(v.leaf()) || written[v.leaf()]) {
      throw std::invalid_argument("Accumulate: node " + std::to_string(v.leaf()) + " is missing or repeated");
    }
    written[v.leaf()] = 1;
  }
  for (const View& v : views) {
    for (NodeId n = nodes_[v.leaf()].parent; n != kNoNode; n = nodes_[n].parent) {
      if (written[n]) throw std::invalid_argument("Accumulate: node " + std::to_string(n) + " is another's ancestor");
    }
  }
  // Grow the box once for all of them, so that the parallel part never reallocates it.
  for (const CellIncrements& inc : increments) {
    if (inc.size() == 0) continue;
    GrowTo(inc.min());
    GrowTo(inc.max());
  }
  threads_ = std::max(threads, 1);
  const std::size_t particles = views.size();
  std::size_t added = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_) reduction(+ : added)
  for (int s = 0; s < CellIncrements::kStripes; ++s) {
    for (std::size_t k = 0; k < particles; ++k) {
      const NodeId target = views[k].leaf();
      std::vector<LatticeCell>& listed = nodes_[target].cells[s];
      for (const CellIncrements::Item& item : increments[k].stripe(s)) {
        // One search for the node's own entry; only where it has none are its ancestors looked up.
        std::vector<Entry>& entries = *CellEntries(item.cell);
        const auto it = LowerBound(entries, target);
        if (it != entries.end() && it->node == target) {
          it->evidence = AddedEvidence(&it->evidence, item.delta);
          continue;
        }
        const CellEvidence next = AddedEvidence(Nearest(views[k], entries, /*skip_leaf=*/true), item.delta);
        entries.insert(it, Entry{target, next});
        listed.push_back(item.cell);
        ++added;
      }
    }
  }
  entries_ += added;
}

AncestryGrid::View AncestryGrid::MakeView(NodeId leaf) const {
  View view;
  view.leaf_ = leaf;
  view.distance_.assign(nodes_.size(), -1);
  std::int32_t d = 0;
  for (NodeId n = leaf; n != kNoNode; n = nodes_[n].parent) {
    view.distance_[n] = d++;
    view.ancestors_.push_back(n);
  }
  return view;
}

const CellEvidence* AncestryGrid::Find(const View& view, const LatticeCell& cell) const {
  const std::vector<Entry>* entries = CellEntries(cell);
  return entries == nullptr ? nullptr : Nearest(view, *entries, /*skip_leaf=*/false);
}

const CellEvidence* AncestryGrid::Nearest(const View& view, const std::vector<Entry>& entries, bool skip_leaf) {
  // A cell observed by few nodes is scanned once for the nearest ancestor; in a busy one (every
  // particle observed it, up to 2P - 1 entries) the particle's ancestors are looked up nearest first
  // by binary search, and the first found is the answer: usually the leaf or its parent, so the cost
  // stays logarithmic in P instead of linear (DP-SLAM's O(P B) step depends on it).
  constexpr std::size_t kScanBelow = 8;
  const std::size_t first = skip_leaf ? 1 : 0;
  if (entries.size() >= kScanBelow) {
    for (std::size_t a = first; a < view.ancestors_.size(); ++a) {
      const auto it = FindEntry(entries, view.ancestors_[a]);
      if (it != entries.end()) return &it->evidence;
    }
    return nullptr;
  }
  const CellEvidence* best = nullptr;
  std::int32_t best_distance = std::numeric_limits<std::int32_t>::max();
  for (const Entry& e : entries) {
    if (e.node >= view.distance_.size()) continue;  // a node created after the view
    const std::int32_t d = view.distance_[e.node];
    if (d >= static_cast<std::int32_t>(first) && d < best_distance) {
      best_distance = d;
      best = &e.evidence;
    }
  }
  return best;
}

std::size_t AncestryGrid::Node::CellCount() const {
  std::size_t n = 0;
  for (const auto& stripe : cells) n += stripe.size();
  return n;
}

void AncestryGrid::Node::ClearCells() {
  for (auto& stripe : cells) {
    stripe.clear();
    stripe.shrink_to_fit();
  }
}

void AncestryGrid::RemoveNodes(const std::vector<NodeId>& nodes) {
  std::size_t removed = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_) reduction(+ : removed)
  for (int s = 0; s < CellIncrements::kStripes; ++s) {
    for (NodeId node : nodes) {
      for (const LatticeCell& cell : nodes_[node].cells[s]) {
        std::vector<Entry>* entries = CellEntries(cell);
        entries->erase(FindEntry(*entries, node));
        ReleaseSpare(*entries);
        ++removed;
      }
    }
  }
  entries_ -= removed;
  for (NodeId node : nodes) {
    Node& n = nodes_[node];
    n.ClearCells();
    n.in_use = false;
    n.children = 0;
    n.parent = kNoNode;
    free_.push_back(node);
  }
}

void AncestryGrid::MoveEntries(NodeId from, NodeId to, bool from_is_newer) {
  Node& src = nodes_[from];
  Node& dst = nodes_[to];
  std::size_t dropped = 0;  // entries of `from` where `to` had one too
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_) reduction(+ : dropped)
  for (int s = 0; s < CellIncrements::kStripes; ++s) {
    for (const LatticeCell& cell : src.cells[s]) {
      std::vector<Entry>& entries = *CellEntries(cell);
      const auto from_entry = FindEntry(entries, from);
      const auto to_entry = FindEntry(entries, to);
      if (to_entry != entries.end()) {
        if (from_is_newer) to_entry->evidence = from_entry->evidence;
        entries.erase(from_entry);
        ReleaseSpare(entries);
        ++dropped;
        continue;
      }
      // The entry changes owner and slides to its place in the node order.
      from_entry->node = to;
      if (to > from) {
        std::rotate(from_entry, from_entry + 1, std::lower_bound(from_entry + 1, entries.end(), to, ByNode));
      } else {
        std::rotate(std::lower_bound(entries.begin(), from_entry, to, ByNode), from_entry, from_entry + 1);
      }
      dst.cells[s].push_back(cell);
    }
  }
  entries_ -= dropped;
  src.ClearCells();
}

NodeId AncestryGrid::MergeWithOnlyChild(NodeId node, NodeId child) {
  // Move the smaller cell list; the child's entries are newer wherever both observed a cell.
  const bool child_into_parent = nodes_[child].CellCount() <= nodes_[node].CellCount();
  const NodeId survivor = child_into_parent ? node : child;
  const NodeId gone = child_into_parent ? child : node;
  MoveEntries(gone, survivor, /*from_is_newer=*/child_into_parent);
  if (child_into_parent) {
    // The child's children become the parent's.
    nodes_[node].children = nodes_[child].children;
    for (NodeId n = 0; n < nodes_.size(); ++n) {
      if (nodes_[n].in_use && nodes_[n].parent == child) nodes_[n].parent = node;
    }
  } else {
    // The child takes the parent's place below the grandparent.
    nodes_[child].parent = nodes_[node].parent;
  }
  Node& g = nodes_[gone];
  g.in_use = false;
  g.children = 0;
  g.parent = kNoNode;
  free_.push_back(gone);
  return survivor;
}

std::vector<NodeId> AncestryGrid::Prune(const std::vector<NodeId>& particles) {
  // 1. Mark every ancestor-or-self of a particle.
  std::vector<char> needed(nodes_.size(), 0), is_particle(nodes_.size(), 0);
  for (NodeId p : particles) {
    if (!IsNode(p)) throw std::invalid_argument("Prune: particle " + std::to_string(p) + " is not a node");
    if (is_particle[p]) throw std::invalid_argument("Prune: particle " + std::to_string(p) + " appears twice");
    if (nodes_[p].children != 0) throw std::invalid_argument("Prune: particle " + std::to_string(p) + " is not a leaf");
    is_particle[p] = 1;
    for (NodeId n = p; n != kNoNode && !needed[n]; n = nodes_[n].parent) needed[n] = 1;
  }
  // 2. Remove the rest, with their grid entries.
  std::vector<NodeId> dead;
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    if (nodes_[n].in_use && !needed[n]) dead.push_back(n);
  }
  RemoveNodes(dead);
  // 3. Recount children among the survivors.
  for (Node& n : nodes_) n.children = 0;
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    if (nodes_[n].in_use && nodes_[n].parent != kNoNode) ++nodes_[nodes_[n].parent].children;
  }
  // 4. Merge every node that has exactly one child with it, until none is left. A particle is a
  //    leaf (no children), so it is only ever the child of a merge.
  std::vector<NodeId> result = particles;
  bool merged = true;
  while (merged) {
    merged = false;
    for (NodeId n = 0; n < nodes_.size(); ++n) {
      if (!nodes_[n].in_use || nodes_[n].children != 1) continue;
      NodeId child = kNoNode;
      for (NodeId c = 0; c < nodes_.size(); ++c) {
        if (nodes_[c].in_use && nodes_[c].parent == n) {
          child = c;
          break;
        }
      }
      const NodeId survivor = MergeWithOnlyChild(n, child);
      if (child < is_particle.size() && is_particle[child]) {
        std::replace(result.begin(), result.end(), child, survivor);
        if (survivor >= is_particle.size()) is_particle.resize(survivor + 1, 0);
        is_particle[child] = 0;
        is_particle[survivor] = 1;
      }
      merged = true;
    }
  }
  return result;
}

void AncestryGrid::Save(BinaryWriter& out) const {
  out.Put(resolution_);
  out.Put<std::uint64_t>(nodes_.size());
  for (const Node& n : nodes_) {
    out.Put(n.parent);
    out.Put(n.children);
    out.Put<std::uint8_t>(n.in_use ? 1 : 0);
    // The node's cells, stripe by stripe in each stripe's list order.
    out.Put<std::uint64_t>(n.CellCount());
    for (const auto& stripe : n.cells) {
      for (const LatticeCell& cell : stripe) {
        out.Put<std::int32_t>(cell.x());
        out.Put<std::int32_t>(cell.y());
      }
    }
  }
  out.Put<std::uint64_t>(free_.size());
  for (NodeId id : free_) out.Put(id);
  out.Put<std::int32_t>(min_.x());
  out.Put<std::int32_t>(min_.y());
  out.Put<std::int32_t>(size_.x());
  out.Put<std::int32_t>(size_.y());
  // Entries cell by cell (row-major over the box), in their stored (node) order.
  std::uint64_t occupied = 0;
  for (const auto& entries : cells_) occupied += entries.empty() ? 0 : 1;
  out.Put(occupied);
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if (cells_[i].empty()) continue;
    out.Put<std::uint64_t>(i);
    out.Put<std::uint64_t>(cells_[i].size());
    for (const Entry& e : cells_[i]) {
      out.Put(e.node);
      out.Put(e.evidence.distance);
      out.Put(e.evidence.stops);
    }
  }
}

Result<AncestryGrid> AncestryGrid::Load(BinaryReader& in) {
  constexpr std::uint64_t kMaxNodes = 1u << 24, kMaxCells = std::uint64_t{1} << 32;
  const auto resolution = in.Get<double>("grid resolution");
  if (in.failed()) return in.status();
  if (!(resolution > 0.0) || !std::isfinite(resolution)) return Status::Error("grid resolution is not positive");
  AncestryGrid grid(resolution);
  grid.nodes_.resize(in.GetCount("grid nodes", kMaxNodes));
  for (Node& n : grid.nodes_) {
    n.parent = in.Get<NodeId>("node parent");
    n.children = in.Get<std::uint32_t>("node children");
    n.in_use = in.Get<std::uint8_t>("node flag") != 0;
    const std::uint64_t cells = in.GetCount("node cells", kMaxCells);
    for (std::uint64_t k = 0; k < cells && !in.failed(); ++k) {
      LatticeCell cell;
      cell.x() = in.Get<std::int32_t>("node cell");
      cell.y() = in.Get<std::int32_t>("node cell");
      n.cells[CellIncrements::Stripe(cell)].push_back(cell);
    }
    if (in.failed()) return in.status();
  }
  grid.free_.resize(in.GetCount("free nodes", kMaxNodes));
  for (NodeId& id : grid.free_) id = in.Get<NodeId>("free node");
  for (LatticeCell* corner : {&grid.min_, &grid.size_}) {
    corner->x() = in.Get<std::int32_t>("grid box");
    corner->y() = in.Get<std::int32_t>("grid box");
  }
  if (in.failed()) return in.status();
  if (grid.size_.x() < 0 || grid.size_.y() < 0 ||
      static_cast<std::uint64_t>(grid.size_.x()) * static_cast<std::uint64_t>(grid.size_.y()) > kMaxCells) {
    return Status::Error("implausible grid box");
  }
  grid.cells_.resize(static_cast<std::size_t>(grid.size_.x()) * grid.size_.y());
  const std::uint64_t occupied = in.GetCount("occupied cells", grid.cells_.size());
  for (std::uint64_t k = 0; k < occupied && !in.failed(); ++k) {
    const auto index = in.Get<std::uint64_t>("cell index");
    if (index >= grid.cells_.size()) return Status::Error("a cell index lies outside the grid box");
    auto& entries = grid.cells_[index];
    entries.resize(in.GetCount("cell entries", kMaxNodes));
    for (Entry& e : entries) {
      e.node = in.Get<NodeId>("entry node");
      e.evidence.distance = in.Get<float>("entry evidence");
      e.evidence.stops = in.Get<float>("entry evidence");
    }
    grid.entries_ += entries.size();
  }
  if (in.failed()) return in.status();
  const std::string problem = grid.CheckInvariants();
  if (!problem.empty()) return Status::Error("inconsistent grid: " + problem);
  return grid;
}

std::size_t AncestryGrid::MaxDepth() const {
  std::size_t deepest = 0;
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    if (!nodes_[n].in_use || nodes_[n].children != 0) continue;
    std::size_t depth = 0;
    for (NodeId p = nodes_[n].parent; p != kNoNode; p = nodes_[p].parent) ++depth;
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

std::size_t AncestryGrid::MemoryBytes() const {
  std::size_t bytes = cells_.capacity() * sizeof(std::vector<Entry>) + nodes_.capacity() * sizeof(Node);
  for (const auto& c : cells_) bytes += c.capacity() * sizeof(Entry);
  for (const Node& n : nodes_) {
    for (const auto& stripe : n.cells) bytes += stripe.capacity() * sizeof(LatticeCell);
  }
  return bytes;
}

std::string AncestryGrid::CheckInvariants() const {
  std::ostringstream problem;
  std::size_t counted = 0;
  std::vector<std::uint32_t> children(nodes_.size(), 0);
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    if (!node.in_use) {
      if (node.CellCount() != 0) return "free node " + std::to_string(n) + " still lists cells";
      continue;
    }
    if (node.parent != kNoNode) {
      if (!IsNode(node.parent)) return "node " + std::to_string(n) + " has a removed parent";
      ++children[node.parent];
    }
    for (int s = 0; s < CellIncrements::kStripes; ++s) {
      for (const LatticeCell& cell : node.cells[s]) {
        const std::vector<Entry>* entries = CellEntries(cell);
        if (entries == nullptr || FindEntry(*entries, n) == entries->end()) {
          problem << "node " << n << " lists cell (" << cell.x() << ", " << cell.y() << ") without an entry there";
          return problem.str();
        }
        if (CellIncrements::Stripe(cell) != s) {
          problem << "node " << n << " lists cell (" << cell.x() << ", " << cell.y() << ") in the wrong stripe";
          return problem.str();
        }
      }
    }
    counted += node.CellCount();
  }
  // The free list names every free node once, and only those.
  std::vector<bool> listed(nodes_.size(), false);
  for (NodeId id : free_) {
    if (id >= nodes_.size() || nodes_[id].in_use) return "the free list names node " + std::to_string(id) + ", which is in use";
    if (listed[id]) return "the free list names node " + std::to_string(id) + " twice";
    listed[id] = true;
  }
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    if (!nodes_[n].in_use && !listed[n]) return "free node " + std::to_string(n) + " is missing from the free list";
  }
  // Every lineage ends at a root: a parent cycle would make a view's walk up the tree endless.
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    if (!nodes_[n].in_use) continue;
    std::size_t steps = 0;
    for (NodeId p = nodes_[n].parent; p != kNoNode && IsNode(p); p = nodes_[p].parent) {
      if (++steps > nodes_.size()) return "node " + std::to_string(n) + "'s ancestry runs in a cycle";
    }
  }
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    if (nodes_[n].in_use && children[n] != nodes_[n].children) {
      return "node " + std::to_string(n) + " counts " + std::to_string(nodes_[n].children) + " children, has " +
             std::to_string(children[n]);
    }
  }
  std::size_t stored = 0;
  for (const auto& entries : cells_) {
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (!IsNode(entries[i].node)) return "an entry belongs to removed node " + std::to_string(entries[i].node);
      if (i > 0 && !(entries[i - 1].node < entries[i].node)) return "a cell's entries are not sorted by node";
    }
    stored += entries.size();
  }
  if (stored != counted || stored != entries_) {
    problem << stored << " entries in cells, " << counted << " in node lists, " << entries_ << " counted";
    return problem.str();
  }
  return "";
}

}  // namespace sar_slam::core

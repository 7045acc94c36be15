#include "sar_slam/core/dpslam/map_copy_grid.h"

#include "sar_slam/core/dpslam/dpslam_filter_impl.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sar_slam::core {

namespace {

bool Contains(const LatticeCell& min, const LatticeCell& size, const LatticeCell& cell) {
  const LatticeCell rel = cell - min;
  return rel.x() >= 0 && rel.y() >= 0 && rel.x() < size.x() && rel.y() < size.y();
}

std::size_t Index(const LatticeCell& min, const LatticeCell& size, const LatticeCell& cell) {
  const LatticeCell rel = cell - min;
  return static_cast<std::size_t>(rel.y()) * static_cast<std::size_t>(size.x()) + static_cast<std::size_t>(rel.x());
}

}  // namespace

MapCopyGrid::MapCopyGrid(double resolution) : resolution_(resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("MapCopyGrid resolution must be positive");
  }
}

LatticeCell MapCopyGrid::WorldToCell(const Eigen::Vector2d& p) const {
  return {static_cast<int>(std::floor(p.x() / resolution_)), static_cast<int>(std::floor(p.y() / resolution_))};
}

NodeId MapCopyGrid::NewNode(NodeId parent) {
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
  n.map = Map();
  return id;
}

NodeId MapCopyGrid::AddRoot() { return NewNode(kNoNode); }

NodeId MapCopyGrid::AddChild(NodeId parent) {
  if (!IsNode(parent)) throw std::invalid_argument("AddChild: parent " + std::to_string(parent) + " is not a node");
  const NodeId id = NewNode(parent);  // may reallocate nodes_: index, don't hold references across it
  ++nodes_[parent].children;
  nodes_[id].map = nodes_[parent].map;
  entries_ += nodes_[id].map.entries;
  copied_cells_ += nodes_[id].map.evidence.size();
  return id;
}

void MapCopyGrid::RemoveNode(NodeId node) {
  Node& n = nodes_[node];
  entries_ -= n.map.entries;
  n.map = Map();  // releases the dense arrays
  n.in_use = false;
  n.children = 0;
  n.parent = kNoNode;
  free_.push_back(node);
}

std::vector<NodeId> MapCopyGrid::Prune(const std::vector<NodeId>& particles) {
  std::vector<char> is_particle(nodes_.size(), 0);
  for (NodeId p : particles) {
    if (!IsNode(p)) throw std::invalid_argument("Prune: particle " + std::to_string(p) + " is not a node");
    if (is_particle[p]) throw std::invalid_argument("Prune: particle " + std::to_string(p) + " appears twice");
    if (nodes_[p].children != 0) throw std::invalid_argument("Prune: particle " + std::to_string(p) + " is not a leaf");
    is_particle[p] = 1;
  }
  for (NodeId n = 0; n < nodes_.size(); ++n) {
    if (nodes_[n].in_use && !is_particle[n]) RemoveNode(n);
  }
  // Every survivor is now a root: its ancestors' maps live on only in the copies.
  for (NodeId p : particles) nodes_[p].parent = kNoNode;
  return particles;
}

void MapCopyGrid::Write(NodeId node, const LatticeCell& cell, const CellEvidence& evidence) {
  if (!IsNode(node)) throw std::invalid_argument("Write: " + std::to_string(node) + " is not a node");
  if (nodes_[node].children != 0) {
    throw std::invalid_argument("Write: node " + std::to_string(node) +
                                " has children, whose maps were copied from it already");
  }
  if (!Contains(min_, size_, cell)) GrowLatticeBox(cell, &min_, &size_);
  if (SetCell(nodes_[node].map, cell, evidence)) ++entries_;
}

bool MapCopyGrid::SetCell(Map& map, const LatticeCell& cell, const CellEvidence& evidence) {
  if (!Contains(map.min, map.size, cell)) {
    LatticeCell min = map.min, size = map.size;
    GrowLatticeBox(cell, &min, &size);
    std::vector<CellEvidence> evidence_grown(static_cast<std::size_t>(size.x()) * size.y());
    std::vector<std::uint8_t> observed_grown(evidence_grown.size(), 0);
    for (int row = 0; row < map.size.y(); ++row) {
      const std::size_t from = static_cast<std::size_t>(row) * map.size.x();
      const std::size_t to = Index(min, size, map.min + LatticeCell(0, row));
      std::copy_n(map.evidence.begin() + from, map.size.x(), evidence_grown.begin() + to);
      std::copy_n(map.observed.begin() + from, map.size.x(), observed_grown.begin() + to);
    }
    map.evidence.swap(evidence_grown);
    map.observed.swap(observed_grown);
    map.min = min;
    map.size = size;
  }
  const std::size_t i = Index(map.min, map.size, cell);
  map.evidence[i] = evidence;
  if (map.observed[i]) return false;
  map.observed[i] = 1;
  ++map.entries;
  return true;
}

void MapCopyGrid::Accumulate(const std::vector<View>& views, const std::vector<CellIncrements>& increments,
                             int threads) {
  if (views.size() != increments.size()) throw std::invalid_argument("Accumulate: one increment list per view");
  // Only leaves can be written, each once (a copy taken at birth would not see a parent's write).
  std::vector<char> seen(nodes_.size(), 0);
  for (const View& v : views) {
    const NodeId leaf = v.leaf();
    if (!IsNode(leaf) || children(leaf) != 0 || seen[leaf]) {
      throw std::invalid_argument("Accumulate: node " + std::to_string(leaf) + " is not a distinct leaf");
    }
    seen[leaf] = 1;
  }
  // The shared bounds grow as AncestryGrid's do; then every particle writes its own map only.
  for (const CellIncrements& inc : increments) {
    if (inc.size() == 0) continue;
    for (const LatticeCell& corner : {inc.min(), inc.max()}) {
      if (!Contains(min_, size_, corner)) GrowLatticeBox(corner, &min_, &size_);
    }
  }
  std::vector<std::size_t> added(views.size(), 0);
  const int count = static_cast<int>(views.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(threads, 1))
  for (int k = 0; k < count; ++k) {
    const View& view = views[static_cast<std::size_t>(k)];
    Map& map = nodes_[view.leaf()].map;
    for (int s = 0; s < CellIncrements::kStripes; ++s) {
      for (const CellIncrements::Item& item : increments[static_cast<std::size_t>(k)].stripe(s)) {
        const CellEvidence next = AddedEvidence(Find(view, item.cell), item.delta);
        if (SetCell(map, item.cell, next)) ++added[static_cast<std::size_t>(k)];
      }
    }
  }
  for (std::size_t a : added) entries_ += a;
}

MapCopyGrid::View MapCopyGrid::MakeView(NodeId leaf) const {
  View view;
  view.leaf_ = leaf;
  return view;
}

const CellEvidence* MapCopyGrid::Find(const View& view, const LatticeCell& cell) const {
  const Map& map = nodes_[view.leaf_].map;
  if (!Contains(map.min, map.size, cell)) return nullptr;
  const std::size_t i = Index(map.min, map.size, cell);
  return map.observed[i] ? &map.evidence[i] : nullptr;
}

std::size_t MapCopyGrid::MemoryBytes() const {
  std::size_t bytes = nodes_.capacity() * sizeof(Node);
  for (const Node& n : nodes_) {
    bytes += n.map.evidence.capacity() * sizeof(CellEvidence) + n.map.observed.capacity() * sizeof(std::uint8_t);
  }
  return bytes;
}

std::string MapCopyGrid::CheckInvariants() const {
  std::vector<std::uint32_t> children(nodes_.size(), 0);
  std::size_t total = 0;
  for (NodeId id = 0; id < nodes_.size(); ++id) {
    const Node& n = nodes_[id];
    if (!n.in_use) {
      if (!n.map.evidence.empty() || n.map.entries != 0) return "free node " + std::to_string(id) + " keeps a map";
      continue;
    }
    if (n.parent != kNoNode) {
      if (!IsNode(n.parent)) return "node " + std::to_string(id) + " has a removed parent";
      ++children[n.parent];
    }
    const std::size_t cells = static_cast<std::size_t>(n.map.size.x()) * static_cast<std::size_t>(n.map.size.y());
    if (n.map.evidence.size() != cells || n.map.observed.size() != cells) {
      return "node " + std::to_string(id) + "'s map arrays do not match its box";
    }
    std::size_t observed = 0;
    for (std::uint8_t o : n.map.observed) observed += o;
    if (observed != n.map.entries) {
      std::ostringstream problem;
      problem << "node " << id << " counts " << n.map.entries << " entries, has " << observed;
      return problem.str();
    }
    if (n.map.entries > 0) {
      // Every observed cell lies inside the global bounds.
      for (int row = 0; row < n.map.size.y(); ++row) {
        for (int col = 0; col < n.map.size.x(); ++col) {
          const LatticeCell cell = n.map.min + LatticeCell(col, row);
          if (n.map.observed[Index(n.map.min, n.map.size, cell)] && !Contains(min_, size_, cell)) {
            return "node " + std::to_string(id) + " has an entry outside the bounds";
          }
        }
      }
    }
    total += n.map.entries;
  }
  for (NodeId id = 0; id < nodes_.size(); ++id) {
    if (nodes_[id].in_use && children[id] != nodes_[id].children) {
      return "node " + std::to_string(id) + " counts " + std::to_string(nodes_[id].children) + " children, has " +
             std::to_string(children[id]);
    }
  }
  if (total != entries_) return std::to_string(total) + " entries in maps, " + std::to_string(entries_) + " counted";
  return "";
}

template class BasicDpSlamFilter<MapCopyGrid>;

}  // namespace sar_slam::core

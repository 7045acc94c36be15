// Scratch tables from lattice cells to values, for the per-particle, per-scan work of the DP-SLAM
// filter (the cells one matching looks at, the cells one scan insertion touches):
//  - CellTable: a small hash table for cells anywhere, where std::unordered_map's node allocations
//    cost more than the lookups they save. Open addressing with linear probing, load below one half.
//  - CellWindow: a dense table over a lattice box, kept from scan to scan and forgotten in O(1) by a
//    generation stamp per cell: the same work with no hashing, no allocation and no clearing.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace sar_slam::core {

template <typename Value>
class CellTable {
 public:
  explicit CellTable(std::size_t initial_capacity = 4096) : slots_(RoundUp(initial_capacity)) {}

  /// The value of cell (x, y); computes it with `compute()` and stores it on the first request.
  template <typename Compute>
  Value& GetOrCompute(int x, int y, const Compute& compute) {
    const std::uint64_t key = Key(x, y);
    std::size_t i = Probe(key);
    if (slots_[i].used) return slots_[i].value;
    Value value = compute();  // may itself use the table: look the slot up again afterwards
    if (2 * (used_ + 1) > slots_.size()) Grow();
    i = Probe(key);
    slots_[i] = Slot{key, std::move(value), true};
    ++used_;
    return slots_[i].value;
  }

  /// The value of cell (x, y), or nullptr when it has none.
  const Value* Find(int x, int y) const {
    const std::size_t i = Probe(Key(x, y));
    return slots_[i].used ? &slots_[i].value : nullptr;
  }

  /// Calls f(x, y, value) for every stored cell, in an order fixed by the keys alone.
  template <typename F>
  void ForEach(const F& f) const {
    for (const Slot& s : slots_) {
      if (s.used) f(static_cast<int>(static_cast<std::uint32_t>(s.key >> 32)), static_cast<int>(static_cast<std::uint32_t>(s.key)), s.value);
    }
  }

  std::size_t size() const { return used_; }

 private:
  struct Slot {
    std::uint64_t key = 0;
    Value value{};
    bool used = false;
  };

  static std::size_t RoundUp(std::size_t n) {
    std::size_t c = 16;
    while (c < n) c *= 2;
    return c;
  }
  static std::uint64_t Key(int x, int y) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(y);
  }
  static std::size_t Hash(std::uint64_t key) {
    key ^= key >> 33;  // a 64-bit finaliser (MurmurHash3's fmix64)
    key *= 0xff51afd7ed558ccdULL;
    key ^= key >> 33;
    return static_cast<std::size_t>(key);
  }
  // The slot holding `key`, or the empty slot where it would go.
  std::size_t Probe(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = Hash(key) & mask;
    while (slots_[i].used && slots_[i].key != key) i = (i + 1) & mask;
    return i;
  }
  void Grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (Slot& s : old) {
      if (s.used) slots_[Probe(s.key)] = std::move(s);
    }
  }

  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

template <typename Value>
class CellWindow {
 public:
  /// Forgets every value and covers the cells [min_x, min_x + width) x [min_y, min_y + height).
  void Reset(int min_x, int min_y, int width, int height) {
    min_x_ = min_x;
    min_y_ = min_y;
    width_ = std::max(width, 0);
    height_ = std::max(height, 0);
    const std::size_t needed = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    if (++generation_ == 0 || needed > stamps_.size()) {  // a wrapped stamp could match an old one
      stamps_.assign(std::max(needed, stamps_.size()), 0);
      values_.resize(stamps_.size());
      generation_ = 1;
    }
  }

  bool Contains(int x, int y) const {
    return x >= min_x_ && y >= min_y_ && x - min_x_ < width_ && y - min_y_ < height_;
  }

  /// The value of cell (x, y) set since the last Reset, or nullptr (also outside the box).
  const Value* Find(int x, int y) const {
    if (!Contains(x, y)) return nullptr;
    const std::size_t i = Index(x, y);
    return stamps_[i] == generation_ ? &values_[i] : nullptr;
  }

  /// The values of the four cells (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1) in that order, when
  /// all of them lie in the box and have been set since the last Reset: the fast path of a bilinear
  /// lookup. Returns false (and leaves `out` alone) otherwise.
  bool FindBlock(int x, int y, Value out[4]) const {
    if (x < min_x_ || y < min_y_ || x + 1 - min_x_ >= width_ || y + 1 - min_y_ >= height_) return false;
    const std::size_t i = Index(x, y), j = i + static_cast<std::size_t>(width_);
    if (stamps_[i] != generation_ || stamps_[i + 1] != generation_ || stamps_[j] != generation_ ||
        stamps_[j + 1] != generation_) {
      return false;
    }
    out[0] = values_[i];
    out[1] = values_[i + 1];
    out[2] = values_[j];
    out[3] = values_[j + 1];
    return true;
  }

  /// The value of cell (x, y), which must lie in the box; computes it with `compute()` on the first
  /// request since the last Reset.
  template <typename Compute>
  Value& GetOrCompute(int x, int y, const Compute& compute) {
    const std::size_t i = Index(x, y);
    if (stamps_[i] != generation_) {
      values_[i] = compute();  // may itself use the window: values_ does not move
      stamps_[i] = generation_;
    }
    return values_[i];
  }

 private:
  std::size_t Index(int x, int y) const {
    return static_cast<std::size_t>(y - min_y_) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x - min_x_);
  }

  int min_x_ = 0, min_y_ = 0, width_ = 0, height_ = 0;
  std::uint32_t generation_ = 0;
  std::vector<std::uint32_t> stamps_;
  std::vector<Value> values_;
};

}  // namespace sar_slam::core

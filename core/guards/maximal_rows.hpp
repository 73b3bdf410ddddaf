#pragma once
// The maximal rows of a packing LP (sum_{i in row} y_i <= 1, y >= 0), kept as rows arrive.
// A row whose set lies inside another row's is implied by it (its sum is at most the other's),
// so dropping it leaves the feasible set, and hence the optimum, exactly the same. Rows are
// sets of column ids; each is held as a bit set, so a subset test is a few word operations.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace sightline {

class MaximalRows {
 public:
  explicit MaximalRows(std::size_t columns) : words_((columns + 63) / 64) {}

  // Offers row `id` (distinct column ids < columns; a set different from every row offered
  // before). It is kept unless it lies inside a kept row; kept rows inside it are marked
  // dropped (they stay in entries() until compact()). Returns the subset tests done.
  std::uint64_t offer(std::size_t id, std::span<const std::uint32_t> row) {
    const std::size_t at = bits_.size();
    bits_.resize(at + words_, 0);
    for (std::uint32_t c : row) bits_[at + c / 64] |= std::uint64_t{1} << (c % 64);
    const Entry e{id, row.size(), at, false};
    std::uint64_t tests = 0;
    for (const Entry& o : entries_) {
      if (o.dropped || o.size < e.size) continue;
      ++tests;
      if (inside(e, o)) {
        bits_.resize(at);
        return tests;
      }
    }
    for (Entry& o : entries_) {
      if (o.dropped || o.size >= e.size) continue;  // equal size and distinct: not inside
      ++tests;
      if (inside(o, e)) o.dropped = true;
    }
    entries_.push_back(e);
    return tests;
  }

  struct Entry {
    std::size_t id, size;
    std::size_t bits;  // offset of its bit set
    bool dropped;      // inside a row offered after it
  };
  // Kept rows in the order they were offered, and those dropped since the last compact().
  const std::vector<Entry>& entries() const { return entries_; }

  // Forgets the dropped entries (the others keep their order).
  void compact() {
    std::vector<Entry> kept;
    std::vector<std::uint64_t> bits;
    for (Entry e : entries_) {
      if (e.dropped) continue;
      bits.insert(bits.end(), bits_.begin() + static_cast<std::ptrdiff_t>(e.bits),
                  bits_.begin() + static_cast<std::ptrdiff_t>(e.bits + words_));
      e.bits = bits.size() - words_;
      kept.push_back(e);
    }
    entries_ = std::move(kept);
    bits_ = std::move(bits);
  }

 private:
  // a's set lies inside b's.
  bool inside(const Entry& a, const Entry& b) const {
    for (std::size_t w = 0; w < words_; ++w)
      if (bits_[a.bits + w] & ~bits_[b.bits + w]) return false;
    return true;
  }

  std::size_t words_;
  std::vector<Entry> entries_;
  std::vector<std::uint64_t> bits_;
};

}  // namespace sightline

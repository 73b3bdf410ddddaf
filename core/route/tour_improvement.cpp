#include "core/route/tour_improvement.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {

namespace {

constexpr std::uint64_t kKickPurpose = 0x4b49434bull;  // "KICK"

class LocalSearch {
 public:
  LocalSearch(const DistanceMatrix& d, const std::vector<std::size_t>& order, bool closed,
              std::size_t k)
      : d_(d), n_(d.size()), closed_(closed), m_(closed ? n_ : n_ + 1), start_(order[0]) {
    tour_ = order;
    if (!closed_) tour_.push_back(dummy());  // cycle ... last, dummy, start ...
    pos_.assign(m_, 0);
    for (std::size_t p = 0; p < m_; ++p) pos_[tour_[p]] = p;
    build_neighbours(std::min(k, n_ - 1));
    in_queue_.assign(m_, 0);
    double max_entry = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      for (std::size_t j = 0; j < n_; ++j) max_entry = std::max(max_entry, d_.d(i, j));
    }
    // Gains below this are rounding noise; requiring more guarantees termination.
    eps_ = 1e-12 * max_entry;
    length_ = exact_length();
  }

  double length() const { return length_; }

  // Descends with every node dirty.
  void optimise_all() {
    for (std::size_t p = 0; p < m_; ++p) push(tour_[p]);
    descend();
  }

  // Iterated local search; keeps the shortest tour seen.
  void perturb(std::size_t rounds, std::uint64_t seed, const StopCondition& stop) {
    if (m_ < 5) return;
    std::vector<std::size_t> best_tour = tour_;
    std::vector<std::size_t> best_pos = pos_;
    double best_length = length_;
    for (std::size_t round = 0; round < rounds; ++round) {
      if (stop.expired()) break;
      Rng rng = Rng::for_item(seed, kKickPurpose, round);
      if (!double_bridge(rng)) continue;
      descend();
      if (length_ < best_length - eps_) {
        length_ = exact_length();  // re-anchor so rounding does not accumulate
        best_length = length_;
        best_tour = tour_;
        best_pos = pos_;
      } else {
        tour_ = best_tour;
        pos_ = best_pos;
        length_ = best_length;
      }
    }
  }

  std::vector<std::size_t> result() const {
    std::vector<std::size_t> order;
    order.reserve(n_);
    // Walk from the start away from the dummy (open), or in tour direction (closed).
    std::size_t p = pos_[start_];
    const bool forward = closed_ || tour_[(p + m_ - 1) % m_] == dummy();
    for (std::size_t k = 0; k < n_; ++k) {
      order.push_back(tour_[p]);
      p = forward ? (p + 1) % m_ : (p + m_ - 1) % m_;
    }
    return order;
  }

 private:
  std::size_t dummy() const { return n_; }
  double dist(std::size_t a, std::size_t b) const {
    return (a >= n_ || b >= n_) ? 0.0 : d_.d(a, b);
  }
  // The dummy-start edge is what makes a cycle an open path from the start: never break it.
  bool fixed(std::size_t a, std::size_t b) const {
    return !closed_ && ((a == dummy() && b == start_) || (b == dummy() && a == start_));
  }
  std::size_t succ(std::size_t v) const { return tour_[pos_[v] + 1 == m_ ? 0 : pos_[v] + 1]; }
  std::size_t pred(std::size_t v) const { return tour_[pos_[v] == 0 ? m_ - 1 : pos_[v] - 1]; }
  std::size_t step(std::size_t v, bool fwd) const { return fwd ? succ(v) : pred(v); }

  double exact_length() const {
    double s = 0.0;
    for (std::size_t p = 0; p < m_; ++p) s += dist(tour_[p], tour_[(p + 1) % m_]);
    return s;
  }

  void build_neighbours(std::size_t k) {
    // Open mode: the dummy heads every real node's list, so "make this node the new end" moves
    // are always candidates; the dummy itself has no list (all its edges cost 0).
    const std::size_t extra = closed_ ? 0 : 1;
    stride_ = k + extra;
    neighbours_.assign(m_ * stride_, 0);
    count_.assign(m_, 0);
    parallel_for(
        n_,
        [&](std::size_t i) {
          std::vector<std::size_t> cand;
          cand.reserve(n_ - 1);
          for (std::size_t j = 0; j < n_; ++j) {
            if (j != i) cand.push_back(j);
          }
          const auto closer = [&](std::size_t a, std::size_t b) {
            const double da = d_.d(i, a);
            const double db = d_.d(i, b);
            return da < db || (da == db && a < b);
          };
          std::partial_sort(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(k), cand.end(),
                            closer);
          std::size_t* out = &neighbours_[i * stride_];
          if (extra) *out++ = dummy();
          std::copy(cand.begin(), cand.begin() + static_cast<std::ptrdiff_t>(k), out);
          count_[i] = stride_;
        },
        16);
  }

  void push(std::size_t v) {
    if (in_queue_[v]) return;
    in_queue_[v] = 1;
    queue_.push_back(v);
  }

  void descend() {
    while (head_ < queue_.size()) {
      const std::size_t a = queue_[head_++];
      in_queue_[a] = 0;
      if (try_two_opt(a) || try_or_opt(a)) push(a);
      // Compact the queue now and then so it does not grow without bound.
      if (head_ > 4096 && head_ * 2 > queue_.size()) {
        queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
        head_ = 0;
      }
    }
    queue_.clear();
    head_ = 0;
  }

  // Reverses the path from node `from` forward to node `to`, or equivalently (as a cycle) the
  // complementary path, whichever is shorter.
  void reverse_path(std::size_t from, std::size_t to) {
    std::size_t i = pos_[from];
    std::size_t j = pos_[to];
    std::size_t len = (j + m_ - i) % m_ + 1;
    if (2 * len > m_) {
      const std::size_t ni = (j + 1) % m_;
      j = (i + m_ - 1) % m_;
      i = ni;
      len = m_ - len;
    }
    for (std::size_t k = 0; k < len / 2; ++k) {
      const std::size_t pi = (i + k) % m_;
      const std::size_t pj = (j + m_ - k) % m_;
      std::swap(tour_[pi], tour_[pj]);
      pos_[tour_[pi]] = pi;
      pos_[tour_[pj]] = pj;
    }
  }

  // Removes edges (a,b) and (c,e), adds (a,c) and (b,e). Requires b and e to follow a and c in
  // the same direction.
  void move2(std::size_t a, std::size_t b, std::size_t c, std::size_t e) {
    if (succ(a) == b) {
      reverse_path(b, c);
    } else {
      reverse_path(a, e);
    }
  }

  bool try_two_opt(std::size_t a) {
    for (const bool fwd : {true, false}) {
      const std::size_t b = step(a, fwd);
      if (fixed(a, b)) continue;
      const double dab = dist(a, b);
      const std::size_t* nb = &neighbours_[a * stride_];
      for (std::size_t k = 0; k < count_[a]; ++k) {
        const std::size_t c = nb[k];
        const double g1 = dab - dist(a, c);
        if (g1 <= eps_) break;
        const std::size_t e = step(c, fwd);
        if (c == b || e == a || fixed(c, e)) continue;
        const double gain = g1 + dist(c, e) - dist(b, e);
        if (gain > eps_) {
          move2(a, b, c, e);
          length_ -= gain;
          push(b);
          push(c);
          push(e);
          return true;
        }
      }
    }
    return false;
  }

  bool try_or_opt(std::size_t a) {
    for (const bool fwd : {true, false}) {
      std::size_t seg[3] = {a, a, a};
      for (std::size_t len = 1; len <= 3; ++len) {
        if (m_ < len + 3) break;
        if (len > 1) seg[len - 1] = step(seg[len - 2], fwd);
        const std::size_t s1 = a;
        const std::size_t s2 = seg[len - 1];
        const std::size_t p = step(s1, !fwd);
        const std::size_t nx = step(s2, fwd);
        if (fixed(p, s1) || fixed(s2, nx)) continue;
        const double g1 = dist(p, s1) + dist(s2, nx) - dist(p, nx);
        if (g1 <= eps_) continue;
        const auto in_seg = [&](std::size_t v) {
          for (std::size_t q = 0; q < len; ++q) {
            if (seg[q] == v) return true;
          }
          return false;
        };
        const std::size_t* nb = &neighbours_[s1 * stride_];
        for (std::size_t k = 0; k < count_[s1]; ++k) {
          const std::size_t c = nb[k];
          const double g2 = g1 - dist(c, s1);
          if (g2 <= eps_) break;
          if (in_seg(c)) continue;
          for (const bool side : {true, false}) {
            const std::size_t e = step(c, side);
            if (in_seg(e) || fixed(c, e)) continue;
            // Orient the target edge as (c2 -> e2) in the segment's direction.
            const bool same = side == fwd;
            const std::size_t c2 = same ? c : e;
            const std::size_t e2 = same ? e : c;
            if (e2 == p) continue;  // degenerate; covered by moving p instead
            const double gain = g2 - dist(s2, e) + dist(c, e);
            if (gain > eps_) {
              // Three reversals: p S M c2 e2 -> p M S e2 (S reversed or kept).
              move2(p, s1, c2, e2);
              if (nx != c2) move2(p, c2, nx, s2);
              // Now p M c2 s2..s1 e2; keep that if it joins c to s1 as intended.
              if (same && len > 1) move2(c2, s2, s1, e2);
              length_ -= gain;
              push(p);
              push(nx);
              push(s2);
              push(c);
              push(e);
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  // Swaps two adjacent short segments at a random place; returns false if it would break the
  // frozen edge (the round is then skipped, deterministically).
  bool double_bridge(Rng& rng) {
    const std::size_t window = std::min<std::size_t>(m_ - 1, 50);
    const std::size_t base = static_cast<std::size_t>(rng.below(m_));
    std::size_t o[3];
    // Three distinct offsets in [1, window], sorted.
    for (;;) {
      for (auto& x : o) x = 1 + static_cast<std::size_t>(rng.below(window));
      std::sort(o, o + 3);
      if (o[0] < o[1] && o[1] < o[2]) break;
    }
    const auto at = [&](std::size_t off) { return tour_[(base + off) % m_]; };
    for (const std::size_t off : o) {
      if (fixed(at(off - 1), at(off))) return false;
    }
    const std::size_t a_end = at(o[0] - 1), b_start = at(o[0]), b_end = at(o[1] - 1),
                      c_start = at(o[1]), c_end = at(o[2] - 1), rest = at(o[2]);
    const double delta = dist(a_end, c_start) + dist(c_end, b_start) + dist(b_end, rest) -
                         dist(a_end, b_start) - dist(b_end, c_start) - dist(c_end, rest);
    std::vector<std::size_t>& buf = scratch_;
    buf.clear();
    for (std::size_t off = o[1]; off < o[2]; ++off) buf.push_back(at(off));
    for (std::size_t off = o[0]; off < o[1]; ++off) buf.push_back(at(off));
    for (std::size_t q = 0; q < buf.size(); ++q) {
      const std::size_t p = (base + o[0] + q) % m_;
      tour_[p] = buf[q];
      pos_[buf[q]] = p;
    }
    length_ += delta;
    for (const std::size_t v : {a_end, b_start, b_end, c_start, c_end, rest}) push(v);
    return true;
  }

  const DistanceMatrix& d_;
  std::size_t n_;
  bool closed_;
  std::size_t m_;
  std::size_t start_;
  std::vector<std::size_t> tour_;
  std::vector<std::size_t> pos_;
  std::vector<std::size_t> neighbours_;
  std::vector<std::size_t> count_;
  std::size_t stride_ = 0;
  std::vector<char> in_queue_;
  std::vector<std::size_t> queue_;
  std::size_t head_ = 0;
  std::vector<std::size_t> scratch_;
  double eps_ = 0.0;
  double length_ = 0.0;
};

void check_permutation(std::size_t n, const std::vector<std::size_t>& order) {
  if (order.size() != n) {
    throw ParameterError(
        "tour", "has " + std::to_string(order.size()) + " nodes, expected " + std::to_string(n));
  }
  std::vector<char> seen(n, 0);
  for (const std::size_t v : order) {
    if (v >= n || seen[v]) {
      throw ParameterError("tour", "node " + std::to_string(v) + " is out of range or repeated");
    }
    seen[v] = 1;
  }
}

}  // namespace

std::vector<std::size_t> improve_tour(const DistanceMatrix& d, std::vector<std::size_t> order,
                                      bool closed, const ImprovementOptions& options) {
  const std::size_t n = d.size();
  check_permutation(n, order);
  // Below 4 nodes every closed tour has the same length; open paths of 3 nodes have two
  // candidates, which local search on the 4-node augmented cycle handles.
  if (n < 3 || (closed && n < 4)) return order;
  const std::size_t k = options.neighbours == 0 ? 1 : options.neighbours;
  LocalSearch search(d, order, closed, k);
  search.optimise_all();
  const std::size_t rounds = options.kicks == ImprovementOptions::kAuto
                                 ? std::max<std::size_t>(200, 20 * n)
                                 : options.kicks;
  search.perturb(rounds, options.seed, options.stop);
  return search.result();
}

}  // namespace sightline

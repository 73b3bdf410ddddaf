#include "io/did_you_mean.hpp"

#include <algorithm>

namespace sightline::io {
namespace {

// Edits (insert, delete, substitute) that turn `a` into `b`.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::optional<std::string> nearest_name(const std::string& name,
                                        const std::vector<std::string>& known) {
  const std::string* nearest = nullptr;
  std::size_t best = 0;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (!nearest || d < best) nearest = &k, best = d;
  }
  if (nearest && best <= std::max<std::size_t>(1, name.size() / 3)) return *nearest;
  return std::nullopt;
}

std::string unknown_name_reason(const std::string& what, const std::string& name,
                                const std::vector<std::string>& known) {
  std::string reason = "unknown " + what + " '" + name + "'";
  if (const auto n = nearest_name(name, known)) reason += " (did you mean '" + *n + "'?)";
  return reason;
}

}  // namespace sightline::io

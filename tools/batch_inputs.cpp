#include "tools/batch_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "core/error.hpp"
#include "io/manifest.hpp"
#include "io/mesh_formats.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_hidden(const fs::path& p) {
  const std::string n = p.filename().string();
  return !n.empty() && n[0] == '.';
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

void add_folder(const fs::path& root, const fs::path& outdir, std::vector<BatchInput>& out) {
  std::error_code ec;
  // Symlinked folders are not followed: a link back up the tree would never end.
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  if (ec) throw InputError(root.string(), "cannot list the folder: " + ec.message());
  for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
    if (ec) break;
    const fs::path& p = it->path();
    const bool dir = it->is_directory(ec);
    if (is_hidden(p) || (dir && same_file(p, outdir))) {
      if (dir) it.disable_recursion_pending();
      continue;
    }
    if (dir || !it->is_regular_file(ec) || !io::is_mesh_file_name(p)) continue;
    BatchInput in;
    in.path = p;
    in.relative = p.lexically_relative(root).generic_string();
    out.push_back(std::move(in));
  }
}

void add_manifest(const fs::path& file, std::vector<BatchInput>& out) {
  io::Manifest m;
  try {
    m = io::read_manifest(file);
  } catch (const InputError& e) {
    // The manifest is part of the command, like its flags: a mistake in it is a usage error.
    throw ParameterError("manifest " + e.file(), e.reason());
  }
  for (const auto& row : m.rows) {
    BatchInput in;
    in.path = row.path;
    in.relative = fs::path(row.path_text).generic_string();
    in.overrides = row.values;
    in.manifest = file;
    in.line = row.line;
    out.push_back(std::move(in));
  }
}

}  // namespace

std::vector<BatchInput> collect_batch_inputs(const std::vector<std::string>& args,
                                             const fs::path& outdir) {
  std::vector<BatchInput> all;
  for (const auto& arg : args) {
    const fs::path p(arg);
    std::error_code ec;
    const auto st = fs::status(p, ec);
    if (!fs::exists(st)) throw ParameterError("INPUT", "'" + arg + "' does not exist");
    if (fs::is_directory(st)) {
      add_folder(p, outdir, all);
    } else if (lower(p.extension().string()) == ".csv") {
      add_manifest(p, all);
    } else {
      BatchInput in;
      in.path = p;
      in.relative = p.filename().string();
      all.push_back(std::move(in));
    }
  }
  std::sort(all.begin(), all.end(), [](const BatchInput& a, const BatchInput& b) {
    if (a.relative != b.relative) return a.relative < b.relative;
    if (a.path != b.path) return a.path < b.path;
    return a.overrides < b.overrides;
  });
  // The same file reached twice (a folder and a file inside it) is planned once.
  all.erase(std::unique(all.begin(), all.end(),
                        [](const BatchInput& a, const BatchInput& b) {
                          return a.relative == b.relative && a.overrides == b.overrides &&
                                 (a.path == b.path || same_file(a.path, b.path));
                        }),
            all.end());
  for (std::size_t i = 0; i < all.size(); ++i) all[i].index = i;
  assign_names(all);
  return all;
}

std::string sanitize_name(const std::string& relative) {
  std::string out;
  std::size_t start = 0;
  while (start <= relative.size()) {
    std::size_t end = relative.find_first_of("/\\", start);
    if (end == std::string::npos) end = relative.size();
    std::string part;
    for (std::size_t i = start; i < end; ++i) {
      const unsigned char c = static_cast<unsigned char>(relative[i]);
      const bool safe = std::isalnum(c) || c == '.' || c == '_' || c == '+' || c == '-';
      part += safe && c < 0x80 ? static_cast<char>(c) : '_';
    }
    // Leading dots would make "..", "." or a hidden folder; leading dashes look like flags.
    part.erase(0, part.find_first_not_of(".-"));
    if (!part.empty()) out += (out.empty() ? "" : "__") + part;
    start = end + 1;
  }
  // Long names stay under file-system limits (255 bytes) with room for "-NNN" suffixes.
  if (out.size() > 120) out = out.substr(out.size() - 120);
  out.erase(0, out.find_first_not_of(".-"));
  return out.empty() ? "input" : out;
}

void assign_names(std::vector<BatchInput>& inputs) {
  std::set<std::string> taken{"summary.csv", "summary.json", "index.html"};
  for (auto& in : inputs) {
    const std::string base = sanitize_name(in.relative);
    std::string name = base;
    for (std::size_t k = 2; taken.count(lower(name)) > 0; ++k) name = base + "-" + std::to_string(k);
    taken.insert(lower(name));
    in.name = name;
  }
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used = 0;
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    s.k = std::stoul(a, &used);
    if (used != a.size()) throw std::invalid_argument("k");
    s.n = std::stoul(b, &used);
    if (used != b.size()) throw std::invalid_argument("n");
  } catch (const std::exception&) {
    throw ParameterError("shard", "expected K/N (e.g. 2/8), got '" + text + "'");
  }
  if (s.n == 0 || s.k == 0 || s.k > s.n) {
    throw ParameterError("shard", "needs 1 <= K <= N, got '" + text + "'");
  }
  return s;
}

}  // namespace sightline::cli

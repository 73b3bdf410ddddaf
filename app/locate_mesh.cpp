#include "app/locate_mesh.hpp"

#include "core/error.hpp"

namespace sightline::app {

std::filesystem::path locate_mesh(const std::string& recorded, const std::filesystem::path& plan_file) {
  namespace fs = std::filesystem;
  const fs::path p(recorded);
  if (p.is_absolute() || fs::exists(p)) return p;
  const fs::path beside = plan_file.parent_path() / p;
  if (fs::exists(beside)) return beside;
  throw InputError(recorded, "mesh of " + plan_file.string() +
                                 " not found (relative to the current folder or to the plan's)");
}

}  // namespace sightline::app

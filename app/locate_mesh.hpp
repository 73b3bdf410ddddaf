#pragma once
// Finding the mesh a stored plan was made from, for commands that read plan.json again.
#include <filesystem>
#include <string>

namespace sightline::app {

// The plan records the mesh as the planning run was given it, usually relative to where that
// run was started; the plan's own folder is the next best guess. Throws InputError when neither
// exists.
std::filesystem::path locate_mesh(const std::string& recorded, const std::filesystem::path& plan_file);

}  // namespace sightline::app

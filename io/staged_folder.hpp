#pragma once
// All-or-nothing output folders. A run writes its files into a fresh hidden folder beside the
// target (`.NAME.staging-XXXXXX`); commit() moves them in only when every file was written, so
// a run that fails (a full disk, a format that cannot be written, an error while drawing)
// leaves the target exactly as it was. Files of an earlier run that the new one did not write
// (by name: `stale`) are removed at the same time, so a folder never holds files of two runs.
// The `last` file (plan.json, the completeness mark) is removed first and moved in last.
//
// A run killed by a signal cannot remove its staging folder. The writer holds an exclusive
// flock on the staging folder for its whole life; the kernel releases it when the process
// dies, however it dies. So the next run into the same target removes every
// `.NAME.staging-*` folder it can lock (its owner is gone) and leaves those it cannot (a run
// still writing). No guess by age or pid: a lock cannot outlive its process.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace sightline::io {

class StagedFolder {
 public:
  // Removes stale staging folders of the target (see above), then creates and locks this
  // run's (and the target's parent). Throws InputError(target) when it cannot.
  explicit StagedFolder(std::filesystem::path target);
  // Removes the staging folder and what is in it (the staged files unless committed), then
  // releases its lock.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }  // write the files here
  const std::filesystem::path& target() const { return target_; }
  // Staging folders of earlier runs into the same target whose owner was gone, removed here.
  const std::vector<std::filesystem::path>& removed_stale_staging() const { return removed_; }

  // Moves every file of dir() into the target (created if missing), holding an flock on the
  // target folder so commits of runs into the same folder never interleave. First, before anything
  // in the target changes: a target entry that is a directory is refused, and one that is a device
  // or FIFO (or a link to one, e.g. /dev/full) is written in place. Then `last` is removed, the
  // others are renamed in, every regular file of the target whose name `stale` accepts and that
  // this run did not write is removed, and `last` is renamed in. Returns the stale files removed.
  // Throws InputError naming the target file.
  std::vector<std::filesystem::path> commit(const std::function<bool(const std::string&)>& stale,
                                            const std::string& last = "");

 private:
  std::filesystem::path target_;
  std::filesystem::path dir_;
  int lock_fd_ = -1;  // the staging folder, open and flocked while this run writes into it
  std::vector<std::filesystem::path> removed_;
  bool committed_ = false;
};

// The files `sightline plan` writes into its folder, and the mission files `export` (or
// `plan --export`) adds: a stale copy of any of them beside a new plan is removed.
bool is_plan_folder_file(const std::string& name);
// The mission files `export` writes (mission.plan, mission_02.kml, sorties.json, ...).
bool is_mission_file(const std::string& name);

}  // namespace sightline::io

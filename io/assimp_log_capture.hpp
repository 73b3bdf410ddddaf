#pragma once
// Captures assimp's log while it is in scope, instead of letting it reach stdout or a log file.
// Assimp has one process-global logger, so only one capture may be alive at a time; callers
// serialise (load_mesh holds a mutex for the whole import).
#include <cstddef>
#include <string>
#include <vector>

namespace sightline::io {

class AssimpLogCapture {
 public:
  AssimpLogCapture();   // installs a collecting logger
  ~AssimpLogCapture();  // restores assimp's silent null logger
  AssimpLogCapture(const AssimpLogCapture&) = delete;
  AssimpLogCapture& operator=(const AssimpLogCapture&) = delete;

  // Distinct warning and error messages, in order of first appearance, at most `limit`,
  // followed by a note counting the rest.
  std::vector<std::string> messages(std::size_t limit = 10) const;

 private:
  std::vector<std::string> messages_;
  std::size_t repeated_ = 0;
  friend class CollectingLogger;
};

}  // namespace sightline::io

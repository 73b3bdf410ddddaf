#include "io/assimp_log_capture.hpp"

#include <algorithm>
#include <assimp/DefaultLogger.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/Logger.hpp>

namespace sightline::io {

// Forwards warnings and errors into the capture; debug and info chatter is discarded.
class CollectingLogger : public Assimp::Logger {
 public:
  explicit CollectingLogger(AssimpLogCapture* sink) : Assimp::Logger(NORMAL), sink_(sink) {}

  bool attachStream(Assimp::LogStream* stream, unsigned int) override {
    delete stream;  // we own nothing but the capture; streams are refused
    return false;
  }
  bool detachStream(Assimp::LogStream*, unsigned int) override { return false; }

 protected:
  void OnDebug(const char*) override {}
  void OnVerboseDebug(const char*) override {}
  void OnInfo(const char*) override {}
  void OnWarn(const char* message) override { add(message); }
  void OnError(const char* message) override { add(message); }

 private:
  void add(const char* message) {
    std::string text = message ? message : "";
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    auto& list = sink_->messages_;
    if (std::find(list.begin(), list.end(), text) != list.end()) {
      ++sink_->repeated_;
      return;
    }
    list.push_back(std::move(text));
  }
  AssimpLogCapture* sink_;
};

AssimpLogCapture::AssimpLogCapture() {
  // set() takes ownership and deletes the previous non-null logger.
  Assimp::DefaultLogger::set(new CollectingLogger(this));
}

AssimpLogCapture::~AssimpLogCapture() { Assimp::DefaultLogger::set(nullptr); }

std::vector<std::string> AssimpLogCapture::messages(std::size_t limit) const {
  std::vector<std::string> out;
  const std::size_t n = std::min(limit, messages_.size());
  for (std::size_t i = 0; i < n; ++i) out.push_back("assimp: " + messages_[i]);
  const std::size_t rest = messages_.size() - n + repeated_;
  if (rest > 0) out.push_back("assimp: (" + std::to_string(rest) + " further or repeated messages)");
  return out;
}

}  // namespace sightline::io

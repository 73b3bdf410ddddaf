#include "render/gl_module.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "render/render_error.hpp"

namespace sightline::render {
namespace fs = std::filesystem;
namespace {

std::atomic<bool> loaded{false};

// The folder of the shared object this function is linked into (the Python module), when it is
// not the executable itself: glibc names the executable by its argv[0], which a PATH lookup or
// the batch's children ("sightline" run through /proc/self/exe) leave relative.
fs::path own_folder() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<const void*>(&own_folder), &info) == 0 || !info.dli_fname) {
    return {};
  }
  std::error_code ec;
  const fs::path self = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path() : self.parent_path();
}

fs::path executable_folder() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path();
}

std::vector<fs::path> candidates() {
  std::vector<fs::path> out;
  if (const char* env = std::getenv("SIGHTLINE_RENDER_MODULE"); env && *env) {
    out.emplace_back(env);  // an explicit choice: nothing else is tried
    return out;
  }
  for (const fs::path& here : {executable_folder(), own_folder()}) {
    if (!here.empty()) out.push_back(here / gl::kModuleFileName);
  }
#ifdef SIGHTLINE_GL_MODULE_BUILD_DIR
  out.push_back(fs::path(SIGHTLINE_GL_MODULE_BUILD_DIR) / gl::kModuleFileName);
#endif
  return out;
}

gl::CreateBackend load() {
  std::string tried;
  for (const fs::path& file : candidates()) {
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      tried += (tried.empty() ? "" : ", ") + file.string();
      continue;
    }
    // RTLD_LOCAL: GL's symbols stay inside the module.
    void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      throw RenderError("the off-screen renderer " + file.string() +
                        " does not load: " + (why ? why : "unknown reason") +
                        " (it needs Mesa's OSMesa, Debian libosmesa6; or run without pictures, "
                        "e.g. --no-render)");
    }
    auto create = reinterpret_cast<gl::CreateBackend>(::dlsym(handle, gl::kCreateBackendSymbol));
    if (!create) {
      throw RenderError("the off-screen renderer " + file.string() + " has no entry point " +
                        gl::kCreateBackendSymbol + " (a module of another version?)");
    }
    loaded = true;
    return create;
  }
  throw RenderError(std::string("the off-screen renderer module ") + gl::kModuleFileName +
                    " is not installed (looked for " + tried +
                    "; SIGHTLINE_RENDER_MODULE names it elsewhere; or run without pictures, "
                    "e.g. --no-render)");
}

}  // namespace

std::unique_ptr<gl::GlBackend> create_gl_backend() {
  // Loaded once; a failure is reported again to each caller (and retried: the module may have
  // been installed since).
  static std::mutex mutex;
  static gl::CreateBackend create = nullptr;
  {
    std::lock_guard lock(mutex);
    if (!create) create = load();
  }
  char error[1024] = {};
  gl::GlBackend* backend = create(error, sizeof error);
  if (!backend) throw RenderError(error[0] ? error : "the OpenGL backend could not start");
  return std::unique_ptr<gl::GlBackend>(backend);
}

bool gl_module_loaded() {
  return loaded;
}

}  // namespace sightline::render

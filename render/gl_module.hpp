#pragma once
// Loads the renderer's OpenGL backend (render/gl_backend.hpp) from its module on first use, once
// per process, and never unloads it (Mesa keeps threads and state that outlive a context).
//
// The module file (gl::kModuleFileName) is looked for, in this order: the file named by the
// environment variable SIGHTLINE_RENDER_MODULE; beside the executable (`sightline`); beside the
// shared object that holds this code (the Python module); the build tree's output folder.
#include <memory>

#include "render/gl_backend.hpp"

namespace sightline::render {

// A new backend with its own context. Throws RenderError saying which file is missing or why
// it does not load (e.g. libOSMesa not installed) or why the context cannot be made.
std::unique_ptr<gl::GlBackend> create_gl_backend();

// True once the module has been loaded into this process.
bool gl_module_loaded();

}  // namespace sightline::render

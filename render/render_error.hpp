#pragma once
// The error the renderer throws when drawing itself fails (no OpenGL context, a shader that does
// not compile, a framebuffer the driver refuses). Bad caller input is a ParameterError instead.
#include "core/error.hpp"

namespace sightline::render {

class RenderError : public Error {
 public:
  using Error::Error;
};

}  // namespace sightline::render

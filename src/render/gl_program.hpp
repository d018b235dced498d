#pragma once
/// \file gl_program.hpp
/// OpenGL plumbing of the renderer (internal to sph_render): the OSMesa core-profile
/// context, GLSL programs compiled from the files of the shader folder, and error checks.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
// OSMesa's libOSMesa exports the whole GL API (core 3.3 included), so the prototypes of
// <GL/glext.h> link directly; no loader and no window system are involved.
#include <GL/gl.h>
#include <GL/glext.h>

#include <filesystem>
#include <string>
#include <vector>

namespace sph::render::detail {

/// Owns an OSMesa context, so that it is destroyed even when the renderer's constructor
/// throws (a shader that does not compile); GL objects still alive go with it.
struct OwnedContext {
  OSMesaContext context = nullptr;
  OwnedContext() = default;
  OwnedContext(const OwnedContext&) = delete;
  OwnedContext& operator=(const OwnedContext&) = delete;
  ~OwnedContext();
};

/// A new OpenGL 3.3 core-profile context with an RGBA buffer and no depth, stencil or
/// accumulation bits. Throws std::runtime_error if OSMesa cannot make one.
OSMesaContext create_core_context();

/// Throws std::runtime_error "OpenGL error 0x.... in `where`" if GL has an error pending.
void check_gl(const char* where);

/// A linked program of the vertex shader `vertex` and the fragment shader made of the files
/// `fragment` (in order), all in folder `dir` and written without a #version line. Throws
/// std::runtime_error with the compiler's or linker's log, or if a file cannot be read.
GLuint link_program(const std::filesystem::path& dir, const std::string& vertex,
                    const std::vector<std::string>& fragment);

}  // namespace sph::render::detail

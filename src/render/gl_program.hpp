#pragma once
/// \file gl_program.hpp
/// OpenGL plumbing of the renderer (internal to sph_render): the headless core-profile
/// context (OSMesa, or EGL without a surface: chosen at build time, see SPH_GL in
/// src/render/CMakeLists.txt), GLSL programs compiled from the files of the shader folder,
/// and error checks.

#define GL_GLEXT_PROTOTYPES 1
// libOSMesa, or with EGL glvnd's libOpenGL, exports the whole GL API (core 3.3 included),
// so the prototypes of <GL/glext.h> link directly; no loader and no window system.
#include <GL/gl.h>
#include <GL/glext.h>

#include <filesystem>
#include <string>
#include <vector>

namespace sph::render::detail {

/// "osmesa" or "egl": the context this build creates.
const char* gl_backend();

/// Owns a headless OpenGL 3.3 core-profile context, so that it is destroyed even when the
/// renderer's constructor throws (a shader that does not compile); GL objects still alive
/// go with it. Drawing goes to framebuffer objects: the context has no usable default
/// framebuffer (OSMesa: a 16 x 16 buffer; EGL: none, EGL_MESA_platform_surfaceless or
/// EGL_KHR_surfaceless_context on the default display).
class OwnedContext {
 public:
  OwnedContext() = default;
  OwnedContext(const OwnedContext&) = delete;
  OwnedContext& operator=(const OwnedContext&) = delete;
  ~OwnedContext();

  /// Creates the context, RGBA without depth, stencil or accumulation bits. Throws
  /// std::runtime_error saying why if none can be made.
  void create();
  bool valid() const { return context_ != nullptr; }
  /// Makes the context current on the calling thread; false if that failed.
  bool make_current() noexcept;

 private:
  void* context_ = nullptr;            ///< OSMesaContext or EGLContext
  void* display_ = nullptr;            ///< EGLDisplay (EGL only)
  std::vector<unsigned char> buffer_;  ///< OSMesa's default framebuffer
};

/// Throws std::runtime_error "OpenGL error 0x.... in `where`" if GL has an error pending.
void check_gl(const char* where);

/// A linked program of the vertex shader `vertex` and the fragment shader made of the files
/// `fragment` (in order), all in folder `dir` and written without a #version line. Throws
/// std::runtime_error with the compiler's or linker's log, or if a file cannot be read.
GLuint link_program(const std::filesystem::path& dir, const std::string& vertex,
                    const std::vector<std::string>& fragment);

}  // namespace sph::render::detail

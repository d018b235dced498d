#include "render/gl_program.hpp"

#ifdef SPH_GL_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#else
#include <GL/osmesa.h>
#endif

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sph::render::detail {

namespace {

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read shader " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Throws std::runtime_error "`what`:" and the info log, deleting `object`, unless its
/// `status` (GL_COMPILE_STATUS of a shader, GL_LINK_STATUS of a program) is GL_TRUE. The
/// functions are the shader's (glGetShaderiv, ...) or the program's forms.
template <typename GetParameter, typename GetLog, typename Delete>
void require_status(GLuint object, GLenum status, GetParameter get_parameter, GetLog get_log,
                    Delete destroy, const std::string& what) {
  GLint ok = GL_FALSE;
  get_parameter(object, status, &ok);
  if (ok == GL_TRUE) return;
  GLint length = 0;
  get_parameter(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  get_log(object, length, nullptr, log.data());
  destroy(object);
  throw std::runtime_error(what + ":\n" + log);
}

GLuint compile_stage(GLenum stage, const std::vector<std::filesystem::path>& files) {
  // Every file is a fragment without a #version line; one header serves them all.
  std::string source = "#version 330 core\n";
  for (const auto& file : files)
    source += "#line 1\n" + read_text_file(file) + "\n";
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  require_status(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader,
                 "shader " + files.back().string() + " does not compile");
  return shader;
}

}  // namespace

#ifdef SPH_GL_EGL

const char* gl_backend() {
  return "egl";
}

namespace {

std::string egl_failure(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string(what) + " failed (EGL error " + code + ")";
}

/// Mesa's surfaceless platform where the client offers it (no GPU, no window system),
/// else the default display.
EGLDisplay headless_display() {
  const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (extensions && std::strstr(extensions, "EGL_MESA_platform_surfaceless")) {
    const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display) {
      EGLDisplay display =
          get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (display != EGL_NO_DISPLAY) return display;
    }
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

}  // namespace

OwnedContext::~OwnedContext() {
  if (!context_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, static_cast<EGLContext>(context_));
  // The display stays initialised: EGL counts no references, and another renderer of the
  // process may still use it.
}

void OwnedContext::create() {
  EGLDisplay display = headless_display();
  if (display == EGL_NO_DISPLAY) throw std::runtime_error(egl_failure("eglGetDisplay"));
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    throw std::runtime_error(egl_failure("eglInitialize (no headless EGL display)"));
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error(egl_failure("eglBindAPI(OpenGL)"));
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, config_attributes, &config, 1, &configs) || configs < 1) {
    config = nullptr;  // EGL_KHR_no_config_context
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                       3,
                                       EGL_CONTEXT_MINOR_VERSION,
                                       3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) {
    throw std::runtime_error(egl_failure("eglCreateContext: no OpenGL 3.3 core context"));
  }
  display_ = display;
  context_ = context;
}

bool OwnedContext::make_current() noexcept {
  return eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE,
                        static_cast<EGLContext>(context_)) == EGL_TRUE;
}

#else

const char* gl_backend() {
  return "osmesa";
}

OwnedContext::~OwnedContext() {
  if (!context_) return;
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OwnedContext::create() {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context) {
    throw std::runtime_error(
        "OSMesaCreateContextAttribs failed: no OpenGL 3.3 core context "
        "(libosmesa6 with llvmpipe is needed)");
  }
  context_ = context;
  buffer_.assign(16 * 16 * 4, 0);
}

bool OwnedContext::make_current() noexcept {
  return OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                           16, 16) == GL_TRUE;
}

#endif

void check_gl(const char* where) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", error);
    throw std::runtime_error(std::string("OpenGL error ") + code + " in " + where);
  }
}

GLuint link_program(const std::filesystem::path& dir, const std::string& vertex,
                    const std::vector<std::string>& fragment) {
  std::vector<std::filesystem::path> fragment_files;
  for (const auto& name : fragment)
    fragment_files.push_back(dir / name);
  const GLuint vs = compile_stage(GL_VERTEX_SHADER, {dir / vertex});
  const GLuint fs = compile_stage(GL_FRAGMENT_SHADER, fragment_files);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  require_status(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram,
                 "shader program " + vertex + " does not link");
  return program;
}

}  // namespace sph::render::detail

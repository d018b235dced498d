#include "render/gl_program.hpp"

#include <algorithm>
#include <cstdio>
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

OwnedContext::~OwnedContext() {
  if (!context) return;
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(context);
}

OSMesaContext create_core_context() {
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
  return context;
}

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

#include "render/gl.h"

#include <vector>

namespace folio::render {

bool hasGlExtension(std::string_view name) {
  const auto* list = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
  if (!list) return false;
  std::string_view all(list);
  for (std::size_t pos = 0; pos < all.size();) {
    std::size_t end = all.find(' ', pos);
    if (end == std::string_view::npos) end = all.size();
    if (all.substr(pos, end - pos) == name) return true;
    pos = end + 1;
  }
  return false;
}

namespace {

std::string infoLog(GLuint object, bool program) {
  GLint len = 0;
  program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &len)
          : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(std::size_t(len > 1 ? len : 1), '\0');
  program ? glGetProgramInfoLog(object, len, nullptr, log.data())
          : glGetShaderInfoLog(object, len, nullptr, log.data());
  return std::string(log.data());
}

GLuint compile(const char* name, GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(s, false);
    glDeleteShader(s);
    throw RenderError(std::string("shader '") + name + "' (" +
                      (type == GL_VERTEX_SHADER ? "vertex" : "fragment") + ") does not compile: " + log);
  }
  return s;
}

}  // namespace

GLuint buildProgram(const char* name, const char* vertex_src, const char* fragment_src,
                    const char* const* attributes) {
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex_src);
  const GLuint fs = compile(name, GL_FRAGMENT_SHADER, fragment_src);
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  for (GLuint i = 0; attributes && attributes[i]; ++i) glBindAttribLocation(p, i, attributes[i]);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(p, true);
    glDeleteProgram(p);
    throw RenderError(std::string("program '") + name + "' does not link: " + log);
  }
  return p;
}

}  // namespace folio::render

#pragma once
// GLES2 access for the renderer: the headers, shader/program building and extension queries.
// Every GL call of folio_render runs on the thread whose context is current (the display's).
#include <GLES2/gl2.h>
#include <GLES2/gl2ext.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace folio::render {

// A GL set-up failure (a shader that does not compile, an incomplete framebuffer). The message
// holds the compiler log; tools print it and exit 2.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// True when the current context's GL_EXTENSIONS lists `name` exactly.
bool hasGlExtension(std::string_view name);

// Compiles and links a program; attributes are bound to locations 0, 1, 2, ... in the order
// given (nullptr-terminated). `name` goes into error messages.
GLuint buildProgram(const char* name, const char* vertex_src, const char* fragment_src,
                    const char* const* attributes);

}  // namespace folio::render

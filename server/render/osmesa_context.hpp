#pragma once
// An off-screen OpenGL context (OSMesa: software rendering, no display, no GPU), current on the
// thread that created it. MuJoCo renders into its own off-screen framebuffer; the small default
// buffer here only has to exist.

#include <vector>

#include <GL/osmesa.h>

namespace porthos::render {

class OsMesaContext {
 public:
  OsMesaContext();  // throws std::runtime_error when no context can be made
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void make_current();

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace porthos::render

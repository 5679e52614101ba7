#include "render/osmesa_context.hpp"

#include <stdexcept>

namespace porthos::render {

namespace {
constexpr int kDefaultBufferSize = 64;
}

OsMesaContext::OsMesaContext() : buffer_(kDefaultBufferSize * kDefaultBufferSize * 4) {
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (context_ == nullptr) throw std::runtime_error("OSMesa: cannot create a context");
  make_current();
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kDefaultBufferSize,
                         kDefaultBufferSize)) {
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
}

}  // namespace porthos::render

// A GPU buffer (immutable storage, updatable), bound as a shader storage buffer. Sizes are
// checked against GL_MAX_SHADER_STORAGE_BLOCK_SIZE: a buffer too large is refused with a
// message naming the limit rather than rendering a silently black image. A TexelView
// shows a buffer to shaders as a buffer texture as well (texelFetch).
#pragma once
#include <epoxy/gl.h>

#include <cstddef>
#include <string>
#include <vector>

#include "gpu/context.h"

namespace ot::gpu {

class Buffer {
public:
  Buffer() = default;
  Buffer(std::string name, std::size_t bytes, const void* data, const GlInfo& info);
  template <class T>
  Buffer(std::string name, const std::vector<T>& data, const GlInfo& info)
      : Buffer(std::move(name), data.size() * sizeof(T), data.data(), info) {}
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  void upload(const void* data, std::size_t bytes, std::size_t offset = 0);
  void download(void* data, std::size_t bytes, std::size_t offset = 0) const;
  void clear();                         // all bytes zero
  void copy_from(const Buffer& other);  // other's first bytes() bytes, on the GPU (after shader writes)
  void bind(GLuint binding) const { glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, id_); }
  void bind_uniform(GLuint binding) const { glBindBufferBase(GL_UNIFORM_BUFFER, binding, id_); }
  GLuint id() const { return id_; }
  std::size_t bytes() const { return bytes_; }  // as asked for (the allocation is at least 16)

private:
  GLuint id_ = 0;
  std::size_t bytes_ = 0;
  std::string name_;
};

// A buffer texture over a Buffer's storage: format GL_R32UI, GL_RG32UI or GL_RGBA32UI.
// The driver silently clamps a view to GL_MAX_TEXTURE_BUFFER_SIZE texels, so callers
// check texels() against that limit before reading through one.
class TexelView {
public:
  TexelView() = default;
  TexelView(const Buffer& buffer, GLenum format);
  ~TexelView();
  TexelView(TexelView&& other) noexcept;
  TexelView& operator=(TexelView&& other) noexcept;
  TexelView(const TexelView&) = delete;
  TexelView& operator=(const TexelView&) = delete;

  void bind(GLuint unit) const { glBindTextureUnit(unit, id_); }
  std::size_t texels() const { return texels_; }  // of the buffer's bytes as asked for

private:
  GLuint id_ = 0;
  std::size_t texels_ = 0;
};

}  // namespace ot::gpu

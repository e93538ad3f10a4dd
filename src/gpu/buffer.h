// A GPU buffer (immutable storage, updatable), bound as a shader storage buffer. Sizes are
// checked against GL_MAX_SHADER_STORAGE_BLOCK_SIZE: a buffer too large is refused with a
// message naming the limit rather than rendering a silently black image.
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
  void clear();  // all bytes zero
  void bind(GLuint binding) const { glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, id_); }
  GLuint id() const { return id_; }
  std::size_t bytes() const { return bytes_; }  // as asked for (the allocation is at least 16)

private:
  GLuint id_ = 0;
  std::size_t bytes_ = 0;
  std::string name_;
};

}  // namespace ot::gpu

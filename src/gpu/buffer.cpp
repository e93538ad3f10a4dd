#include "gpu/buffer.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"

namespace ot::gpu {
namespace {

// What to change when a buffer does not fit, by the buffer's name.
std::string remedy(const std::string& name) {
  if (name == "octree-node") return "a coarser octree (a larger --octree-leaf or a smaller --octree-depth)";
  if (name == "BVH-node") return "a smaller scene or a larger --bvh-leaf";
  if (name == "ray" || name == "hit") return "fewer rays (raycast --count, or a smaller image)";
  if (name == "accumulation" || name == "pass-start" || name == "object-id" || name == "kept image")
    return "a smaller image";
  return "a smaller scene";
}

}  // namespace

Buffer::Buffer(std::string name, std::size_t bytes, const void* data, const GlInfo& info)
    : bytes_(bytes), name_(std::move(name)) {
  if (info.max_ssbo_bytes > 0 && bytes > static_cast<std::size_t>(info.max_ssbo_bytes)) {
    throw Error(
        fmt::format("the {} buffer needs {:.1f} MiB, more than this GPU's GL_MAX_SHADER_STORAGE_BLOCK_SIZE "
                    "of {:.1f} MiB ({}); it takes {}",
                    name_, bytes / 1048576.0, info.max_ssbo_bytes / 1048576.0, info.renderer, remedy(name_)));
  }
  glGetError();
  glCreateBuffers(1, &id_);
  std::size_t allocated = std::max<std::size_t>(bytes, 16);
  std::vector<char> zeros;
  if (!data || bytes < allocated) {
    zeros.assign(allocated, 0);
    if (data) std::copy_n(static_cast<const char*>(data), bytes, zeros.data());
    data = zeros.data();
  }
  glNamedBufferStorage(id_, static_cast<GLsizeiptr>(allocated), data, GL_DYNAMIC_STORAGE_BIT);
  GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    glDeleteBuffers(1, &id_);
    id_ = 0;
    throw Error(fmt::format("could not allocate the {} buffer of {:.1f} MiB on the GPU ({})", name_, bytes / 1048576.0,
                            e == GL_OUT_OF_MEMORY ? "out of memory" : fmt::format("GL error 0x{:x}", e)));
  }
}

Buffer::~Buffer() {
  if (id_) glDeleteBuffers(1, &id_);
}

Buffer::Buffer(Buffer&& other) noexcept : id_(other.id_), bytes_(other.bytes_), name_(std::move(other.name_)) {
  other.id_ = 0;
  other.bytes_ = 0;
}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  std::swap(id_, other.id_);
  std::swap(bytes_, other.bytes_);
  std::swap(name_, other.name_);
  return *this;
}

void Buffer::upload(const void* data, std::size_t bytes, std::size_t offset) {
  glNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

void Buffer::download(void* data, std::size_t bytes, std::size_t offset) const {
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  glGetNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

void Buffer::clear() {
  const std::uint32_t zero = 0;
  glClearNamedBufferData(id_, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
}

void Buffer::copy_from(const Buffer& other) {
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
  glCopyNamedBufferSubData(other.id_, id_, 0, 0, static_cast<GLsizeiptr>(std::min(bytes_, other.bytes_)));
}

namespace {

std::size_t texel_bytes(GLenum format) {
  switch (format) {
    case GL_R32UI:
      return 4;
    case GL_RG32UI:
      return 8;
    case GL_RGBA32UI:
      return 16;
    default:
      throw Error(fmt::format("unsupported buffer-texture format 0x{:x}", format));
  }
}

}  // namespace

TexelView::TexelView(const Buffer& buffer, GLenum format) : texels_(buffer.bytes() / texel_bytes(format)) {
  glCreateTextures(GL_TEXTURE_BUFFER, 1, &id_);
  glTextureBuffer(id_, format, buffer.id());
}

TexelView::~TexelView() {
  if (id_) glDeleteTextures(1, &id_);
}

TexelView::TexelView(TexelView&& other) noexcept : id_(other.id_), texels_(other.texels_) {
  other.id_ = 0;
  other.texels_ = 0;
}

TexelView& TexelView::operator=(TexelView&& other) noexcept {
  std::swap(id_, other.id_);
  std::swap(texels_, other.texels_);
  return *this;
}

}  // namespace ot::gpu

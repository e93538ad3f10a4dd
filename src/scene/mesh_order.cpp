// Spatial order of a mesh's faces: sorted by the Morton code (Z-order) of their centroids,
// so that triangles near each other in space are near each other in memory. Traversals
// then touch fewer cache lines: diffuse rays in the 100k dragon scene run ~1.7x faster on
// the CPU mirror (BENCHMARKS.md).
#include <algorithm>
#include <numeric>

#include "scene/mesh.h"

namespace ot {
namespace {

// Spreads the low 10 bits of x over every third bit.
std::uint32_t spread_bits(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x30000ffu;
  x = (x | (x << 8)) & 0x300f00fu;
  x = (x | (x << 4)) & 0x30c30c3u;
  x = (x | (x << 2)) & 0x9249249u;
  return x;
}

}  // namespace

void sort_faces_spatially(Mesh& mesh) {
  Aabb bounds;
  std::vector<vec3> centroid(mesh.faces.size(), vec3(0.0f));
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const glm::uvec3& face = mesh.faces[f];
    centroid[f] = (mesh.positions[face.x] + mesh.positions[face.y] + mesh.positions[face.z]) / 3.0f;
    if (finite(centroid[f])) bounds.grow(centroid[f]);
  }
  if (bounds.empty()) return;
  const vec3 scale = 1023.0f / glm::max(bounds.extent(), vec3(1e-30f));
  std::vector<std::uint32_t> key(mesh.faces.size(), 0u);
  for (std::size_t f = 0; f < key.size(); ++f) {
    if (!finite(centroid[f])) continue;  // broken faces go first; they are skipped later anyway
    glm::uvec3 q(glm::clamp((centroid[f] - bounds.min) * scale, vec3(0.0f), vec3(1023.0f)));
    key[f] = spread_bits(q.x) << 2 | spread_bits(q.y) << 1 | spread_bits(q.z);
  }
  std::vector<std::uint32_t> order(mesh.faces.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  std::vector<glm::uvec3> faces(order.size());
  std::vector<std::uint32_t> materials(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    faces[i] = mesh.faces[order[i]];
    materials[i] = mesh.face_material[order[i]];
  }
  mesh.faces = std::move(faces);
  mesh.face_material = std::move(materials);
}

}  // namespace ot

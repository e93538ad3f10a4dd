#include "viewer/object_edit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace ot::viewer {

vec3 clamp_scale(vec3 wanted, vec3 start) {
  vec3 out;
  for (int i = 0; i < 3; ++i) {
    const float lo = std::min(kMinScale, std::abs(start[i])), hi = std::max(kMaxScale, std::abs(start[i]));
    out[i] = std::copysign(std::clamp(std::abs(wanted[i]), lo, hi), wanted[i]);
  }
  return out;
}

vec3 local_center(const Object& o) {
  switch (o.kind) {
    case Object::Kind::Sphere:
      return o.center;
    case Object::Kind::Quad:
      return o.origin + 0.5f * (o.edge_u + o.edge_v);
    case Object::Kind::Mesh: {
      Aabb b;
      if (o.mesh) {
        for (const vec3& p : o.mesh->positions) {
          if (finite(p)) b.grow(p);
        }
      }
      return b.empty() ? vec3(0.0f) : b.center();
    }
  }
  return vec3(0.0f);
}

vec3 world_center(const Object& o, const Transform& t) { return vec3(t.matrix() * vec4(local_center(o), 1.0f)); }

Transform keep_point(const Transform& current, Transform wanted, vec3 local) {
  const vec3 before = vec3(current.matrix() * vec4(local, 1.0f));
  const vec3 after = vec3(wanted.matrix() * vec4(local, 1.0f));
  wanted.translate += before - after;
  return wanted;
}

std::optional<vec3> hit_plane(const gpu::RayQuery& ray, vec3 point, vec3 normal) {
  const float denom = glm::dot(ray.dir, normal);
  if (std::abs(denom) < 1e-8f) return std::nullopt;
  const float t = glm::dot(point - ray.origin, normal) / denom;
  if (!(t > 0.0f) || !std::isfinite(t)) return std::nullopt;
  return ray.origin + t * ray.dir;
}

Transform place_center(const Object& o, const Transform& t, vec3 position) {
  Transform moved = t;
  moved.translate += position - world_center(o, t);
  return moved;
}

std::vector<std::uint32_t> object_materials(const Scene& scene, std::size_t object) {
  const Object& o = scene.objects[object];
  std::vector<std::uint32_t> used;
  if (o.kind != Object::Kind::Mesh || o.material != kNoMaterial) {
    used.push_back(o.material);
  } else if (o.mesh) {
    for (std::uint32_t m : o.mesh->face_material) used.push_back(o.mesh_material_base + m);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
  }
  std::erase_if(used, [&](std::uint32_t m) { return m >= scene.materials.size(); });
  return used;
}

bool is_light(const Scene& scene, const std::vector<Material>& materials, std::size_t object) {
  for (std::uint32_t m : object_materials(scene, object)) {
    if (m < materials.size() && materials[m].emissive()) return true;
  }
  return false;
}

std::string object_label(const Scene& scene, std::size_t object) {
  const Object& o = scene.objects[object];
  const char* kind = o.kind == Object::Kind::Sphere ? "sphere" : o.kind == Object::Kind::Quad ? "quad" : "mesh";
  if (o.kind == Object::Kind::Mesh) return fmt::format("{}: {} {}", object, kind, o.name);
  return fmt::format("{}: {}", object, kind);
}

}  // namespace ot::viewer

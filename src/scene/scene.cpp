#include "scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace ot {

mat4 Transform::matrix() const {
  mat4 m = glm::translate(mat4(1.0f), translate);
  m = glm::rotate(m, glm::radians(rotate_deg.z), vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotate_deg.y), vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotate_deg.x), vec3(1, 0, 0));
  return glm::scale(m, scale);
}

bool Object::mirrored() const { return glm::determinant(mat3(transform.matrix())) < 0.0f; }

std::uint32_t Scene::triangle_count(std::size_t object) const {
  std::size_t end = object + 1 < objects.size() ? object_first_triangle_[object + 1] : triangles_.size();
  return static_cast<std::uint32_t>(end - object_first_triangle_[object]);
}

void Scene::build_world() {
  triangles_.clear();
  spheres_.clear();
  object_first_triangle_.clear();
  object_first_sphere_.clear();
  for (std::size_t i = 0; i < objects.size(); ++i) append_world(i);
}

void Scene::append_world(std::size_t object) {
  const Object& o = objects[object];
  object_first_triangle_.push_back(static_cast<std::uint32_t>(triangles_.size()));
  object_first_sphere_.push_back(static_cast<std::uint32_t>(spheres_.size()));
  if (o.kind == Object::Kind::Sphere) spheres_.emplace_back();
  if (o.kind == Object::Kind::Quad) triangles_.resize(triangles_.size() + 2);
  if (o.kind == Object::Kind::Mesh) triangles_.resize(triangles_.size() + o.mesh->faces.size());
  write_world(object, object_first_triangle_.back(), object_first_sphere_.back());
}

void Scene::set_transform(std::size_t object, const Transform& t) {
  objects.at(object).transform = t;
  write_world(object, object_first_triangle_[object], object_first_sphere_[object]);
}

void Scene::write_world(std::size_t object, std::uint32_t first_triangle, std::uint32_t first_sphere) {
  const Object& o = objects[object];
  const mat4 m = o.transform.matrix();
  const mat3 normal_matrix = glm::transpose(glm::inverse(mat3(m)));
  auto point = [&m](vec3 p) { return vec3(m * vec4(p, 1.0f)); };
  const auto id = static_cast<std::uint32_t>(object);
  // A mirroring transform (an odd number of negative scales) would turn the winding, and
  // with it the emitting front side, inside out: its triangles are wound the other way.
  const bool mirrored = glm::determinant(mat3(m)) < 0.0f;
  if (o.kind == Object::Kind::Sphere) {
    vec3 s = glm::abs(o.transform.scale);
    spheres_[first_sphere] = {point(o.center), o.radius * max_component(s), o.material, id};
    return;
  }
  if (o.kind == Object::Kind::Quad) {
    vec3 p0 = point(o.origin), pu = point(o.origin + o.edge_u), puv = point(o.origin + o.edge_u + o.edge_v),
         pv = point(o.origin + o.edge_v);
    if (mirrored) std::swap(pu, pv);
    triangles_[first_triangle] = {{p0, pu, puv}, {}, false, o.material, id};
    triangles_[first_triangle + 1] = {{p0, puv, pv}, {}, false, o.material, id};
    return;
  }
  const Mesh& mesh = *o.mesh;
  const bool has_normals = !mesh.normals.empty();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    WorldTriangle& t = triangles_[first_triangle + f];
    for (int k = 0; k < 3; ++k) {
      std::uint32_t v = mesh.faces[f][mesh_corner(mirrored, k)];
      t.p[k] = point(mesh.positions[v]);
      // A zero or broken normal stays zero: that triangle is shaded flat (gpu_scene.cpp).
      vec3 n = has_normals ? normal_matrix * mesh.normals[v] : vec3(0.0f);
      float len = glm::length(n);
      t.n[k] = len > 0.0f && std::isfinite(len) ? n / len : vec3(0.0f);
    }
    t.vertex_normals = has_normals;
    t.material = o.material != kNoMaterial ? o.material : o.mesh_material_base + mesh.face_material[f];
    t.object = id;
  }
}

Aabb Scene::bounds() const {
  Aabb b;
  for (const WorldTriangle& t : triangles_) {
    for (const vec3& p : t.p) {
      if (finite(p)) b.grow(p);
    }
  }
  for (const WorldSphere& s : spheres_) {
    b.grow(s.center - vec3(s.radius));
    b.grow(s.center + vec3(s.radius));
  }
  return b;
}

}  // namespace ot

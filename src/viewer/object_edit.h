// Editing objects: the maths behind moving, rotating and scaling the selected object (from
// the panel or by dragging), and which objects are lights. Rotation and scale turn about
// the object's centre (the centre of its own bounding box), not about the origin of its
// coordinates, so a quad or a mesh modelled away from the origin stays in place.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "shaders/layout.h"

namespace ot::viewer {

inline constexpr float kMinScale = 1e-3f;
inline constexpr float kMaxScale = 1e6f;

// An edited scale: each factor keeps the sign of `wanted` (a mirrored axis stays mirrored)
// and its size stays in [kMinScale, kMaxScale], or, where `start` already lies beyond a
// bound, is not pushed past `start` toward it (a tiny object is not made bigger by a drag).
vec3 clamp_scale(vec3 wanted, vec3 start);

// The centre of the object's bounds in its own coordinates (before its transform).
vec3 local_center(const Object& object);
// The same point in the world, where the transform puts it.
vec3 world_center(const Object& object, const Transform& t);

// `wanted` (a new rotation or scale) with its translation corrected so that `local` (a
// point in object coordinates, usually local_center) stays where `current` puts it.
Transform keep_point(const Transform& current, Transform wanted, vec3 local);

// Where a ray meets the plane through `point` with normal `normal`; none when the ray runs
// parallel to the plane or meets it behind its origin.
std::optional<vec3> hit_plane(const gpu::RayQuery& ray, vec3 point, vec3 normal);

// The transform that moves the object so that its world centre lands on `position`.
Transform place_center(const Object& object, const Transform& t, vec3 position);

// The materials an object's primitives use (a mesh without a material override uses its
// file's), in ascending order.
std::vector<std::uint32_t> object_materials(const Scene& scene, std::size_t object);
// Whether any of them emits: the viewer lists such an object as a light.
bool is_light(const Scene& scene, const std::vector<Material>& materials, std::size_t object);
// "6: mesh bunny_336.obj" for the panel and the log.
std::string object_label(const Scene& scene, std::size_t object);

}  // namespace ot::viewer

#include "viewer/orbit_camera.h"

#include <glm/gtx/rotate_vector.hpp>

namespace ot::viewer {

OrbitCamera OrbitCamera::from(const Camera& c) {
  OrbitCamera o;
  o.position = c.position;
  o.target = c.look_at;
  float len = glm::length(c.up);
  o.up = len > 0.0f && std::isfinite(len) ? c.up / len : vec3(0.0f, 1.0f, 0.0f);
  o.fov_y = c.fov_y;
  o.near_clip = c.near_clip;
  return o;
}

Camera OrbitCamera::camera() const {
  Camera c;
  c.position = position;
  c.look_at = target;
  c.up = up;
  c.fov_y = fov_y;
  c.near_clip = near_clip;
  return c;
}

vec3 OrbitCamera::forward() const { return glm::normalize(target - position); }

vec3 OrbitCamera::right() const { return glm::normalize(glm::cross(forward(), up)); }

vec3 OrbitCamera::screen_up() const { return glm::cross(right(), forward()); }

float OrbitCamera::units_per_pixel(float viewport_height) const {
  return 2.0f * distance() * std::tan(glm::radians(fov_y) * 0.5f) / std::max(viewport_height, 1.0f);
}

vec3 OrbitCamera::turn(vec3 offset, float yaw, float pitch) const {
  const float r = glm::length(offset);
  vec3 d = glm::rotate(offset / r, yaw, up);
  const float polar = std::acos(std::clamp(glm::dot(d, up), -1.0f, 1.0f));
  const float wanted = std::clamp(polar + pitch, kMinPolarRadians, kPi - kMinPolarRadians);
  vec3 axis = glm::cross(up, d);
  const float axis_len = glm::length(axis);
  if (axis_len > 1e-6f) d = glm::rotate(d, wanted - polar, axis / axis_len);
  return d * r;
}

void OrbitCamera::orbit(vec2 delta_px) {
  // The offset from target to eye: polar angle grows downwards from the up axis, so
  // dragging down (+y) lowers the polar angle and lifts the eye.
  position = target + turn(position - target, -delta_px.x * kOrbitRadiansPerPixel, -delta_px.y * kOrbitRadiansPerPixel);
}

void OrbitCamera::look(vec2 delta_px) {
  // The offset from eye to target: dragging right turns the view right, down looks down.
  target = position + turn(target - position, -delta_px.x * kOrbitRadiansPerPixel, delta_px.y * kOrbitRadiansPerPixel);
}

void OrbitCamera::pan(vec2 delta_px, float viewport_height) {
  const float s = units_per_pixel(viewport_height);
  const vec3 move = (-delta_px.x * right() + delta_px.y * screen_up()) * s;
  position += move;
  target += move;
}

void OrbitCamera::dolly(float steps, float min_distance) {
  const float d = distance();
  const float wanted = std::max(d * std::pow(kDollyPerStep, steps), min_distance);
  position = target - forward() * wanted;
}

void OrbitCamera::fly(vec3 direction, float amount) {
  const vec3 move = (direction.x * right() + direction.y * up + direction.z * forward()) * amount;
  position += move;
  target += move;
}

}  // namespace ot::viewer

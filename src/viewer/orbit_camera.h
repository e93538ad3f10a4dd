// The viewer's camera controls as plain maths on a scene Camera: orbit the eye about the
// target (left button), pan both in the image plane (middle), dolly towards the target
// (wheel), look around from the eye and fly (right button + WASD/QE). Motions come in
// framebuffer pixels. The view direction never comes closer to the up axis than
// kMinPolarRadians and the eye never reaches the target, so the camera basis that
// make_frame_params builds never degenerates.
#pragma once
#include "scene/scene.h"

namespace ot::viewer {

inline constexpr float kMinPolarRadians = 0.02f;
inline constexpr float kOrbitRadiansPerPixel = 0.006f;
inline constexpr float kDollyPerStep = 0.85f;  // distance factor per wheel step forwards

struct OrbitCamera {
  vec3 position{0.0f, 0.0f, 1.0f};
  vec3 target{0.0f};
  vec3 up{0.0f, 1.0f, 0.0f};  // the world's up axis, unit length
  float fov_y = 39.3f;
  float near_clip = 0.0f;

  static OrbitCamera from(const Camera& camera);
  Camera camera() const;

  float distance() const { return glm::length(target - position); }
  vec3 forward() const;    // unit, eye to target
  vec3 right() const;      // unit, image right
  vec3 screen_up() const;  // unit, image up
  // World units per framebuffer pixel in the plane of the target.
  float units_per_pixel(float viewport_height) const;

  // Rotates the eye about the target: dragging right turns the scene right, dragging down
  // lifts the eye.
  void orbit(vec2 delta_px);
  // Rotates the view direction about the eye (the target moves).
  void look(vec2 delta_px);
  // Moves eye and target so that the target's plane follows the cursor.
  void pan(vec2 delta_px, float viewport_height);
  // Moves the eye towards the target by kDollyPerStep per step, stopping at min_distance.
  void dolly(float steps, float min_distance);
  // Moves eye and target by `amount` along right (x), the world up (y) and forward (z).
  void fly(vec3 direction, float amount);

private:
  // Rotates `offset` (from a pivot) by yaw about up and pitch about right, keeping it away
  // from the up axis.
  vec3 turn(vec3 offset, float yaw, float pitch) const;
};

}  // namespace ot::viewer

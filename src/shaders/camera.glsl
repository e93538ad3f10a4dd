// Pinhole camera (and a thin lens below): the ray through a point of the image (in pixels,
// y down), starting on the near-clip plane at distance near_clip along the view axis.
// Shared by GLSL and C++.

vec3 camera_direction(vec2 image_pos) {
  float x = 2.0f * image_pos.x / float(params.image_width) - 1.0f;
  float y = 1.0f - 2.0f * image_pos.y / float(params.image_height);
  return normalize(params.cam_forward + x * params.cam_right + y * params.cam_up);
}

vec3 camera_origin(vec3 dir) {
  return params.cam_position + dir * (params.near_clip / dot(dir, params.cam_forward));
}

// Thin lens (aperture_radius > 0): the pinhole ray (o, d) becomes the ray from a point of
// the lens disk (u: uniform on the unit square) through where the pinhole ray crosses the
// plane in focus, focus_distance along the view axis. Points on that plane stay sharp.
void camera_thin_lens(OT_INOUT(vec3) o, OT_INOUT(vec3) d, vec2 u) {
  vec3 focus = params.cam_position + d * (params.focus_distance / dot(d, params.cam_forward));
  vec2 disk = sample_concentric_disk(u) * params.aperture_radius;
  vec3 lens = params.cam_position + disk.x * normalize(params.cam_right) + disk.y * normalize(params.cam_up);
  d = normalize(focus - lens);
  o = lens + d * (params.near_clip / dot(d, params.cam_forward));
}

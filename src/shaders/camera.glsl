// Pinhole camera: the ray through a point of the image (in pixels, y down), starting on
// the near-clip plane at distance near_clip along the view axis. Shared by GLSL and C++.

vec3 camera_direction(vec2 image_pos) {
  float x = 2.0f * image_pos.x / float(params.image_width) - 1.0f;
  float y = 1.0f - 2.0f * image_pos.y / float(params.image_height);
  return normalize(params.cam_forward + x * params.cam_right + y * params.cam_up);
}

vec3 camera_origin(vec3 dir) {
  return params.cam_position + dir * (params.near_clip / dot(dir, params.cam_forward));
}

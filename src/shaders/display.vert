#version 430
// The viewer's display, step 2 of 2 (with display.frag): one triangle that covers the
// viewport, without vertex buffers.

void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(corner * 2.0f - 1.0f, 0.0f, 1.0f);
}

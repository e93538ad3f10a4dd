#version 430
// The viewer's display, step 2 of 2: the image display_resolve.comp made, scaled to the
// viewport with bilinear filtering (at equal sizes every fragment lands on a texel centre,
// so it shows exactly the PNG's values).

uniform sampler2D u_image;
uniform ivec4 u_viewport;  // x, y, width, height in framebuffer pixels

out vec4 frag_color;

void main() {
  vec2 uv = (gl_FragCoord.xy - vec2(u_viewport.xy)) / vec2(u_viewport.zw);
  frag_color = vec4(texture(u_image, uv).rgb, 1.0f);
}

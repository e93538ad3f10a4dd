// Random numbers: a PCG hash seeds one 32-bit state per (seed, pixel, sample), and a PCG
// step per dimension draws from it. Independent per pixel and per sample, deterministic.
// Shared by GLSL and the C++ tests (see glsl_cpp.h).

uint ot_hash(uint x) {
  uint state = x * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

uint rng_init(uint seed, uint pixel, uint sample_index) {
  return ot_hash(seed ^ ot_hash(pixel ^ ot_hash(sample_index + 0x9E3779B9u)));
}

// A float in [0, 1) with 24 random bits.
float rng_next(OT_INOUT(uint) state) {
  state = state * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  word = (word >> 22u) ^ word;
  return float(word >> 8u) * (1.0f / 16777216.0f);
}

vec2 rng_next2(OT_INOUT(uint) state) {
  float a = rng_next(state);
  float b = rng_next(state);
  return vec2(a, b);
}

// The sampler: every random number of a path comes from here, asked for by a named
// dimension (OT_DIM_*), so that what a number is for decides which point set it comes from.
// Two samplers with the same calls; the kernel is compiled with one (OT_SAMPLER_INDEPENDENT).
//
// - Sobol (the default): Owen-scrambled Sobol points, shuffled per dimension (Burley,
//   "Practical Hash-based Owen Scrambling", JCGT 2020). Each 2D request takes Sobol's first
//   two dimensions, a (0,2)-sequence, at the pixel's sample index after a nested uniform
//   shuffle; each 1D request takes the first. Shuffle and scrambles are seeded by a hash of
//   (seed, pixel, dimension), so dimensions and pixels are independent randomizations,
//   while within one pixel and dimension every aligned block of 2^k consecutive sample
//   indices (the first 2^k, the next 2^k, ...) is a (0,k,2)-net: one point in each
//   elementary interval of area 2^-k. Every point is uniform on [0,1)^2: unbiased.
// - Independent: the earlier PCG stream (rng.glsl), one number after another, whatever
//   the dimension; kept for comparison (--sampler independent).
//
// Sample index i of a pixel depends only on (seed, pixel, i), so renders of disjoint index
// ranges (--first-sample) are shards of one sequence. Needs rng.glsl. Shared by GLSL and C++.

#define OT_DIM_PIXEL 0u  // 2D: position in the pixel
#define OT_DIM_LENS 1u   // 2D: position on the lens
#define OT_DIM_BOUNCE 2u  // the first dimension of bounce 0; bounce b starts at OT_DIM_BOUNCE + b * OT_DIM_STRIDE
#define OT_DIM_LIGHT_PICK 0u  // 1D: which light (offsets within a bounce)
#define OT_DIM_LIGHT 1u       // 2D: the point on it
#define OT_DIM_BSDF 2u        // 2D: the scattered direction
#define OT_DIM_BSDF_LOBE 3u   // 1D: which lobe of a layered material
#define OT_DIM_RR 4u          // 1D: Russian roulette
#define OT_DIM_STRIDE 5u

struct Sampler {
  uint pixel_seed;  // hash of (seed, pixel): the Sobol sampler's randomization
  uint index;       // sample index within the pixel
  uint state;       // the independent sampler's stream
};

Sampler sampler_start(uint seed, uint pixel, uint sample_index) {
  Sampler s;
  s.pixel_seed = ot_hash(ot_hash(pixel ^ 0x68E31DA4u) ^ (seed * 0x9E3779B9u + 0x7F4A7C15u));
  s.index = sample_index;
  s.state = rng_init(seed, pixel, sample_index);
  return s;
}

uint bounce_dim(uint bounce, uint offset) { return OT_DIM_BOUNCE + bounce * OT_DIM_STRIDE + offset; }

// A bijection of 32-bit words in which output bit k depends only on input bits 0..k
// (Burley 2020, section 4): applied to bit-reversed digits it is a nested uniform scramble.
uint owen_hash(uint x, uint seed) {
  x ^= x * 0x3D20ADEAu;
  x += seed;
  x *= (seed >> 16u) | 1u;
  x ^= x * 0x05526C56u;
  x ^= x * 0x53A22864u;
  return x;
}

// Sobol's second dimension before its bit reversal: output bit p is the XOR of index bits q
// with q a superset of p (the Pascal matrix mod 2, by Lucas' theorem), in five steps.
uint sobol1_reversed(uint i) {
  i ^= (i >> 1u) & 0x55555555u;
  i ^= (i >> 2u) & 0x33333333u;
  i ^= (i >> 4u) & 0x0F0F0F0Fu;
  i ^= (i >> 8u) & 0x00FF00FFu;
  i ^= (i >> 16u) & 0x0000FFFFu;
  return i;
}

float bits_to_unit(uint x) { return float(x >> 8u) * (1.0f / 16777216.0f); }

uint sobol_dim_seed(Sampler s, uint dim) { return ot_hash(s.pixel_seed ^ ot_hash(dim + 0x2545F491u)); }

// The shuffled index: sample index i of this dimension is point shuffle(i) of the sequence.
uint sobol_shuffled_index(Sampler s, uint dim_seed) {
  return bitfieldReverse(owen_hash(bitfieldReverse(s.index), dim_seed));
}

float sobol_1d(Sampler s, uint dim) {
  uint h = sobol_dim_seed(s, dim);
  uint i = sobol_shuffled_index(s, h);
  // Sobol's first dimension is the bit-reversed index; scrambling works on reversed digits.
  return bits_to_unit(bitfieldReverse(owen_hash(i, ot_hash(h ^ 0x1B873593u))));
}

vec2 sobol_2d(Sampler s, uint dim) {
  uint h = sobol_dim_seed(s, dim);
  uint i = sobol_shuffled_index(s, h);
  float x = bits_to_unit(bitfieldReverse(owen_hash(i, ot_hash(h ^ 0x1B873593u))));
  float y = bits_to_unit(bitfieldReverse(owen_hash(sobol1_reversed(i), ot_hash(h ^ 0xCC9E2D51u))));
  return vec2(x, y);
}

float independent_1d(OT_INOUT(Sampler) s) { return rng_next(s.state); }

vec2 independent_2d(OT_INOUT(Sampler) s) { return rng_next2(s.state); }

#ifdef OT_SAMPLER_INDEPENDENT
float sampler_1d(OT_INOUT(Sampler) s, uint dim) { return independent_1d(s); }
vec2 sampler_2d(OT_INOUT(Sampler) s, uint dim) { return independent_2d(s); }
#else
float sampler_1d(OT_INOUT(Sampler) s, uint dim) { return sobol_1d(s, dim); }
vec2 sampler_2d(OT_INOUT(Sampler) s, uint dim) { return sobol_2d(s, dim); }
#endif

// Renderer: progressive path tracing of a Scene on the GPU. Each pass adds pass_samples()
// samples per pixel (1 unless set), dispatched tile by tile so that no single dispatch runs
// long, a tile's work groups in a lattice order (render/group_order.h); the accumulation
// buffer holds per pixel the sum of samples and their count. Counters of rays traced and
// rays that hit are summed on the GPU and read back before they could overflow. With
// adaptive sampling (render/adaptive.h) the buffer also sums each pixel's even samples,
// adaptive.comp tests the pixels on its schedule, and later passes trace only the pixels
// still active (in chunks of tile x tile pixels of its list, or tiles with idle lanes).
#pragma once
#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "image/image.h"
#include "render/adaptive.h"
#include "render/sampler_kind.h"
#include "render/scene_buffers.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"

namespace ot {

struct RenderCounters {
  std::uint64_t rays = 0;         // camera, bounce and shadow rays traced
  std::uint64_t rays_hit = 0;     // of which found a hit (every shadow ray finds its light or an occluder)
  std::uint64_t bad_samples = 0;  // NaN or infinite samples, dropped
};

// Throws ot::Error if the driver cut shader loops short in `truncated` invocations (see
// intersect.glsl): the answer would be wrong.
void check_loops_finished(std::uint64_t truncated, const gpu::GlInfo& gl, const char* what);

struct RendererOptions {
  AccelKind accel = AccelKind::Octree;
  AccelParams accel_params;
  int tile = 256;           // tile edge in pixels
  bool texel_fetch = true;  // false: the kernels read storage buffers only (see SceneBuffers)
  bool specialize = true;   // false: the kernels keep their sphere code in a scene without spheres,
                            // and read the octree's root list from the parameter block
  SamplerKind sampler = SamplerKind::Sobol;
};

class Renderer {
public:
  // Builds the accelerator and uploads everything; the scene must outlive the renderer.
  Renderer(const gpu::GlInfo& gl, Scene& scene, const RendererOptions& options);

  void set_image_size(int width, int height);
  void set_max_depth(int max_depth);
  // Pass k draws sample index first + k of each pixel's sequence (shards of one render).
  void set_first_sample(std::uint32_t first);
  void set_tile(int tile);
  void set_accel(AccelKind kind);
  // After changing scene.camera, scene.background or scene.materials.
  void camera_changed();
  void materials_changed();
  // The environment's intensity and rotation (the map stays); nothing without one.
  void set_environment(float intensity, float rotate_deg);
  // After scene.set_transform(object, ...): refresh that object and rebuild the accelerator.
  void object_moved(std::size_t object);

  // Adaptive sampling from the next reset on (this resets).
  void set_adaptive(const AdaptiveSampling& adaptive);
  const AdaptiveSampling& adaptive() const { return adaptive_; }
  // Whether adaptive.comp has tested the pixels yet, and how many the next pass traces.
  bool adaptive_tested() const { return tested_; }
  int active_pixels() const;
  bool all_converged() const { return tested_ && active_ == 0; }

  // The viewer's picking highlight: per pixel, the object its camera ray hit.
  void enable_object_ids(bool on);
  const gpu::Buffer& object_id_buffer() const { return ids_; }
  void reset();    // forget every sample
  void prepare();  // compiles the kernel now rather than at the first pass
  void render_pass();
  // Samples per pixel of each pass from the next one on (at least 1; with adaptive sampling
  // a pass ends at the next test). The kernel adds them to the pixel in sample order, so the
  // image is the same bits for any split of the samples into passes; more per pass keep
  // SIMD lanes busier (path regeneration) but make a pass last longer.
  void set_pass_samples(int samples);
  int pass_samples() const;
  // Passes that can be taken back: while on, a pass of several tiles begins by keeping a copy
  // of the accumulation (with adaptive sampling's even-sample sums) and the counters, and
  // abandon_pass() returns to them, so a render stopped within a long pass keeps the image of
  // the passes it finished. (Adaptive sampling's flags and list change only between passes.)
  void keep_pass_start(bool on) { keep_pass_start_ = on; }
  bool abandon_pass();  // false where there is nothing to take back
  // Renders up to max_tiles tiles of the current pass; true when that finished the pass.
  // Once adaptive.comp has listed the active pixels, a tile is a chunk of tile x tile of them.
  bool render_tiles(int max_tiles);
  int tiles_per_pass() const;
  // Where tile i of a pass lies (tiles go row by row; a chunk of the list: the whole image),
  // and the next tile render_tiles draws.
  struct TileRect {
    int x, y, width, height;
  };
  TileRect tile_rect(int i) const;
  std::uint64_t tile_pixel_count(int i) const;  // the pixels tile i traces
  int next_tile() const { return next_tile_; }

  int samples() const { return samples_; }
  std::uint32_t first_sample() const { return first_sample_; }
  int width() const { return width_; }
  int height() const { return height_; }
  RenderCounters counters();
  std::vector<vec4> accumulation() const;  // rgb sum, sample count
  void set_accumulation(const std::vector<vec4>& accum, int samples, const RenderCounters& counters);
  // Adaptive sampling's state: the even samples' sums, and per pixel whether it passed the
  // last test (1) or not (0). Set after set_accumulation; the active pixels follow from them.
  std::vector<vec4> half_accumulation() const;
  std::vector<std::uint8_t> converged_flags() const;
  void set_adaptive_state(const std::vector<vec4>& half, const std::vector<std::uint8_t>& converged);
  Image image() const;

  // The first hit's albedo, shading normal and depth (along the view axis) per pixel, each
  // the mean over `samples` camera rays at the path tracer's pixel positions (aov.comp);
  // depth's image holds the depth in x and the share of rays that hit in y.
  struct Aovs {
    Image albedo, normal, depth;
  };
  Aovs render_aovs(int samples);

  AccelKind accel() const { return accel_.kind; }
  const RendererOptions& options() const { return options_; }
  const AccelStats& accel_stats() const { return accel_.stats; }
  const Accel& accel_data() const { return accel_; }
  const GpuScene& gpu_scene() const { return gpu_scene_; }
  std::uint64_t gpu_bytes() const {
    return buffers_.bytes() + accum_.bytes() + counters_.bytes() + ids_.bytes() + pass_start_.bytes();
  }
  const gpu::Buffer& accum_buffer() const { return accum_; }
  bool texel_fetch() const { return buffers_.texel_fetch(); }
  bool sphere_free() const { return buffers_.sphere_free(); }
  AccelKind traversal() const { return buffers_.traversal(); }

private:
  void update_params();
  const gpu::Program& bind_kernel();  // the path tracer, its buffers and this pass's sample index
  void read_counters(bool force = false);
  void save_pass_start();  // keep_pass_start's copy, at a pass's first tile
  std::size_t pixels() const { return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_); }
  std::uint32_t adaptive_mode() const;  // OT_ADAPTIVE_* of the next pass
  void run_adaptive(bool test);         // adaptive.comp: the test (if asked), then the active list

  const gpu::GlInfo& gl_;
  Scene& scene_;
  RendererOptions options_;
  GpuScene gpu_scene_;
  Accel accel_;
  gpu::FrameParams params_{};
  SceneBuffers buffers_;
  gpu::Buffer accum_, counters_, ids_;
  gpu::Buffer pass_start_;  // the accumulation as the pass in flight found it (keep_pass_start)
  RenderCounters pass_start_totals_;
  bool keep_pass_start_ = false;
  bool object_ids_ = false;
  int width_ = 0, height_ = 0, max_depth_ = 0;
  std::uint32_t seed_ = 0;
  std::uint32_t first_sample_ = 0;
  int samples_ = 0;
  int pass_samples_ = 1, requested_pass_samples_ = 1;  // samples per pixel of this pass, of the next
  int next_tile_ = 0;
  std::uint64_t pending_bound_ = 0;  // most rays the GPU counters may hold now
  RenderCounters totals_;
  AdaptiveSampling adaptive_;
  gpu::Program adaptive_program_;
  bool tested_ = false;  // adaptive.comp has run since the last reset
  int active_ = 0;       // pixels it left active
};

}  // namespace ot

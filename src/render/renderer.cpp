#include "render/renderer.h"

#include <fmt/format.h>

#include "core/error.h"
#include "render/group_order.h"

namespace ot {

Renderer::Renderer(const gpu::GlInfo& gl, Scene& scene, const RendererOptions& options)
    : gl_(gl), scene_(scene), options_(options), buffers_(gl, options.texel_fetch, options.specialize) {
  width_ = scene.render.width;
  height_ = scene.render.height;
  max_depth_ = scene.render.max_depth;
  seed_ = scene.render.seed;
  gpu_scene_ = build_gpu_scene(scene_);
  buffers_.upload_geometry(gpu_scene_);
  accel_ = build_accel(options.accel, gpu_scene_, options.accel_params);
  buffers_.upload_accel(accel_);
  buffers_.set_sampler(options.sampler);
  counters_ = gpu::Buffer("counter", OT_COUNTER_COUNT * sizeof(std::uint32_t), nullptr, gl_);
  set_image_size(width_, height_);
}

void Renderer::set_image_size(int width, int height) {
  width_ = width;
  height_ = height;
  const std::size_t n = pixels();
  // Adaptive sampling: the even samples' sums after the sums; the id buffer's words after
  // the object ids as adaptive.comp lays them out.
  const bool a = adaptive_.on();
  accum_ = gpu::Buffer("accumulation", (a ? 2 : 1) * n * sizeof(vec4), nullptr, gl_);
  const std::size_t id_words = a ? 4 * n + 1 : object_ids_ ? n : 0;
  ids_ = gpu::Buffer("object-id", id_words * sizeof(std::uint32_t), nullptr, gl_);
  update_params();
  reset();
}

void Renderer::enable_object_ids(bool on) {
  if (on == object_ids_) return;
  object_ids_ = on;
  set_image_size(width_, height_);
}

void Renderer::set_adaptive(const AdaptiveSampling& adaptive) {
  adaptive_ = adaptive;
  if (adaptive_.on() && adaptive_program_.id() == 0) adaptive_program_ = gpu::Program("adaptive.comp", {});
  set_image_size(width_, height_);
}

int Renderer::active_pixels() const { return tested_ ? active_ : static_cast<int>(pixels()); }

std::uint32_t Renderer::adaptive_mode() const {
  if (!adaptive_.on()) return OT_ADAPTIVE_OFF;
  if (!tested_) return OT_ADAPTIVE_HALF;
  return adaptive_.dispatch == AdaptiveDispatch::List ? OT_ADAPTIVE_LIST : OT_ADAPTIVE_MASK;
}

// Stage 0 tests every pixel (when `test`), stage 1 marks and lists the active ones; the
// list's length is read back for the passes to come.
void Renderer::run_adaptive(bool test) {
  const std::uint32_t zero = 0;
  ids_.upload(&zero, sizeof(zero), 4 * pixels() * sizeof(std::uint32_t));
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
  adaptive_program_.use();
  accum_.bind(OT_BINDING_ACCUM);
  ids_.bind(OT_BINDING_IDS);
  glUniform2ui(adaptive_program_.uniform("u_size"), static_cast<GLuint>(width_), static_cast<GLuint>(height_));
  glUniform1f(adaptive_program_.uniform("u_threshold"), adaptive_.error_limit());
  const auto groups_x = static_cast<GLuint>((width_ + 7) / 8), groups_y = static_cast<GLuint>((height_ + 7) / 8);
  for (GLuint stage = test ? 0u : 1u; stage < 2u; ++stage) {
    glUniform1ui(adaptive_program_.uniform("u_stage"), stage);
    glDispatchCompute(groups_x, groups_y, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
  }
  std::uint32_t count = 0;
  ids_.download(&count, sizeof(count), 4 * pixels() * sizeof(std::uint32_t));
  gpu::check_gl("adaptive sampling");
  tested_ = true;
  active_ = static_cast<int>(count);
  next_tile_ = 0;
}

void Renderer::set_max_depth(int max_depth) {
  max_depth_ = max_depth;
  update_params();
  reset();
}

void Renderer::set_first_sample(std::uint32_t first) {
  first_sample_ = first;
  reset();
}

void Renderer::set_tile(int tile) {
  options_.tile = std::max(8, tile);
  next_tile_ = 0;
}

void Renderer::set_accel(AccelKind kind) {
  if (kind == accel_.kind) return;
  read_counters();
  accel_ = build_accel(kind, gpu_scene_, options_.accel_params);
  buffers_.upload_accel(accel_);
  update_params();
  reset();
}

void Renderer::camera_changed() {
  update_params();
  reset();
}

void Renderer::materials_changed() {
  if (update_gpu_materials(gpu_scene_, scene_)) {
    buffers_.upload_materials_only(gpu_scene_);
  } else {
    gpu_scene_ = build_gpu_scene(scene_);
    buffers_.upload_geometry(gpu_scene_);
  }
  update_params();
  reset();
}

void Renderer::set_environment(float intensity, float rotate_deg) {
  if (!gpu_scene_.environment) return;
  auto map = std::make_shared<EnvironmentMap>(*gpu_scene_.environment);
  set_environment_light(map->params, intensity, rotate_deg);
  scene_.environment.intensity = intensity;
  scene_.environment.rotate_deg = rotate_deg;
  scene_.environment.map = map;
  gpu_scene_.environment = map;
  buffers_.upload_environment(gpu_scene_);
  reset();
}

void Renderer::object_moved(std::size_t object) {
  read_counters();
  update_gpu_object(gpu_scene_, scene_, object);
  buffers_.upload_geometry(gpu_scene_);
  accel_ = build_accel(accel_.kind, gpu_scene_, options_.accel_params);
  buffers_.upload_accel(accel_);
  update_params();
  reset();
}

void Renderer::update_params() {
  params_ = make_frame_params(scene_, gpu_scene_, width_, height_, max_depth_, seed_);
  set_accel_params(params_, accel_);
  if (object_ids_) params_.flags |= OT_FLAG_OBJECT_IDS;
  buffers_.upload_params(params_);
}

void Renderer::reset() {
  accum_.clear();
  if (adaptive_.on()) ids_.clear();
  samples_ = 0;
  next_tile_ = 0;
  tested_ = false;
  active_ = 0;
}

const gpu::Program& Renderer::bind_kernel() {
  const gpu::Program& program = buffers_.program("pathtrace.comp");
  program.use();
  buffers_.bind();
  accum_.bind(OT_BINDING_ACCUM);
  counters_.bind(OT_BINDING_COUNTERS);
  ids_.bind(OT_BINDING_IDS);
  glUniform1ui(program.uniform("u_sample_index"),
               static_cast<GLuint>(first_sample_ + static_cast<std::uint32_t>(samples_)));
  glUniform1ui(program.uniform("u_sample_count"), static_cast<GLuint>(pass_samples()));
  glUniform1ui(program.uniform("u_adaptive"), adaptive_mode());
  glUniform1ui(program.uniform("u_list_count"), static_cast<GLuint>(active_));
  return program;
}

void Renderer::prepare() {
  // Drivers may compile lazily (llvmpipe at the first dispatch): run one work group on
  // pixels outside the image, which writes nothing, so that timings exclude compilation.
  const gpu::Program& program = bind_kernel();
  glUniform2ui(program.uniform("u_tile_origin"), static_cast<GLuint>(width_), static_cast<GLuint>(height_));
  if (adaptive_.on()) glUniform1ui(program.uniform("u_adaptive"), OT_ADAPTIVE_HALF);  // tiles, not the list
  glDispatchCompute(1, 1, 1);
  glFinish();
  gpu::check_gl("kernel warm-up");
}

int Renderer::tiles_per_pass() const {
  const int t = options_.tile;
  if (adaptive_mode() == OT_ADAPTIVE_LIST) return (active_ + t * t - 1) / (t * t);
  return ((width_ + t - 1) / t) * ((height_ + t - 1) / t);
}

void Renderer::render_pass() {
  while (!render_tiles(tiles_per_pass())) {
  }
}

Renderer::TileRect Renderer::tile_rect(int i) const {
  const int t = options_.tile;
  if (adaptive_mode() == OT_ADAPTIVE_LIST) return {0, 0, width_, height_};
  const int tiles_x = (width_ + t - 1) / t;
  const int x = (i % tiles_x) * t, y = (i / tiles_x) * t;
  return {x, y, std::min(t, width_ - x), std::min(t, height_ - y)};
}

std::uint64_t Renderer::tile_pixel_count(int i) const {
  const int chunk = options_.tile * options_.tile;
  if (adaptive_mode() == OT_ADAPTIVE_LIST) return static_cast<std::uint64_t>(std::clamp(active_ - i * chunk, 0, chunk));
  const TileRect r = tile_rect(i);
  return static_cast<std::uint64_t>(r.width) * static_cast<std::uint64_t>(r.height);
}

void Renderer::save_pass_start() {
  if (pass_start_.bytes() != accum_.bytes()) pass_start_ = gpu::Buffer("pass-start", accum_.bytes(), nullptr, gl_);
  pass_start_.copy_from(accum_);
  read_counters();
  pass_start_totals_ = totals_;
}

bool Renderer::abandon_pass() {
  if (next_tile_ == 0 || !keep_pass_start_) return false;
  accum_.copy_from(pass_start_);
  counters_.clear();  // what the GPU counted since the pass began
  pending_bound_ = 0;
  totals_ = pass_start_totals_;
  next_tile_ = 0;
  pass_samples_ = requested_pass_samples_;
  return true;
}

bool Renderer::render_tiles(int max_tiles) {
  // A pass of one tile cannot be stopped midway: nothing to keep.
  if (next_tile_ == 0 && keep_pass_start_ && tiles_per_pass() > 1) save_pass_start();
  const gpu::Program& program = bind_kernel();
  const std::uint64_t rays_per_pixel =
      (2ull * static_cast<std::uint64_t>(max_depth_) + 2ull) * static_cast<std::uint64_t>(pass_samples());
  const bool list = adaptive_mode() == OT_ADAPTIVE_LIST;
  const int chunk = options_.tile * options_.tile;
  for (int n = 0; n < max_tiles && next_tile_ < tiles_per_pass(); ++n, ++next_tile_) {
    const TileRect r = tile_rect(next_tile_);
    const int first = next_tile_ * chunk;
    const std::uint64_t traced = tile_pixel_count(next_tile_);
    if (pending_bound_ + rays_per_pixel * traced > 0xFFFFFFFFull) {
      read_counters();
      program.use();
      counters_.bind(OT_BINDING_COUNTERS);
    }
    pending_bound_ += rays_per_pixel * traced;
    if (list) {
      const auto groups = static_cast<GLuint>((traced + 63) / 64);
      glUniform1ui(program.uniform("u_list_offset"), static_cast<GLuint>(first));
      glUniform1ui(program.uniform("u_group_stride"), group_stride(groups));
      glDispatchCompute(groups, 1, 1);
    } else {
      const auto rows = static_cast<GLuint>((r.height + 7) / 8);
      glUniform2ui(program.uniform("u_tile_origin"), static_cast<GLuint>(r.x), static_cast<GLuint>(r.y));
      glUniform1ui(program.uniform("u_group_stride"), group_stride(rows));
      glDispatchCompute(static_cast<GLuint>((r.width + 7) / 8), rows, 1);
    }
  }
  if (next_tile_ < tiles_per_pass()) return false;
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
  gpu::check_gl("path tracing");
  next_tile_ = 0;
  samples_ += pass_samples();
  pass_samples_ = requested_pass_samples_;
  if (adaptive_.test_after(samples_)) run_adaptive(true);
  return true;
}

void Renderer::set_pass_samples(int samples) {
  requested_pass_samples_ = std::max(samples, 1);
  if (next_tile_ == 0) pass_samples_ = requested_pass_samples_;
}

int Renderer::pass_samples() const {
  return adaptive_.on() ? std::min(pass_samples_, adaptive_.samples_to_next_test(samples_)) : pass_samples_;
}

void check_loops_finished(std::uint64_t truncated, const gpu::GlInfo& gl, const char* what) {
  if (truncated == 0) return;
  throw Error(
      fmt::format("the GPU driver ({}) ended shader loops early in {} {}, so the result would be wrong "
                  "(Mesa's llvmpipe allows 65535 loop iterations per invocation); use --accel octree or "
                  "--accel bvh for a scene this size",
                  gl.renderer, truncated, what));
}

void Renderer::read_counters(bool force) {
  if (pending_bound_ == 0 && !force) return;
  std::uint32_t c[OT_COUNTER_COUNT] = {};
  counters_.download(c, sizeof(c));
  counters_.clear();
  pending_bound_ = 0;
  check_loops_finished(c[OT_COUNTER_TRUNCATED], gl_, "samples");
  totals_.rays += c[OT_COUNTER_RAYS];
  totals_.rays_hit += c[OT_COUNTER_RAYS_HIT];
  totals_.bad_samples += c[OT_COUNTER_BAD_SAMPLES];
}

RenderCounters Renderer::counters() {
  read_counters();
  return totals_;
}

std::vector<vec4> Renderer::accumulation() const {
  std::vector<vec4> accum(pixels());
  accum_.download(accum.data(), accum.size() * sizeof(vec4));
  return accum;
}

std::vector<vec4> Renderer::half_accumulation() const {
  if (!adaptive_.on()) return {};
  std::vector<vec4> half(pixels());
  accum_.download(half.data(), half.size() * sizeof(vec4), pixels() * sizeof(vec4));
  return half;
}

std::vector<std::uint8_t> Renderer::converged_flags() const {
  if (!adaptive_.on()) return {};
  std::vector<std::uint32_t> words(pixels());
  ids_.download(words.data(), words.size() * sizeof(std::uint32_t), pixels() * sizeof(std::uint32_t));
  return std::vector<std::uint8_t>(words.begin(), words.end());
}

void Renderer::set_adaptive_state(const std::vector<vec4>& half, const std::vector<std::uint8_t>& converged) {
  if (!adaptive_.on()) return;
  if (half.size() != pixels() || converged.size() != pixels())
    throw Error("adaptive sampling's buffers do not match the image size");
  accum_.upload(half.data(), half.size() * sizeof(vec4), pixels() * sizeof(vec4));
  const std::vector<std::uint32_t> words(converged.begin(), converged.end());
  ids_.upload(words.data(), words.size() * sizeof(std::uint32_t), pixels() * sizeof(std::uint32_t));
  // The test last ran after pass min_spp or later: the passes since traced its active pixels.
  if (samples_ >= adaptive_.min_spp) run_adaptive(false);
}

void Renderer::set_accumulation(const std::vector<vec4>& accum, int samples, const RenderCounters& counters) {
  if (accum.size() != pixels()) throw Error("the accumulation buffer does not match the image size");
  accum_.upload(accum.data(), accum.size() * sizeof(vec4));
  samples_ = samples;
  next_tile_ = 0;
  tested_ = false;
  read_counters();
  totals_ = counters;
}

Renderer::Aovs Renderer::render_aovs(int samples) {
  const std::size_t pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  gpu::Buffer aov("AOV", pixels * 3 * sizeof(vec4), nullptr, gl_);
  read_counters();
  const gpu::Program& program = buffers_.program("aov.comp");
  program.use();
  buffers_.bind();
  aov.bind(OT_BINDING_AOV);
  counters_.bind(OT_BINDING_COUNTERS);
  glUniform1ui(program.uniform("u_samples"), static_cast<GLuint>(samples));
  for (int i = 0; i < tiles_per_pass(); ++i) {
    const TileRect r = tile_rect(i);
    glUniform2ui(program.uniform("u_tile_origin"), static_cast<GLuint>(r.x), static_cast<GLuint>(r.y));
    glDispatchCompute(static_cast<GLuint>((r.width + 7) / 8), static_cast<GLuint>((r.height + 7) / 8), 1);
  }
  glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
  gpu::check_gl("AOVs");
  read_counters(true);  // the AOV kernel counts no rays, only loops the driver cut short
  std::vector<vec4> data(pixels * 3);
  aov.download(data.data(), data.size() * sizeof(vec4));
  Aovs out{Image(width_, height_), Image(width_, height_), Image(width_, height_)};
  for (std::size_t i = 0; i < pixels; ++i) {
    out.albedo.pixels[i] = vec3(data[3 * i]);
    out.normal.pixels[i] = vec3(data[3 * i + 1]);
    out.depth.pixels[i] = vec3(data[3 * i + 2]);
  }
  return out;
}

Image Renderer::image() const {
  std::vector<vec4> accum = accumulation();
  Image image(width_, height_);
  for (std::size_t i = 0; i < accum.size(); ++i) {
    image.pixels[i] = accum[i].w > 0.0f ? vec3(accum[i]) / accum[i].w : vec3(0.0f);
  }
  return image;
}

}  // namespace ot

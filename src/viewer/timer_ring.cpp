// The viewer's GPU timer ring (viewer/timer_ring.h): its bookkeeping, and the GL queries.
#include "viewer/timer_ring.h"

#include <epoxy/gl.h>

namespace ot::viewer {

bool software_renderer(const std::string& gl_renderer) {
  for (const char* name : {"llvmpipe", "softpipe", "SwiftShader", "Software Rasterizer"}) {
    if (gl_renderer.find(name) != std::string::npos) return true;
  }
  return false;
}

void TimerSlots::issued() {
  pending_[next_] = true;
  next_ = (next_ + 1) % kCount;
}

void TimerSlots::collected(int slot, std::uint64_t ns) {
  pending_[slot] = false;
  if (ns == 0) enabled_ = false;
  last_ms_ = static_cast<double>(ns) * 1e-6;
}

TimerRing::TimerRing(bool enabled) : slots_(enabled) { glGenQueries(TimerSlots::kCount, queries_); }

TimerRing::~TimerRing() { glDeleteQueries(TimerSlots::kCount, queries_); }

bool TimerRing::begin() {
  active_ = slots_.free_slot();
  if (active_ < 0) return false;
  glBeginQuery(GL_TIME_ELAPSED, queries_[active_]);
  return true;
}

void TimerRing::end() {
  if (active_ < 0) return;
  glEndQuery(GL_TIME_ELAPSED);
  slots_.issued();
  active_ = -1;
}

void TimerRing::read() {
  for (int k = 0; k < TimerSlots::kCount; ++k) {
    if (!slots_.in_flight(k)) continue;
    GLint available = 0;
    glGetQueryObjectiv(queries_[k], GL_QUERY_RESULT_AVAILABLE, &available);
    if (!available) continue;
    GLuint64 ns = 0;
    glGetQueryObjectui64v(queries_[k], GL_QUERY_RESULT, &ns);
    slots_.collected(k, ns);
  }
}

}  // namespace ot::viewer

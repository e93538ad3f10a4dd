// The machine a benchmark ran on: the OpenGL driver, the CPU, memory and load, and the
// driver's own account of GPU memory where it gives one (GL_NVX_gpu_memory_info or
// GL_ATI_meminfo; Mesa's llvmpipe has neither).
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "gpu/context.h"

namespace ot::bench {

struct MachineInfo {
  std::string gl_renderer, gl_vendor, gl_version, egl_display;
  std::string cpu_model;
  int cores = 0;                       // hardware threads
  std::uint64_t memory_bytes = 0;      // MemTotal
  std::string os;                      // uname: system, release, machine
  std::string gpu_memory_source;       // "GL_NVX_gpu_memory_info", "GL_ATI_meminfo" or empty
  std::optional<double> gpu_total_mb;  // dedicated video memory (NVX only)
  std::string started, finished;       // local time, ISO 8601
  std::string load_start, load_end;    // /proc/loadavg: 1, 5 and 15 minute load
};

MachineInfo query_machine(const gpu::HeadlessContext& context);

// Free GPU memory in MB (10^6 bytes) as the driver reports it, or nothing.
std::optional<double> free_gpu_memory_mb(const gpu::GlInfo& gl);

std::string local_time_iso();
std::string load_average();  // "1.20 0.85 0.60", or "" where /proc/loadavg is missing

}  // namespace ot::bench

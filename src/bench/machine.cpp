#include "bench/machine.h"

#include <epoxy/gl.h>
#include <fmt/format.h>
#include <sys/utsname.h>

#include <ctime>
#include <fstream>
#include <thread>

namespace ot::bench {
namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      std::size_t colon = line.find(':');
      if (colon != std::string::npos) {
        std::size_t start = line.find_first_not_of(" \t", colon + 1);
        return start == std::string::npos ? "" : line.substr(start);
      }
    }
  }
  return "unknown";
}

std::uint64_t memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit) {
    if (key == "MemTotal:") return kib * 1024;
  }
  return 0;
}

std::string os_name() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  return fmt::format("{} {} {}", u.sysname, u.release, u.machine);
}

}  // namespace

std::string local_time_iso() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S%z", &tm);
  return buf;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  if (!(in >> a >> b >> c)) return "";
  return a + " " + b + " " + c;
}

std::optional<double> free_gpu_memory_mb(const gpu::GlInfo& gl) {
  double mib = gpu::free_gpu_memory_mib(gl);
  if (mib < 0.0) return std::nullopt;
  return mib * 1024.0 * 1024.0 / 1e6;
}

MachineInfo query_machine(const gpu::HeadlessContext& context) {
  const gpu::GlInfo& gl = context.info();
  MachineInfo m;
  m.gl_renderer = gl.renderer;
  m.gl_vendor = gl.vendor;
  m.gl_version = gl.version;
  m.egl_display = context.description();
  m.cpu_model = cpu_model();
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
  m.memory_bytes = memory_bytes();
  m.os = os_name();
  if (gl.nvx_memory_info) {
    m.gpu_memory_source = "GL_NVX_gpu_memory_info";
    GLint kib = 0;
    glGetIntegerv(0x9047 /* GPU_MEMORY_INFO_DEDICATED_VIDMEM_NVX */, &kib);
    m.gpu_total_mb = static_cast<double>(kib) * 1024.0 / 1e6;
  } else if (gl.ati_meminfo) {
    m.gpu_memory_source = "GL_ATI_meminfo";
  }
  m.started = local_time_iso();
  m.load_start = load_average();
  return m;
}

}  // namespace ot::bench

#include "render/group_order.h"

#include <numeric>

namespace ot {

std::uint32_t group_stride(std::uint32_t count) {
  if (count < 3 || count >= 65536) return 1;
  auto stride = static_cast<std::uint32_t>(0.6180339887 * count);
  while (std::gcd(stride, count) != 1) ++stride;  // stops by count - 1 at the latest
  return stride;
}

}  // namespace ot

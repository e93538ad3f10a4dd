// Whether this build runs under AddressSanitizer (GCC or Clang), whose shadow memory an
// address-space limit would cut off: the importer's memory budget (load_mesh.cpp) and its
// test are off there.
#pragma once

namespace ot {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

}  // namespace ot

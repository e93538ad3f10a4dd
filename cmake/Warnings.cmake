# Warnings and floating-point rules shared by every octrace target.
add_library(octrace_options INTERFACE)
target_compile_options(octrace_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  # The CPU mirrors of the GLSL kernels must round like the GPU: no fused multiply-add contraction.
  -ffp-contract=off)
target_compile_definitions(octrace_options INTERFACE GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)
if(OCTRACE_SANITIZE)
  target_compile_options(octrace_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(octrace_options INTERFACE -fsanitize=address,undefined)
  # GCC's flow analysis sees the sanitizers' instrumentation and reports members of
  # libstdc++'s std::regex states as maybe uninitialized; the release build, which has
  # the warning, reports nothing.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(octrace_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

# octrace_gpu: the OpenGL context (EGL), storage buffers, programs, and the shader files
# embedded into the binary at build time.
list(TRANSFORM OCTRACE_SHADERS PREPEND ${OCTRACE_SHADER_DIR}/ OUTPUT_VARIABLE shader_paths)
list(JOIN OCTRACE_SHADERS "," shader_list)
set(shader_cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_custom_command(
  OUTPUT ${shader_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${OCTRACE_SHADER_DIR} -DSOURCES=${shader_list} -DOUTPUT=${shader_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${shader_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders")
octrace_layer(gpu
  SOURCES context.cpp shader_source.cpp program.cpp buffer.cpp ${shader_cpp}
  PUBLIC octrace_core PkgConfig::EPOXY)

# One static library per folder, added in dependency order; each links only the layers
# below it, and each sees only their headers (octrace_layer), so an include of a higher
# layer fails to compile:
#   core                                    errors, files, clocks
#   shaders  (core)                         the GLSL/C++ subset headers (header-only)
#   image    (core, shaders)                tone mapping; PNG, EXR, PFM; packed textures
#   scene    (core, shaders, image)         scene JSON, mesh import, GpuScene, environment maps
#   accel    (scene)                        octree, BVH, their CPU traversal
#   gpu      (core)                         EGL context, buffers, programs, embedded shaders
#   render   (accel, gpu, image)            renderer, render job, checkpoints, ray caster
#   bench, viewer (render); app: the octrace executable on top of all.

# octrace_layer(NAME SOURCES... [PUBLIC libs...] [PRIVATE libs...]): the library
# octrace_NAME of this folder. Its include root holds only a link to this folder, so the
# folders it sees are its own and those of the layers it links.
function(octrace_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 L "" "" "SOURCES;PUBLIC;PRIVATE")
  set(root ${PROJECT_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${name} SYMBOLIC)
  if(L_SOURCES)
    add_library(octrace_${name} STATIC ${L_SOURCES})
    target_include_directories(octrace_${name} PUBLIC ${root})
    target_link_libraries(octrace_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  else()
    add_library(octrace_${name} INTERFACE)
    target_include_directories(octrace_${name} INTERFACE ${root})
    target_link_libraries(octrace_${name} INTERFACE ${L_PUBLIC})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(shaders)
add_subdirectory(image)
add_subdirectory(scene)
add_subdirectory(accel)
add_subdirectory(gpu)
add_subdirectory(render)
add_subdirectory(bench)
if(OCTRACE_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
add_subdirectory(app)
set(OCTRACE_SHADERS ${OCTRACE_SHADERS} PARENT_SCOPE)

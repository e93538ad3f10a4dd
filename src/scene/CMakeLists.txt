# octrace_scene: scene JSON, meshes through assimp (in a child process), and GpuScene, the
# flat arrays the GPU reads.
octrace_layer(scene
  SOURCES scene.cpp json_reader.cpp scene_json.cpp load_mesh.cpp isolated_call.cpp assimp_import.cpp gltf_material.cpp
          gltf_json.cpp mesh_order.cpp gpu_scene.cpp gpu_pbr.cpp environment.cpp ggx_energy.cpp
  PUBLIC octrace_core octrace_shaders octrace_image nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp ZLIB::ZLIB)

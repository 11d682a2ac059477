# bubble_geometry: glTF loading, base meshes, the CPU limit surface and patch atlas. No Vulkan,
# so the sanitizer build and the fuzz target compile just this.
add_library(bubble_geometry STATIC
  base/atomic_file.cpp
  base/input_file.cpp
  scene/gltf_animation.cpp
  scene/gltf_loader.cpp
  scene/mesh_rig.cpp
  scene/gltf_model.cpp
  scene/gltf_json.cpp
  scene/scene_settings.cpp
  scene/base_mesh.cpp
  scene/gltf_writer.cpp
  subdiv/limit_surface.cpp
  subdiv/patch_atlas.cpp
  subdiv/subdivision_surface.cpp
)
target_include_directories(bubble_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Both libraries link into the Python module too, a shared object: position-independent code,
# with calls inside them bound and inlined as in an executable.
set_target_properties(bubble_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(bubble_geometry PRIVATE -fno-semantic-interposition)
target_compile_options(bubble_geometry PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
target_include_directories(bubble_geometry PUBLIC ${CMAKE_SOURCE_DIR}/shaders)
target_link_libraries(bubble_geometry PUBLIC glm::glm TinyGLTF::TinyGLTF OpenSubdiv::osdCPU nlohmann_json::nlohmann_json)

# bubble_core: everything but the app, so tests and the headless path never link the window system.
add_library(bubble_core STATIC
  vk/check.cpp
  vk/context.cpp
  vk/device_profile.cpp
  vk/pipeline_cache.cpp
  vk/buffer.cpp
  vk/image.cpp
  vk/pipeline.cpp
  vk/frames.cpp
  vk/swapchain.cpp
  film/thin_film.cpp
  film/spectrum.cpp
  film/colorimetry.cpp
  film/film_lut.cpp
  subdiv/limit_surface_gpu.cpp
  fluid/fluid_grid.cpp
  fluid/device_limits.cpp
  fluid/fluid_state.cpp
  fluid/moving_surface.cpp
  fluid/flow_bounds.cpp
  fluid/step_plan.cpp
  fluid/state_fields.cpp
  fluid/cpu_solver.cpp
  fluid/multigrid_schedule.cpp
  fluid/fluid_pipelines.cpp
  fluid/gpu_fluid_resources.cpp
  fluid/gpu_solver.cpp
  fluid/gpu_solver_state.cpp
  burst/cpu_burst.cpp
  burst/gpu_burst.cpp
  burst/burst_clock.cpp
  burst/film_burst.cpp
  render/image_output.cpp
  render/film_plot.cpp
  render/trace_plot.cpp
  render/legend.cpp
  render/film_textures.cpp
  render/camera.cpp
  render/detail_levels.cpp
  render/highlight_reach.cpp
  render/environment_map.cpp
  render/bubble_renderer.cpp
  render/bubble_pipelines.cpp
  export/thickness_atlas.cpp
  export/film_mesh.cpp
  export/film_gltf.cpp
  simulation/simulation_settings.cpp
  simulation/simulation.cpp
  simulation/shape_dynamics.cpp
  simulation/film_shapes.cpp
  ${BUBBLE_EMBEDDED_SHADERS_SOURCE}
)
set_source_files_properties(${BUBBLE_EMBEDDED_SHADERS_SOURCE} PROPERTIES OBJECT_DEPENDS "${BUBBLE_EMBEDDED_SHADER_FILES}")
# The table bake's inner loops are written to vectorise.
set_source_files_properties(film/film_lut.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fopenmp-simd")
# The CPU reference runs the shared kernels cell by cell: at -O2 GCC stops inlining the
# diffusion's vec4 kernels into the loop once they grow (docs/performance.md: what that cost).
set_source_files_properties(fluid/cpu_solver.cpp burst/cpu_burst.cpp PROPERTIES COMPILE_OPTIONS "-O3")
target_include_directories(bubble_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/shaders ${BUBBLE_GENERATED_DIR})
target_compile_definitions(bubble_core PUBLIC BUBBLE_COLORD_DIR="${BUBBLE_COLORD_DIR}" PRIVATE BUBBLE_VERSION="${PROJECT_VERSION}")
target_compile_options(bubble_core PRIVATE -Wall -Wextra -Wno-missing-field-initializers -fno-semantic-interposition)
set_target_properties(bubble_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(bubble_core PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
                                         OpenImageIO::OpenImageIO Threads::Threads
                                         bubble_geometry)
add_dependencies(bubble_core bubble_shaders)

# The command-line parser on its own, so unit tests can use it without the window system.
add_library(bubble_cli STATIC app/cli.cpp app/output_files.cpp app/standard_output.cpp)
target_include_directories(bubble_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bubble
  app/main.cpp
  app/info.cpp
  app/bench.cpp
  app/render.cpp
  app/view.cpp
  app/viewer_panel.cpp
  app/film.cpp
  app/mesh.cpp
  app/export.cpp
  app/simulate.cpp
  app/scene_setup.cpp
)
target_compile_definitions(bubble PRIVATE BUBBLE_VERSION="${PROJECT_VERSION}"
                                         BUBBLE_DEFAULT_SCENE="${CMAKE_SOURCE_DIR}/scenes/cube.gltf"
                                         BUBBLE_TINYGLTF_VERSION="${TinyGLTF_VERSION}")
target_compile_options(bubble PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
target_link_libraries(bubble PRIVATE bubble_core bubble_cli glfw ImGui::ImGui)

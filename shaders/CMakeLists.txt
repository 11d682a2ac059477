# OpenSubdiv's patch-basis GLSL, written by a small host tool so shaders can #include it.
add_executable(osd_patch_basis_glsl ${CMAKE_SOURCE_DIR}/tools/osd_patch_basis_glsl.cpp)
target_link_libraries(osd_patch_basis_glsl PRIVATE OpenSubdiv::osdGPU)
add_custom_command(
  OUTPUT ${BUBBLE_GENERATED_DIR}/osd_patch_basis.glsl
  COMMAND ${CMAKE_COMMAND} -E make_directory ${BUBBLE_GENERATED_DIR}
  COMMAND osd_patch_basis_glsl ${BUBBLE_GENERATED_DIR}/osd_patch_basis.glsl
  DEPENDS osd_patch_basis_glsl
  COMMENT "OpenSubdiv patch-basis GLSL")

# Every shaders/**/name.stage.glsl becomes build/shaders/**/name.stage.spv.
file(GLOB_RECURSE BUBBLE_SHADER_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.glsl)
bubble_compile_shaders(bubble_shaders ${BUBBLE_SHADER_SOURCES})

# Every shaders/**/name.stage.glsl becomes build/shaders/**/name.stage.spv.
file(GLOB_RECURSE BUBBLE_SHADER_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.glsl)
bubble_compile_shaders(bubble_shaders ${BUBBLE_SHADER_SOURCES})

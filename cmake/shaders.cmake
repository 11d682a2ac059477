# GLSL sources are named name.stage.glsl and compile to ${CMAKE_BINARY_DIR}/shaders/<path>/name.stage.spv.
# glslangValidator writes a depfile, so editing an included header rebuilds its includers.
set(BUBBLE_SHADER_OUTPUT_DIR ${CMAKE_BINARY_DIR}/shaders)
set(BUBBLE_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)



function(bubble_compile_shaders target)
  set(outputs "")
  foreach(src IN LISTS ARGN)
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR}/shaders ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    string(REGEX REPLACE "\\.glsl$" "" rel_base ${rel})
    get_filename_component(stage_ext ${rel_base} LAST_EXT)
    string(SUBSTRING ${stage_ext} 1 -1 stage)
    set(out ${BUBBLE_SHADER_OUTPUT_DIR}/${rel_base}.spv)
    get_filename_component(out_dir ${out} DIRECTORY)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND Vulkan::glslangValidator -V --target-env vulkan1.3 -S ${stage} -g
              -I${CMAKE_SOURCE_DIR}/shaders -I${BUBBLE_GENERATED_DIR} --depfile ${out}.d
              -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      MAIN_DEPENDENCY ${src}
      DEPENDS ${BUBBLE_GENERATED_DIR}/osd_patch_basis.glsl
      DEPFILE ${out}.d
      COMMENT "GLSL ${rel}"
      VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  add_custom_target(${target} ALL DEPENDS ${outputs})
endfunction()

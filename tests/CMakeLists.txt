include(GoogleTest)
add_compile_definitions(BUBBLE_SCENES_DIR="${CMAKE_SOURCE_DIR}/scenes" BUBBLE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
                        BUBBLE_ARTIFACT_DIR="${CMAKE_BINARY_DIR}/test-artifacts")

# Every test runs with the validation layer on; a GPU test fails on any validation error.
# Tests keep their pipeline cache in the build folder, not the user's.
set(BUBBLE_TEST_ENV "BUBBLE_VALIDATE=1" "XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/test-cache")

add_executable(bubble_unit_tests
  unit/cli_test.cpp
  unit/image_output_test.cpp
  unit/film_test.cpp
  unit/fluid_test.cpp
  unit/film_physics_test.cpp
  unit/burst_test.cpp
  unit/detail_levels_test.cpp
  unit/device_requirements_test.cpp
  unit/simulation_test.cpp
  unit/shape_dynamics_test.cpp
)
target_include_directories(bubble_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bubble_unit_tests PRIVATE bubble_core bubble_cli GTest::gtest_main)
gtest_discover_tests(bubble_unit_tests DISCOVERY_MODE PRE_TEST PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}" LABELS cpu)

# The loader and surface tests on their own: the sanitizer build compiles only these.
add_executable(bubble_loader_tests unit/mesh_test.cpp unit/mesh_rig_test.cpp unit/scene_settings_test.cpp)
target_include_directories(bubble_loader_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bubble_loader_tests PRIVATE bubble_geometry GTest::gtest_main)
gtest_discover_tests(bubble_loader_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cpu)

if(BUBBLE_FUZZ)
  add_executable(bubble_gltf_fuzz fuzz/gltf_loader_fuzz.cpp ${CMAKE_SOURCE_DIR}/renderer/fluid/fluid_state.cpp
                                  ${CMAKE_SOURCE_DIR}/renderer/fluid/state_fields.cpp)
  target_compile_options(bubble_gltf_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(bubble_gltf_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(bubble_gltf_fuzz PRIVATE bubble_geometry)
endif()

add_executable(bubble_gpu_tests
  gpu/vk_core_test.cpp
  gpu/film_lut_gpu_test.cpp
  gpu/limit_surface_gpu_test.cpp
  gpu/fluid_gpu_test.cpp
  gpu/render_test.cpp
  gpu/burst_gpu_test.cpp
  gpu/simulation_gpu_test.cpp
)
target_include_directories(bubble_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bubble_gpu_tests PRIVATE bubble_core GTest::gtest_main)
gtest_discover_tests(bubble_gpu_tests DISCOVERY_MODE PRE_TEST PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}" LABELS gpu)

# The real binary on good and bad input.
add_test(NAME cli.end_to_end COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:bubble>)
add_test(NAME cli.broken_gltf COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/broken_gltf_test.sh $<TARGET_FILE:bubble>
         ${CMAKE_SOURCE_DIR}/scenes)
add_test(NAME cli.faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_test.sh $<TARGET_FILE:bubble> ${CMAKE_SOURCE_DIR}/scenes)
# The second round of faults, by area: what is read, what is written, the flow's bounds.
foreach(area reads writes flow)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_${area}.sh)
        add_test(NAME cli.faults.${area} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_${area}.sh $<TARGET_FILE:bubble>
                 ${CMAKE_SOURCE_DIR}/scenes)
        set_tests_properties(cli.faults.${area} PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 300)
    endif()
endforeach()
# Every pipeline's shader statistics on RADV's null hardware (skipped without RADV).
add_test(NAME cli.pipelines COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipelines_test.sh $<TARGET_FILE:bubble>)
set_tests_properties(cli.pipelines PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME cli.pipeline_cache COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline_cache_test.sh $<TARGET_FILE:bubble>)
set_tests_properties(cli.pipeline_cache PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 300)
# The loader tests under ASan+UBSan, and the loader fuzzed for a while, in a build of their own.
add_test(NAME loader.sanitized_and_fuzzed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/sanitized_loader_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/sanitized)
set_tests_properties(loader.sanitized_and_fuzzed PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
add_test(NAME cli.export COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_test.sh $<TARGET_FILE:bubble> ${CMAKE_SOURCE_DIR}/scenes
         ${CMAKE_SOURCE_DIR}/tools/web)
add_test(NAME cli.films COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/films_test.sh $<TARGET_FILE:bubble> ${CMAKE_SOURCE_DIR}/scenes)
add_test(NAME cli.shape COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/shape_test.sh $<TARGET_FILE:bubble> ${CMAKE_SOURCE_DIR}/scenes)
add_test(NAME cli.animated_mesh COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/animated_mesh_test.sh $<TARGET_FILE:bubble>
         ${CMAKE_SOURCE_DIR}/scenes)
set_tests_properties(cli.animated_mesh PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}" TIMEOUT 300)
# The viewer in a real X window (Xvfb), its presented frames checked in a screenshot.
add_test(NAME window.xvfb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/window/window_test.sh $<TARGET_FILE:bubble>)
set_tests_properties(cli.end_to_end cli.broken_gltf cli.faults cli.export cli.films cli.shape window.xvfb PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 300)

# docs/cli.md is what the program's help says.
add_test(NAME docs.cli_reference COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/cli_reference.py $<TARGET_FILE:bubble>
         --check ${CMAKE_SOURCE_DIR}/docs/cli.md)
# docs/scene-format.md's keys are the ones the loader reads.
add_test(NAME docs.scene_keys COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/scene_keys_test.py $<TARGET_FILE:bubble> ${CMAKE_SOURCE_DIR})
set_tests_properties(docs.cli_reference docs.scene_keys PROPERTIES ENVIRONMENT "${BUBBLE_TEST_ENV}")
# The Python module through pytest, run from a folder of its own (it carries its shaders).
if(BUBBLE_BUILD_PYTHON)
  add_test(NAME python.module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.module PROPERTIES TIMEOUT 300 ENVIRONMENT
                       "${BUBBLE_TEST_ENV};PYTHONPATH=${CMAKE_BINARY_DIR}/python;BUBBLE_EXECUTABLE=$<TARGET_FILE:bubble>;BUBBLE_SCENES_DIR=${CMAKE_SOURCE_DIR}/scenes")
endif()

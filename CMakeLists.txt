cmake_minimum_required(VERSION 3.25)
project(bubble VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# The executable lands at build/bubble, where the README and the scripts expect it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(BUBBLE_BUILD_TESTS "Build the test suite" ON)
option(BUBBLE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUBBLE_FUZZ "Build the glTF loader fuzz target (clang with libFuzzer)" OFF)
if(BUBBLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/dependencies.cmake)
include(cmake/shaders.cmake)

add_subdirectory(shaders)
add_subdirectory(renderer)

if(BUBBLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

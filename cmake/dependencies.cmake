# Every dependency comes from a Debian 12 package (scripts/deps.txt); see third_party_notes.md.
find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glfw3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(GTest CONFIG)

# OpenImageIO's exported interface names /usr/include/opencv4, which Debian does not ship;
# drop entries that do not exist or CMake stops at generate time.
find_package(OpenImageIO CONFIG REQUIRED)
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing "")
foreach(_dir IN LISTS _oiio_includes)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_existing "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")

find_package(TinyGLTF CONFIG REQUIRED)

# Dear ImGui (libimgui-dev): a static library with its GLFW and Vulkan backends built in;
# it uses stb (libstb-dev) for its font atlas.
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(IMGUI_LIBRARY libimgui.a imgui REQUIRED)
add_library(ImGui::ImGui STATIC IMPORTED)
set_target_properties(ImGui::ImGui PROPERTIES IMPORTED_LOCATION ${IMGUI_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${IMGUI_INCLUDE_DIR}
                      INTERFACE_LINK_LIBRARIES "glfw;Vulkan::Vulkan;stb")

# OpenSubdiv's exported targets name static libraries Debian does not ship: declare our own.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/version.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY osdCPU REQUIRED)
find_library(OPENSUBDIV_GPU_LIBRARY osdGPU REQUIRED)
add_library(OpenSubdiv::osdCPU SHARED IMPORTED)
set_target_properties(OpenSubdiv::osdCPU PROPERTIES IMPORTED_LOCATION ${OPENSUBDIV_CPU_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${OPENSUBDIV_INCLUDE_DIR})
add_library(OpenSubdiv::osdGPU SHARED IMPORTED)
set_target_properties(OpenSubdiv::osdGPU PROPERTIES IMPORTED_LOCATION ${OPENSUBDIV_GPU_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${OPENSUBDIV_INCLUDE_DIR}
                      INTERFACE_LINK_LIBRARIES OpenSubdiv::osdCPU)

# Spectral data (CIE colour matching functions, illuminants) from Debian's colord-data.
set(BUBBLE_COLORD_DIR "/usr/share/colord" CACHE PATH "Where colord-data keeps its CGATS files")

# The Python module (pybind11-dev) against Debian's Python, whose numpy (python3-numpy) and pytest
# (python3-pytest) the module and its tests use; a Python of one's own can be named with
# -DPython3_EXECUTABLE=...
if(BUBBLE_BUILD_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
endif()

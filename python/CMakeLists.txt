# The Python module: build/python/bubble.*.so, `PYTHONPATH=build/python python3 -c 'import bubble'`.
pybind11_add_module(bubble_python MODULE bubble_module.cpp)
set_target_properties(bubble_python PROPERTIES OUTPUT_NAME bubble LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_options(bubble_python PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
target_link_libraries(bubble_python PRIVATE bubble_core)

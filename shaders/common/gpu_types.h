// Included by C++ and GLSL: the types push-constant and buffer structs are written in.
// Push-constant blocks use std430 layout: put vec4s first, then scalars.
#ifndef BUBBLE_COMMON_GPU_TYPES_H
#define BUBBLE_COMMON_GPU_TYPES_H

#ifdef __cplusplus
#include <bit>
#include <cstdint>
#include <glm/glm.hpp>
#define BUBBLE_GPU_BEGIN namespace bubble::gpu { using uint = uint32_t; using glm::vec2; using glm::vec3; using glm::vec4; using glm::ivec2; using glm::ivec3; using glm::mat4; using glm::uvec4; using glm::clamp;
#define BUBBLE_GPU_END }
#define BUBBLE_CONST constexpr
#define BUBBLE_INLINE inline // a function both languages compile, in a header
#define BUBBLE_IN(T) const T& // a large struct argument: GLSL copies in, C++ need not
#else
#define BUBBLE_GPU_BEGIN
#define BUBBLE_GPU_END
#define BUBBLE_CONST const
#define BUBBLE_INLINE
#define BUBBLE_IN(T) T
#endif

#ifdef __cplusplus
namespace bubble::gpu {
inline uint32_t floatBitsToUint(float x) { return std::bit_cast<uint32_t>(x); } // GLSL's, for the shared kernels
inline float uintBitsToFloat(uint32_t x) { return std::bit_cast<float>(x); }
}
#endif
BUBBLE_GPU_BEGIN
// NaN by its bits (exponent all ones, mantissa not zero): a compiler that assumes no NaNs
// (fast math, some drivers) folds `x != x` and isnan() away, never an integer test.
BUBBLE_INLINE bool isNan(float x) {
    uint bits = floatBitsToUint(x);
    return (bits & 0x7f800000u) == 0x7f800000u && (bits & 0x007fffffu) != 0u;
}
BUBBLE_GPU_END

#endif

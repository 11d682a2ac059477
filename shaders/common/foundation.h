// Layouts shared by the foundation's kernels and draws and their C++ callers.
#ifndef BUBBLE_COMMON_FOUNDATION_H
#define BUBBLE_COMMON_FOUNDATION_H
#include "gpu_types.h"

#define BUBBLE_SAXPY_WORKGROUP 64

BUBBLE_GPU_BEGIN

// test/saxpy.comp: out[i] = a * x[i] + y[i]
struct SaxpyPush {
    float a;
    uint count;
};

// test/solid.vert + frag: positions from a vertex buffer, one colour
struct SolidPush {
    vec4 color;
};

// test/sample_film_lut.comp: samples both film tables at (thickness, cos theta, lod) queries
struct SampleFilmLutPush {
    vec4 lut_info; // as gpu::filmLutUv takes
    uint count;
};

BUBBLE_GPU_END
#endif

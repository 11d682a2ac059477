// Layouts of the limit-surface evaluator, shared by C++ and GLSL.
#ifndef BUBBLE_COMMON_SUBDIV_H
#define BUBBLE_COMMON_SUBDIV_H
#include "gpu_types.h"

#define BUBBLE_LIMIT_WORKGROUP 64

BUBBLE_GPU_BEGIN

// One (patch, u, v) sample, located in the patch table on the CPU once.
struct LimitSampleRecord {
    int patch_type; // OSD_PATCH_DESCRIPTOR_REGULAR or _GREGORY_BASIS
    uint param0;    // Far::PatchParam bit fields
    uint param1;
    int cv_offset;  // first of the patch's control-vertex indices
    float u;        // in the ptex face's frame
    float v;
    float pad0;
    float pad1;
};

struct LimitSurfacePush {
    uint sample_count;
};

struct PatchPointsPush {
    uint point_count;
};

BUBBLE_GPU_END
#endif

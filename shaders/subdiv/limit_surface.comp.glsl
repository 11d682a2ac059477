#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/subdiv.h"
#include "osd_patch_basis.glsl"

// Limit position and first derivatives at a set of (patch, u, v) samples, from OpenSubdiv's
// patch basis (regular B-spline and Gregory end-cap patches).
layout(local_size_x = BUBBLE_LIMIT_WORKGROUP) in;
layout(set = 0, binding = 0) readonly buffer Points { vec4 points[]; };       // patch points
layout(set = 0, binding = 1) readonly buffer CvIndices { int cv_indices[]; };
layout(set = 0, binding = 2) readonly buffer Samples { LimitSampleRecord samples[]; };
layout(set = 0, binding = 3) writeonly buffer Results { vec4 results[]; };    // P, dP/du, dP/dv
layout(push_constant) uniform Push { LimitSurfacePush pc; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.sample_count) return;
    LimitSampleRecord s = samples[i];
    float wP[20], wDs[20], wDt[20], wDss[20], wDst[20], wDtt[20];
    OsdPatchParam param = OsdPatchParamInit(int(s.param0), int(s.param1), 0.0);
    int n = OsdEvaluatePatchBasis(s.patch_type, param, s.u, s.v, wP, wDs, wDt, wDss, wDst, wDtt);
    vec3 p = vec3(0.0), du = vec3(0.0), dv = vec3(0.0);
    for (int k = 0; k < n; ++k) {
        vec3 cv = points[cv_indices[s.cv_offset + k]].xyz;
        p += wP[k] * cv;
        du += wDs[k] * cv;
        dv += wDt[k] * cv;
    }
    results[3 * i] = vec4(p, 1.0);
    results[3 * i + 1] = vec4(du, 0.0);
    results[3 * i + 2] = vec4(dv, 0.0);
}

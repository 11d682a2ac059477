// Buffers of every burst pass (one set layout, burst.h's bindings) and the accessors its
// kernels read through (burst_access.h). Storage buffers throughout: the burst runs a few
// passes a frame, and only while a film bursts.
#ifndef BUBBLE_BURST_BINDINGS_H
#define BUBBLE_BURST_BINDINGS_H
#include "common/burst.h"
#include "common/fluid.h"
#include "common/burst_access.h"

layout(local_size_x = BUBBLE_FLUID_TILE, local_size_y = BUBBLE_FLUID_TILE) in;

layout(set = 0, binding = BUBBLE_BURST_BINDING_IN) readonly buffer BurstIn { vec4 burst_in[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_OUT) writeonly buffer BurstOut { vec4 burst_out[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_FILM) readonly buffer Film { vec4 film[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_COUNTS) buffer Counts { BurstCounts counts; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_CELL_POS) readonly buffer CellPos { vec4 cell_pos[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_EDGES) readonly buffer Edges { uvec4 edges[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_GHOSTS) readonly buffer Ghosts { GhostEntry ghosts[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_SOURCES) readonly buffer Sources { GhostSource sources[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_DRAW) writeonly buffer Draw { vec4 drawn[]; };
layout(set = 0, binding = BUBBLE_BURST_BINDING_CELL_NORMAL) readonly buffer CellNormal { vec4 cell_normal[]; };
layout(push_constant) uniform Push { BurstPush pc; };

vec4 loadBurst(int i) { return burst_in[i]; }
vec4 loadFilm(int i) { return film[i]; }
vec4 loadCellPosition(int i) { return cell_pos[i]; }
vec4 loadCellNormal(int i) { return cell_normal[i]; }
uvec4 loadPatchEdges(int patch_id) { return edges[patch_id]; }
GhostEntry loadGhostEntry(uint k) { return ghosts[k]; }
GhostSource loadGhostSource(uint k) { return sources[k]; }

#include "common/burst_kernels.h"

// A 1-D dispatch (ghost entries, every cell): this invocation's number.
uint flatInvocation() { return gl_WorkGroupID.x * BUBBLE_FLUID_WORKGROUP + gl_LocalInvocationIndex; }

// A dispatch over the interior cells has invocation (x, y, patch); false past the patch's edge.
bool interiorCell(out ivec3 c) {
    c = ivec3(int(gl_GlobalInvocationID.z), int(gl_GlobalInvocationID.x), int(gl_GlobalInvocationID.y));
    return gl_GlobalInvocationID.x < pc.n && gl_GlobalInvocationID.y < pc.n;
}

#endif // BUBBLE_BURST_BINDINGS_H

// Stencil passes over a level's interior cells a column at a time: invocation (x, y, patch)
// covers the kColumnRows cells (x, R y + r), r < R, of the patch that lie below its top
// edge. Lavapipe fetches texels for a row of invocations at once but cannot share them between
// neighbours: a pass of one cell an invocation loads each value of the 9-point stencil nine
// times, a column loads the 3 x (R + 2) values and 2 x (R + 1) stencils around it once, and
// then computes each cell with the shared kernels (laplacianOf, the *Of forms), which the CPU
// reference calls with what it loads per cell. The diffusion's sweeps, the multigrid's interior
// passes, the film's operator and the projection's two passes take columns.
#ifndef BUBBLE_FLUID_COLUMNS_H
#define BUBBLE_FLUID_COLUMNS_H
// [[unroll]]: lavapipe's compiler leaves some loops of constant trip count (even of one
// iteration) rolled, and the arrays they index in memory.
#extension GL_EXT_control_flow_attributes : require

// Cells a column: the device profile's (vk/device_profile.h; fluid_pipelines.cpp sets it), 1 to
// BUBBLE_FLUID_ROWS. A GPU keeps the column's windows in registers: one cell an invocation keeps
// them few. The arrays are sized for BUBBLE_FLUID_ROWS (glslang copies no struct of arrays sized
// by a specialization constant) and the loops run to kColumnRows: the compiler drops the rest.
layout(constant_id = 4) const int kColumnRows = BUBBLE_FLUID_ROWS;

struct Column {
    int first; // the index of its lowest cell
    int rows;  // how many cells it has (0: the invocation is past the patch's edge)
};

// The invocation's column; one past the patch's edge has no rows and starts at a cell of the
// patch, so that what it loads (and does not use) lies within the level.
Column interiorColumn(uint n, uint base) {
    uint x = gl_GlobalInvocationID.x, y = uint(kColumnRows) * gl_GlobalInvocationID.y;
    int rows = x < n && y < n ? min(kColumnRows, int(n - y)) : 0;
    return Column(int(base) + fluidIndex(n, int(gl_GlobalInvocationID.z), int(min(x, n - 1u)), int(min(y, n - 1u))), rows);
}

// The cell of row r of the column, r < rows; past them the last. A pass computes every row
// in an unrolled loop and then stores those the column has: a loop that stops at `rows` keeps
// its arrays in memory, and loads that follow a store are not shared; either took a diffusion
// sweep several times as long.
int columnCell(Column c, int r, int stride) { return c.first + min(r, max(c.rows - 1, 0)) * stride; }

// The values of a field in the three columns from the row below the column's first cell to
// the row above its last (window row w: cell row w - 1, clamped to stay in the patch), and the
// stencils of the column and of its right neighbour from its first row to the row above its last.
#define BUBBLE_COLUMN_WINDOW(T, NAME)                                                                       \
    struct NAME {                                                                                           \
        T left[BUBBLE_FLUID_ROWS + 2], middle[BUBBLE_FLUID_ROWS + 2], right[BUBBLE_FLUID_ROWS + 2];         \
        vec4 stencil[BUBBLE_FLUID_ROWS + 1], stencil_right[BUBBLE_FLUID_ROWS + 1];                          \
    };
BUBBLE_COLUMN_WINDOW(float, ScalarWindow)
BUBBLE_COLUMN_WINDOW(vec4, VectorWindow)
#undef BUBBLE_COLUMN_WINDOW

#define BUBBLE_LOAD_VALUES(WINDOW, c, stride, offset, LOAD)                                                 \
    [[unroll]] for (int w = 0; w < kColumnRows + 2; ++w) {                                             \
        int j = c.first + (min(w, c.rows + 1) - 1) * stride + offset;                                        \
        WINDOW.left[w] = LOAD(j - 1);                                                                        \
        WINDOW.middle[w] = LOAD(j);                                                                          \
        WINDOW.right[w] = LOAD(j + 1);                                                                       \
    }
#define BUBBLE_LOAD_WINDOW(WINDOW, c, stride, offset, LOAD, STENCIL)                                        \
    BUBBLE_LOAD_VALUES(WINDOW, c, stride, offset, LOAD)                                                      \
    [[unroll]] for (int w = 0; w < kColumnRows + 1; ++w) {                                             \
        int j = c.first + min(w, c.rows) * stride;                                                           \
        WINDOW.stencil[w] = STENCIL(j);                                                                      \
        WINDOW.stencil_right[w] = STENCIL(j + 1);                                                            \
    }

// The iterate and the operator around a column of a multigrid level.
ScalarWindow iterateWindow(Column c, int stride) {
    ScalarWindow window;
    BUBBLE_LOAD_WINDOW(window, c, stride, 0, loadIterate, loadOperator)
    return window;
}

// A state plane (its offset) and the grid's stencil around a column of the grid.
VectorWindow stateWindow(Column c, int stride, int offset) {
    VectorWindow window;
    BUBBLE_LOAD_WINDOW(window, c, stride, offset, loadState, loadStencil)
    return window;
}

// What the projection reads around a column of the grid (fluid_kernels.h's ProjectionAround):
// the state with the grid's stencils, the pressure with the operator's, the height, and the
// metric factors of the cells' left and right faces (a row each) and bottom faces (to the row
// above the last).
struct ProjectionWindows {
    VectorWindow state;
    ScalarWindow pressure;
    ScalarWindow height; // its values only: the stencils are the state window's
    float face_left[BUBBLE_FLUID_ROWS], face_right[BUBBLE_FLUID_ROWS], face_bottom[BUBBLE_FLUID_ROWS + 1];
};

ProjectionWindows projectionWindows(Column c, int stride) {
    ProjectionWindows windows;
    windows.state = stateWindow(c, stride, 0);
    windows.pressure = iterateWindow(c, stride);
    BUBBLE_LOAD_VALUES(windows.height, c, stride, 0, loadCellHeight)
    [[unroll]] for (int r = 0; r < kColumnRows; ++r) {
        int i = columnCell(c, r, stride);
        windows.face_left[r] = loadFaceU(i).y;
        windows.face_right[r] = loadFaceU(i + 1).y;
    }
    [[unroll]] for (int r = 0; r < kColumnRows + 1; ++r) windows.face_bottom[r] = loadFaceV(c.first + min(r, c.rows) * stride).y;
    return windows;
}

// ProjectionAround of row r of the column.
ProjectionAround aroundInWindows(ProjectionWindows v, int r) {
    ProjectionAround a;
    [[unroll]] for (int dy = 0; dy < 3; ++dy) {
        a.state[3 * dy] = v.state.left[r + dy];
        a.state[3 * dy + 1] = v.state.middle[r + dy];
        a.state[3 * dy + 2] = v.state.right[r + dy];
        a.pressure[3 * dy] = v.pressure.left[r + dy];
        a.pressure[3 * dy + 1] = v.pressure.middle[r + dy];
        a.pressure[3 * dy + 2] = v.pressure.right[r + dy];
        a.height[3 * dy] = v.height.left[r + dy];
        a.height[3 * dy + 1] = v.height.middle[r + dy];
        a.height[3 * dy + 2] = v.height.right[r + dy];
    }
    a.op[0] = v.pressure.stencil[r];
    a.op[1] = v.pressure.stencil_right[r];
    a.op[2] = v.pressure.stencil[r + 1];
    a.op[3] = v.pressure.stencil_right[r + 1];
    a.coef[0] = v.state.stencil[r];
    a.coef[1] = v.state.stencil_right[r];
    a.coef[2] = v.state.stencil[r + 1];
    a.coef[3] = v.state.stencil_right[r + 1];
    a.faces = vec4(v.face_left[r], v.face_right[r], v.face_bottom[r], v.face_bottom[r + 1]);
    return a;
}
#undef BUBBLE_LOAD_WINDOW
#undef BUBBLE_LOAD_VALUES

// The Laplace-Beltrami form (laplacian.h) at row r of the column.
#define BUBBLE_WINDOW_FORM(T, WINDOW)                                                                      \
    T windowForm(WINDOW v, int r) {                                                                          \
        return laplacianOf(v.middle[r + 1], v.left[r + 1], v.right[r + 1], v.middle[r], v.middle[r + 2],     \
                           v.left[r], v.right[r], v.left[r + 2], v.right[r + 2], v.stencil[r],               \
                           v.stencil_right[r], v.stencil[r + 1], v.stencil_right[r + 1]);                    \
    }
BUBBLE_WINDOW_FORM(float, ScalarWindow)
BUBBLE_WINDOW_FORM(vec4, VectorWindow)
#undef BUBBLE_WINDOW_FORM

// The multigrid's residual b - A x at row r (cell i) of the column.
float windowResidual(ScalarWindow v, int r, int i) { return multigridResidualOf(loadRhs(i), windowForm(v, r), v.stencil[r], v.middle[r + 1]); }

// One damped Jacobi sweep there (multigridSmoothFrom), and the residual before it.
float windowSmooth(ScalarWindow v, int r, int i, float omega, out float residual) {
    residual = windowResidual(v, r, i);
    return v.middle[r + 1] +
           omega * residual * multigridInverseDiagonalOf(omega, v.stencil[r], v.stencil_right[r], v.stencil[r + 1], v.stencil_right[r + 1]);
}

// A restriction's right-hand sides for the interior column of the level of m where the finer
// level has twice its cells a side: coarse cell (X, Y) holds fine cells 2X, 2X + 1 by 2Y, 2Y + 1
// (multigrid_kernels.h's ownedFineRange), so the column's fine cells are two columns of 2R,
// each loaded as two windows (restrictedResidual computes the same sums cell by cell).
void halvedResiduals(MultigridPush m, Column coarse, out float sums[BUBBLE_FLUID_ROWS]) {
    int x = int(gl_GlobalInvocationID.x), y = kColumnRows * int(gl_GlobalInvocationID.y), p = int(gl_GlobalInvocationID.z);
    int fine_stride = fluidStride(m.other_n);
    [[unroll]] for (int r = 0; r < kColumnRows; ++r) sums[r] = 0.0;
    [[unroll]] for (int half_ = 0; half_ < 2; ++half_) {
        int fine_y = min(2 * y + kColumnRows * half_, int(m.other_n) - 1);
        int rows = clamp(2 * coarse.rows - kColumnRows * half_, 0, kColumnRows);
        Column left = Column(int(m.other_base) + fluidIndex(m.other_n, p, 2 * x, fine_y), rows);
        Column right = Column(left.first + 1, rows);
        ScalarWindow left_window = iterateWindow(left, fine_stride), right_window = iterateWindow(right, fine_stride);
        // Summed in restrictedResidual's order: along x, then y.
        [[unroll]] for (int q = 0; q < kColumnRows; ++q) {
            int r = (kColumnRows * half_ + q) / 2;
            sums[r] += windowResidual(left_window, q, columnCell(left, q, fine_stride));
            sums[r] += windowResidual(right_window, q, columnCell(right, q, fine_stride));
        }
    }
}

#endif // BUBBLE_FLUID_COLUMNS_H

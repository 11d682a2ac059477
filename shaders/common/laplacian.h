// The symmetric Laplace-Beltrami stencil, for fluid_kernels.h and multigrid_kernels.h. Indices
// may point into any multigrid level: neighbours are found through that level's stride.
//
// The operator comes from the quadratic form
//   E(f) = 1/2 sum_u-faces a11 (df)^2 + 1/2 sum_v-faces a22 (df)^2 + sum_corners a12 Du Dv
// (a = sqrt(g) g^ab at faces and corners, Du and Dv the corner's averaged differences), so its
// matrix A = dE/df is symmetric; L f = -N^2 (A f) / sqrt(g).
#ifndef BUBBLE_COMMON_LAPLACIAN_H
#define BUBBLE_COMMON_LAPLACIAN_H
#include "fluid.h"
#include "fluid_access.h"

// (A f)_i from the values around cell i (left, right, bottom, top and the four corners) and
// the stencils of the cell and of its right, top and top-right neighbours, for a field of type
// T. GLSL has no templates: the form is written once here and defined below for float (the
// multigrid's iterate, the film's surfactant) and vec4 (the state's diffusion). Passes that
// cover a column of cells load each value once and call it per cell (fluid/columns.h).
// Corners: bottom-left (this cell is up-right of it), bottom-right, top-left, top-right. Du, Dv
// at each: differences averaged over the corner's four cells; d(Du Dv)/df_i = Dv dDu/df_i +
// Du dDv/df_i with dDu/df_i, dDv/df_i = +-1/2 by side.
#define BUBBLE_LAPLACIAN_OF(T)                                                                                    \
    T laplacianOf(T f, T fl, T fr, T fb, T ft, T fbl, T fbr, T ftl, T ftr, vec4 c, vec4 right, vec4 top,        \
                  vec4 top_right) {                                                                               \
        T result = c.x * (f - fl) + right.x * (f - fr) + c.y * (f - fb) + top.y * (f - ft);                        \
        T du_bl = 0.5f * ((f - fl) + (fb - fbl)), dv_bl = 0.5f * ((f - fb) + (fl - fbl));                         \
        T du_br = 0.5f * ((fr - f) + (fbr - fb)), dv_br = 0.5f * ((fr - fbr) + (f - fb));                         \
        T du_tl = 0.5f * ((ft - ftl) + (f - fl)), dv_tl = 0.5f * ((ftl - fl) + (ft - f));                         \
        T du_tr = 0.5f * ((ftr - ft) + (fr - f)), dv_tr = 0.5f * ((ftr - fr) + (ft - f));                         \
        result += c.z * 0.5f * (dv_bl + du_bl) + right.z * 0.5f * (du_br - dv_br) + top.z * 0.5f * (dv_tl - du_tl) - \
                  top_right.z * 0.5f * (dv_tr + du_tr);                                                            \
        return result;                                                                                             \
    }
BUBBLE_LAPLACIAN_OF(float)
BUBBLE_LAPLACIAN_OF(vec4)
#undef BUBBLE_LAPLACIAN_OF

// The form at cell i of a field read by LOAD(i + offset) (a state plane's offset; the stencil,
// read by STENCIL, is the cell's).
#define BUBBLE_LAPLACIAN_FORM(T, NAME, LOAD, STENCIL)                                                         \
    T NAME(uint n, int i, int offset) {                                                                       \
        int s = fluidStride(n), j = i + offset;                                                               \
        return laplacianOf(LOAD(j), LOAD(j - 1), LOAD(j + 1), LOAD(j - s), LOAD(j + s), LOAD(j - s - 1),      \
                           LOAD(j - s + 1), LOAD(j + s - 1), LOAD(j + s + 1), STENCIL(i), STENCIL(i + 1),     \
                           STENCIL(i + s), STENCIL(i + s + 1));                                               \
    }

BUBBLE_LAPLACIAN_FORM(float, laplacianForm, loadIterate, loadOperator)
BUBBLE_LAPLACIAN_FORM(vec4, stateLaplacianForm, loadState, loadStencil)
#undef BUBBLE_LAPLACIAN_FORM

#endif // BUBBLE_COMMON_LAPLACIAN_H

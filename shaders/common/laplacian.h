// The symmetric Laplace-Beltrami stencil, for fluid_kernels.h and multigrid_kernels.h. The
// includer defines FIELD(i), FIELD_T (float or vec4) and COEF(i) (see fluid.h). Indices may
// point into any multigrid level: neighbours are found through that level's stride.
//
// The operator comes from the quadratic form
//   E(f) = 1/2 sum_u-faces a11 (df)^2 + 1/2 sum_v-faces a22 (df)^2 + sum_corners a12 Du Dv
// (a = sqrt(g) g^ab at faces and corners, Du and Dv the corner's averaged differences), so its
// matrix A = dE/df is symmetric; L f = -N^2 (A f) / sqrt(g).

// (A f)_i for the field read by FIELD(i), of type FIELD_T (float or vec4).
FIELD_T applyLaplacianForm(uint n, int i) {
    int s = fluidStride(n);
    FIELD_T f = FIELD(i);
    FIELD_T fl = FIELD(i - 1), fr = FIELD(i + 1), fb = FIELD(i - s), ft = FIELD(i + s);
    FIELD_T fbl = FIELD(i - s - 1), fbr = FIELD(i - s + 1), ftl = FIELD(i + s - 1), ftr = FIELD(i + s + 1);
    FIELD_T result = COEF(i).x * (f - fl) + COEF(i + 1).x * (f - fr) + COEF(i).y * (f - fb) +
                     COEF(i + s).y * (f - ft);
    // Corners: bottom-left (this cell is up-right of it), bottom-right, top-left, top-right.
    // Du, Dv at each: differences averaged over the corner's four cells;
    // d(Du Dv)/df_i = Dv dDu/df_i + Du dDv/df_i with dDu/df_i, dDv/df_i = +-1/2 by side.
    FIELD_T du_bl = 0.5f * ((f - fl) + (fb - fbl)), dv_bl = 0.5f * ((f - fb) + (fl - fbl));
    FIELD_T du_br = 0.5f * ((fr - f) + (fbr - fb)), dv_br = 0.5f * ((fr - fbr) + (f - fb));
    FIELD_T du_tl = 0.5f * ((ft - ftl) + (f - fl)), dv_tl = 0.5f * ((ftl - fl) + (ft - f));
    FIELD_T du_tr = 0.5f * ((ftr - ft) + (fr - f)), dv_tr = 0.5f * ((ftr - fr) + (ft - f));
    result += COEF(i).z * 0.5f * (dv_bl + du_bl) + COEF(i + 1).z * 0.5f * (du_br - dv_br) +
              COEF(i + s).z * 0.5f * (dv_tl - du_tl) - COEF(i + s + 1).z * 0.5f * (dv_tr + du_tr);
    return result;
}

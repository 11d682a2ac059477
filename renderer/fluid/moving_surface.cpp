#include "fluid/moving_surface.h"

namespace bubble {

CellFrames cellFrames(const FluidGeometry& geometry) { return {geometry.cell_pos, geometry.cell_pu, geometry.cell_pv}; }

namespace {

// The orthonormal tangent frame of a cell: along P_u, and its perpendicular in the tangent plane.
struct TangentFrame {
    glm::dvec3 e1, e2;
};
TangentFrame tangentFrame(glm::dvec3 pu, glm::dvec3 pv) {
    const glm::dvec3 e1 = glm::normalize(pu);
    return {e1, glm::normalize(pv - glm::dot(pv, e1) * e1)};
}

// The contravariant components (u^1, u^2) of the tangent vector w in the frame (P_u, P_v).
glm::dvec2 contravariant(glm::dvec3 w, glm::dvec3 pu, glm::dvec3 pv) {
    const double g11 = glm::dot(pu, pu), g12 = glm::dot(pu, pv), g22 = glm::dot(pv, pv);
    const double b1 = glm::dot(pu, w), b2 = glm::dot(pv, w), det = g11 * g22 - g12 * g12;
    return {(g22 * b1 - g12 * b2) / det, (g11 * b2 - g12 * b1) / det};
}

} // namespace

void carryFilm(const FluidGrid& grid, const CellFrames& before, std::vector<glm::vec4>& cells) {
    forEachInterior(grid, [&](int, int, int, int index) {
        const size_t i = size_t(index);
        glm::vec4& c = cells[i];
        const double stretch = double(before.pos[i].w) / double(grid.cell_pos[i].w); // old area over new
        c.z = float(double(c.z) * stretch);
        c.w = float(double(c.w) * stretch);
        const glm::dvec3 pu0(glm::vec3(before.pu[i])), pv0(glm::vec3(before.pv[i]));
        const glm::dvec3 pu1(glm::vec3(grid.cell_pu[i])), pv1(glm::vec3(grid.cell_pv[i]));
        const glm::dvec3 w0 = double(c.x) * pu0 + double(c.y) * pv0;
        const TangentFrame f0 = tangentFrame(pu0, pv0), f1 = tangentFrame(pu1, pv1);
        const glm::dvec3 w1 = glm::dot(w0, f0.e1) * f1.e1 + glm::dot(w0, f0.e2) * f1.e2;
        const glm::dvec2 u = contravariant(w1, pu1, pv1);
        c.x = float(u.x);
        c.y = float(u.y);
    });
}

} // namespace bubble

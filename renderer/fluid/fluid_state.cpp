#include "fluid/fluid_state.h"

#include "scene/input_error.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace bubble {

namespace {

uint64_t mix64(uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ull;
    return x ^ (x >> 33);
}

double lattice(int64_t x, int64_t y, int64_t z, uint64_t seed) {
    const uint64_t h = mix64(uint64_t(x) * 0x9E3779B97F4A7C15ull ^ mix64(uint64_t(y) + 0x632BE59BD9B4E019ull) ^
                             mix64(uint64_t(z) * 0x85EBCA77C2B2AE63ull + seed));
    return double(h >> 11) / double(1ull << 53);
}

// Smooth value noise in [0, 1] over world position.
double valueNoise(glm::dvec3 p, uint64_t seed) {
    const glm::dvec3 f = glm::floor(p);
    const glm::dvec3 t = p - f;
    const glm::dvec3 s = t * t * (3.0 - 2.0 * t);
    double result = 0;
    for (int k = 0; k < 8; ++k) {
        const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
        const double w = (dx ? s.x : 1 - s.x) * (dy ? s.y : 1 - s.y) * (dz ? s.z : 1 - s.z);
        result += w * lattice(int64_t(f.x) + dx, int64_t(f.y) + dy, int64_t(f.z) + dz, seed);
    }
    return result;
}

constexpr char kMagic[8] = {'B', 'U', 'B', 'F', 'L', 'O', 'W', '\0'};
constexpr uint32_t kVersion = 2; // 2: the previous pressure too

uint64_t checksum(const void* data, size_t bytes, uint64_t h = 1469598103934665603ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull; // FNV-1a
    return h;
}

uint64_t payloadChecksum(const FluidState& s) {
    uint64_t h = checksum(s.cells.data(), s.cells.size() * sizeof(glm::vec4));
    h = checksum(s.pressure.data(), s.pressure.size() * sizeof(float), h);
    return checksum(s.pressure_previous.data(), s.pressure_previous.size() * sizeof(float), h);
}

struct Header {
    char magic[8];
    uint32_t version, patches, resolution, reserved;
    uint64_t seed, steps;
    double time, volume_target;
    uint64_t cell_count, pressure_count, payload_checksum;
};

} // namespace

FluidState initialFluidState(const FluidGrid& grid, const FluidParams& params) {
    FluidState s;
    s.cells.assign(grid.cellCount(), glm::vec4(0.0f));
    s.pressure.assign(grid.cellCount(), 0.0f);
    s.pressure_previous = s.pressure;
    for (uint32_t p = 0; p < grid.patches; ++p)
        for (int y = 0; y < int(grid.n); ++y)
            for (int x = 0; x < int(grid.n); ++x) {
                const uint32_t i = grid.index(int(p), x, y);
                const glm::dvec3 w = glm::dvec3(glm::vec3(grid.cell_pos[i]));
                const double noise = 0.65 * valueNoise(w * 2.5, params.seed) + 0.35 * valueNoise(w * 6.0, params.seed + 1);
                const double h = params.thickness_min_nm + (params.thickness_max_nm - params.thickness_min_nm) * noise;
                const float dye = std::fmod(std::abs(w.y) * 4.0, 1.0) < 0.5 ? 1.0f : 0.0f;
                s.cells[i] = glm::vec4(0.0f, 0.0f, float(h), dye);
            }
    s.volume_target = filmVolume(grid, s.cells);
    return s;
}

double filmVolume(const FluidGrid& grid, const std::vector<glm::vec4>& cells) {
    double v = 0;
    const double inv_cells = 1.0 / (double(grid.n) * grid.n);
    for (uint32_t p = 0; p < grid.patches; ++p)
        for (int y = 0; y < int(grid.n); ++y)
            for (int x = 0; x < int(grid.n); ++x) {
                const uint32_t i = grid.index(int(p), x, y);
                v += double(cells[i].z) * grid.cell_pos[i].w * inv_cells;
            }
    return v;
}

void saveFluidState(const std::string& path, const FluidState& state, const CheckpointInfo& info) {
    Header h{};
    std::memcpy(h.magic, kMagic, 8);
    h.version = kVersion;
    h.patches = info.patches;
    h.resolution = info.resolution;
    h.seed = info.seed;
    h.steps = state.steps;
    h.time = state.time;
    h.volume_target = state.volume_target;
    h.cell_count = state.cells.size();
    h.pressure_count = state.pressure.size();
    if (state.pressure_previous.size() != state.pressure.size()) throw std::logic_error("saveFluidState: pressure sizes differ");
    h.payload_checksum = payloadChecksum(state);
    namespace fs = std::filesystem;
    const fs::path target(path);
    if (target.has_parent_path()) fs::create_directories(target.parent_path());
    const fs::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(getpid()));
    {
        std::ofstream out(temp, std::ios::binary);
        out.write(reinterpret_cast<const char*>(&h), sizeof h);
        out.write(reinterpret_cast<const char*>(state.cells.data()), std::streamsize(state.cells.size() * sizeof(glm::vec4)));
        out.write(reinterpret_cast<const char*>(state.pressure.data()), std::streamsize(state.pressure.size() * sizeof(float)));
        out.write(reinterpret_cast<const char*>(state.pressure_previous.data()),
                  std::streamsize(state.pressure_previous.size() * sizeof(float)));
        if (!out.flush()) {
            std::error_code ec;
            fs::remove(temp, ec);
            throw std::runtime_error(path + ": cannot write the checkpoint");
        }
    }
    fs::rename(temp, target);
}

FluidState loadFluidState(const std::string& path, const CheckpointInfo& expected) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the checkpoint");
    Header h{};
    if (!in.read(reinterpret_cast<char*>(&h), sizeof h) || std::memcmp(h.magic, kMagic, 8) != 0)
        throw InputError(path + ": not a bubble flow checkpoint");
    if (h.version != kVersion)
        throw InputError(path + ": checkpoint version " + std::to_string(h.version) + ", this bubble reads version " +
                         std::to_string(kVersion));
    if (h.patches != expected.patches || h.resolution != expected.resolution)
        throw InputError(path + ": checkpoint is for " + std::to_string(h.patches) + " patches at " +
                         std::to_string(h.resolution) + " cells, the scene has " + std::to_string(expected.patches) +
                         " patches at " + std::to_string(expected.resolution));
    const size_t cells = size_t(h.patches) * (h.resolution + 2) * (h.resolution + 2);
    if (h.cell_count != cells || h.pressure_count != cells) throw InputError(path + ": checkpoint sizes are inconsistent");
    FluidState s;
    s.cells.resize(cells);
    s.pressure.resize(cells);
    s.pressure_previous.resize(cells);
    s.steps = h.steps;
    s.time = h.time;
    s.volume_target = h.volume_target;
    if (!in.read(reinterpret_cast<char*>(s.cells.data()), std::streamsize(cells * sizeof(glm::vec4))) ||
        !in.read(reinterpret_cast<char*>(s.pressure.data()), std::streamsize(cells * sizeof(float))) ||
        !in.read(reinterpret_cast<char*>(s.pressure_previous.data()), std::streamsize(cells * sizeof(float))))
        throw InputError(path + ": checkpoint is truncated");
    if (in.peek() != std::char_traits<char>::eof()) throw InputError(path + ": checkpoint has trailing bytes");
    if (payloadChecksum(s) != h.payload_checksum) throw InputError(path + ": checkpoint checksum does not match (corrupt file)");
    for (const auto& c : s.cells)
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.w))
            throw InputError(path + ": checkpoint holds non-finite values");
    return s;
}

} // namespace bubble

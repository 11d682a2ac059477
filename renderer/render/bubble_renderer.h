#pragma once
// The bubble pass: sky (kept while the camera holds still), then the film's far side, then its
// near side, into an HDR target with dual-source blending (L = L_t (1 - k_r) + L_r k_r per
// channel), then exposure and a filmic tone map into the output. The film is the limit surface
// tessellated on the GPU, its thickness read from the fluid grids.
#include "render/bubble_pipelines.h"
#include "render/camera.h"
#include "render/detail_levels.h"
#include "render/environment_map.h"
#include "render/film_textures.h"
#include "render/highlight_reach.h"
#include "subdiv/limit_surface_gpu.h"
#include "vk/image.h"
#include "vk/swapchain.h"

#include "common/render.h"

#include <map>
#include <optional>
#include <memory>

namespace bubble {

struct RenderSettings {
    uint32_t tessellation = 16; // quads per patch side, at most
    // A coarser tessellation (detail_levels.h) where it moves the surface by at most this many
    // pixels on screen; 0: always `tessellation`.
    float detail_error_px = 1.5f;
    bool cull_patches = true; // each side of the film drawn from the patches that have triangles on it
    uint32_t samples = 4;       // anti-aliasing: MSAA samples of the film and droplets (1: none; the sky filters itself)
    // The samples only where the film can be on screen (the same picture), where the device
    // profile confines them (vk/device_profile.h).
    bool samples_in_film_bounds = true;
    // hdr() holds the whole frame. Off (for callers that use only the output image: the viewer,
    // PNG frames), a multisampled frame over a kept background leaves it as it is outside the
    // film's bounds, and the output takes its pixels there from the background tone-mapped once:
    // the same output, without a copy of the HDR background and three quarters of the tone map.
    bool whole_hdr = true;
    float exposure = 1.0f;
    glm::vec3 sun_direction = glm::normalize(glm::vec3(0.4f, 0.75f, 0.55f));
    float sun_radiance = 1.0f;
    glm::vec3 sun_colour{1.0f};       // the highlight's tint
    // What decoding the environment image may take (--max-memory-gb), refused before it is allocated.
    double max_memory_bytes = 8e9;
    bool sun_from_environment = false; // direction and colour from the environment image's brightest region
    uint32_t debug_view = 0;    // render.h's view number (kFilmView)
    // The sun's highlight drawn by passes of its own over the triangles it can reach (the same
    // picture, up to rounding), so the film's passes skip its table where it cannot show; where
    // the device profile does so.
    bool highlight_apart = true;
    // The fluid state given to record() is a burst's drawn state (burst/gpu_burst.h): the film
    // is gone where its front has passed; `droplets` cells of droplets follow it (0: none).
    bool burst = false;
    uint32_t droplets = 0;
    // The environment: turned about +y (radians), scaled; the procedural sky's floor and
    // pillars; a transparent background (alpha: the film's coverage) instead of the environment.
    float environment_rotation = 0.0f;
    float environment_intensity = 1.0f;
    bool ground = true;
    bool transparent_background = false;
    bool unit_background = false; // one in every channel (the transmission pass)
    // The debug views' full scales: thickness (nm) and speed (scene units / s).
    float thickness_view_nm = 1200.0f;
    float speed_view = 0.5f;
};

class BubbleRenderer {
public:
    // `environment`: an equirectangular image for the background and reflections; empty: the
    // built-in procedural sky.
    BubbleRenderer(vk::Context& context, const LimitSurface& surface, const FilmLuts& luts, VkFormat output_format,
                   const RenderSettings& settings = {}, const std::string& environment = {});
    ~BubbleRenderer();

    // Records the frame into `output_view` (in COLOR_ATTACHMENT_OPTIMAL afterwards; its previous
    // contents are discarded; it needs TRANSFER_DST usage). `fluid_state` is the solver's current
    // state buffer.
    void record(VkCommandBuffer cmd, const vk::Buffer& fluid_state, uint32_t fluid_n, const OrbitCamera& camera,
                VkImage output_image, VkImageView output_view, VkExtent2D extent);
    // The HDR (scene-referred, linear) image of the last frame, in SHADER_READ_ONLY_OPTIMAL
    // (with settings().whole_hdr off it may not be up to date: the display image is).
    const vk::Image& hdr() const { return target_->color(); }

    RenderSettings& settings() { return settings_; }
    // A scene of several films (each film's first patch, in order; one film: {0}): each is drawn
    // whole, far side then near side, the farthest film (by its bounding box's centre) first.
    void setFilms(std::vector<uint32_t> first_patches) { film_first_patches_ = std::move(first_patches); }
    // Re-evaluates the tessellation after the cage moved (the same topology): its points, normals
    // and levels' errors; the triangles, the patch colours and every descriptor set stay.
    void updateSurface(const LimitSurface& surface);
    // The tessellated surface (for picking): positions per vertex, and triangles.
    const std::vector<glm::vec3>& vertices() const { return vertices_; }
    const std::vector<uint32_t>& indices() const { return indices_; }
    uint32_t tessellation() const { return settings_.tessellation; }
    // How an offscreen target replaced after a resize is destroyed: through `retire` (the
    // viewer's frame ring) once the frames in flight are done with it. Unset, the renderer
    // waits for the device.
    void setRetire(vk::Swapchain::Retire retire) { retire_ = std::move(retire); }

private:
    void tessellate(const LimitSurface& surface);     // the sample points, triangles and patch colours, then placeVertices
    void placeVertices(const LimitSurface& surface);  // where the surface is now: points, normals, the levels' errors
    void ensureTarget(VkExtent2D extent);
    VkDescriptorSet bubbleSet(const vk::Buffer& fluid_state, uint32_t fluid_n);

    vk::Context& context_;
    RenderSettings settings_;
    FilmTextures film_;
    std::unique_ptr<EnvironmentMap> environment_;
    float lut_texels_per_nm_;
    std::unique_ptr<GpuLimitEvaluator> evaluator_;
    std::unique_ptr<LimitSampleSet> samples_;
    vk::Buffer index_buffer_, environment_uniform_, patch_colours_;
    vk::BufferView limit_view_, patch_colour_view_; // the tessellation's limit points and the patches' colours, as texels
    uint32_t patches_ = 0;
    std::vector<uint32_t> film_first_patches_{0};
    std::vector<glm::vec3> vertices_;
    std::vector<uint32_t> indices_; // the finest level's
    DetailLevels detail_;           // every level's triangles in index_buffer_
    std::vector<glm::vec3> normals_; // per vertex, unit (zero where the limit surface has none)
    // The triangles the sun's highlight can reach (highlight_reach.h), for the view they were
    // found for; lit_indices_ holds them (far side, then near side) once uploaded.
    struct LitKey {
        glm::vec3 eye, sun_direction;
        float sun_radiance;
        uint32_t level;
        bool operator==(const LitKey&) const = default;
    };
    LitTriangles lit_;
    std::optional<LitKey> lit_key_;
    bool lit_uploaded_ = false;
    vk::Buffer lit_indices_;
    std::unique_ptr<vk::OffscreenTarget> target_;
    VkSampleCountFlagBits msaa_samples_ = VK_SAMPLE_COUNT_1_BIT; // what the device gives of settings.samples
    vk::Image msaa_color_, msaa_depth_;                     // with msaa_samples_ > 1: resolved into target_
    vk::Swapchain::Retire retire_;
    vk::Sampler hdr_sampler_;
    std::unique_ptr<BubblePipelines> pipelines_;
    // The background (sky.frag) kept with the frame's samples (and, multisampled, with one, for
    // outside the film's bounds), and what it was drawn with (camera, sun, environment, size): a
    // frame with the same copies it instead of drawing it again.
    vk::Image background_, single_background_;
    std::vector<unsigned char> kept_background_key_, last_background_key_;
    // The single-sample background tone-mapped into the output's format, and the background key
    // and tone map it was made with (whole_hdr off).
    vk::Image kept_display_;
    std::vector<unsigned char> kept_display_key_;
    VkDescriptorSet kept_display_set_ = VK_NULL_HANDLE; // the tone map's, reading single_background_
    VkDescriptorSet samples_set_ = VK_NULL_HANDLE;      // tonemap_samples_'s, reading msaa_color_
    VkFormat output_format_;
    vk::DescriptorPool pool_;
    // The film's set for each state buffer drawn (and its grid's side), with the buffer's cells as texels.
    struct StateSet {
        VkDescriptorSet set;
        vk::BufferView cells;
    };
    std::map<std::pair<VkBuffer, uint32_t>, StateSet> bubble_sets_;
    VkDescriptorSet tonemap_set_ = VK_NULL_HANDLE;
};

} // namespace bubble

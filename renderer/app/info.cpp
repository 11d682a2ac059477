// `bubble info`: what Vulkan device runs bubble, and the versions of what it links.
#include "app/commands.h"

#include "burst/gpu_burst.h"
#include "fluid/fluid_pipelines.h"
#include "fluid/gpu_fluid_resources.h"
#include "render/bubble_pipelines.h"
#include "render/bubble_renderer.h"
#include "subdiv/limit_surface_gpu.h"
#include "vk/check.h"

#include "common/render.h"

#include <GLFW/glfw3.h>
#include <OpenImageIO/oiioversion.h>
#include <glm/detail/setup.hpp>
#include <nlohmann/json.hpp>
#include <opensubdiv/version.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace bubble {

namespace {
const CommandSpec kInfoSpec{"info", "", "Print the Vulkan device, driver, API version, the limits bubble relies on, and library versions.",
                            {{"--pipelines", "", "build every pipeline and print the driver's statistics of each (registers, spills, ...)"},
                             {"--json", "", "the device and its profile as a JSON object; with --pipelines: an array of {pipeline, stage, statistics}"}},
                            0};

// The device profile's choices (vk/device_profile.h), by their names there.
nlohmann::json profileJson(const vk::DeviceProfile& p) {
    return {{"name", p.name}, {"description", p.description}, {"column_rows", p.column_rows}, {"column_tile", p.column_tile},
            {"texel_reads", p.texel_reads}, {"coarse_cycle_invocations", p.coarse_cycle_invocations},
            {"coarse_cycle_items", p.coarse_cycle_items},
            {"coarse_cycle_ghostly_items", p.coarse_cycle_ghostly_items}, {"coarse_cycle_max_items", p.coarse_cycle_max_items},
            {"split_level_cells", p.split_level_cells}, {"control_on_device", p.control_on_device},
            {"keep_background", p.keep_background},
            {"samples_in_film_bounds", p.samples_in_film_bounds}, {"highlight_apart", p.highlight_apart},
            {"viewer_resolution", p.viewer_resolution}};
}

std::string stageNames(VkShaderStageFlags stages) {
    const std::pair<VkShaderStageFlagBits, const char*> names[] = {
        {VK_SHADER_STAGE_VERTEX_BIT, "vertex"}, {VK_SHADER_STAGE_FRAGMENT_BIT, "fragment"}, {VK_SHADER_STAGE_COMPUTE_BIT, "compute"},
        {VK_SHADER_STAGE_GEOMETRY_BIT, "geometry"}, {VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, "tessellation control"},
        {VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, "tessellation evaluation"}};
    std::string s;
    for (const auto& [bit, name] : names)
        if (stages & bit) s += (s.empty() ? "" : "+") + std::string(name);
    return s.empty() ? "other" : s;
}

nlohmann::json statisticValue(const VkPipelineExecutableStatisticKHR& statistic) {
    switch (statistic.format) {
    case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR: return bool(statistic.value.b32);
    case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR: return statistic.value.i64;
    case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR: return statistic.value.u64;
    default: return statistic.value.f64;
    }
}

// One entry per executable (a stage's compiled code) of each pipeline: {pipeline, stage, statistics}.
nlohmann::json executableStatistics(const vk::Context& context, const std::vector<vk::NamedPipeline>& pipelines) {
    const VkDevice device = context.device();
    const auto properties = reinterpret_cast<PFN_vkGetPipelineExecutablePropertiesKHR>(
        vkGetDeviceProcAddr(device, "vkGetPipelineExecutablePropertiesKHR"));
    const auto statistics = reinterpret_cast<PFN_vkGetPipelineExecutableStatisticsKHR>(
        vkGetDeviceProcAddr(device, "vkGetPipelineExecutableStatisticsKHR"));
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& [name, pipeline] : pipelines) {
        VkPipelineInfoKHR info{VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR};
        info.pipeline = pipeline;
        uint32_t count = 0;
        VK_CHECK(properties(device, &info, &count, nullptr));
        std::vector<VkPipelineExecutablePropertiesKHR> executables(count, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR});
        VK_CHECK(properties(device, &info, &count, executables.data()));
        for (uint32_t e = 0; e < count; ++e) {
            VkPipelineExecutableInfoKHR executable{VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR};
            executable.pipeline = pipeline;
            executable.executableIndex = e;
            uint32_t stat_count = 0;
            VK_CHECK(statistics(device, &executable, &stat_count, nullptr));
            std::vector<VkPipelineExecutableStatisticKHR> stats(stat_count, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR});
            VK_CHECK(statistics(device, &executable, &stat_count, stats.data()));
            nlohmann::json values = nlohmann::json::object();
            values["Subgroup size"] = executables[e].subgroupSize; // a property, not a statistic: the driver may not repeat it
            for (const auto& stat : stats) values[stat.name] = statisticValue(stat);
            entries.push_back({{"pipeline", name}, {"stage", stageNames(executables[e].stages)}, {"statistics", values}});
        }
    }
    return entries;
}

// `bubble info --pipelines`: every pipeline the program makes, built as it builds them (the
// renderer's with its default samples, the procedural sky and every film view), and nothing
// run: on RADV's null hardware only compiling works.
int printPipelineStatistics(const ParsedArgs& args) {
    vk::ContextOptions options = contextOptions(args);
    options.pipeline_statistics = true;
    vk::Context context(options);
    const vk::DescriptorSetLayout fluid_set = makeFluidSetLayout(context.device());
    const FluidPipelines flow(context, fluid_set);
    const BurstPipelines burst(context);
    const LimitSurfacePipeline limit(context);
    BubblePipelines render(context, supportedSamples(context, RenderSettings{}.samples), VK_FORMAT_R16G16B16A16_SFLOAT, false);
    for (uint32_t view : {0u, 1u, 2u, 3u, 4u, gpu::kHighlightApart, gpu::kHighlightOnly, gpu::kBurstDrawn}) render.film(view);
    std::vector<vk::NamedPipeline> pipelines;
    for (auto named : {flow.named(), burst.named(), limit.named(), render.named()}) pipelines.insert(pipelines.end(), named.begin(), named.end());

    if (!context.capturesStatistics())
        std::fprintf(stderr, "bubble: warning: %s has no VK_KHR_pipeline_executable_properties: %zu pipelines built, no statistics\n",
                     context.properties().deviceName, pipelines.size());
    nlohmann::json entries = nlohmann::json::array();
    if (context.capturesStatistics()) entries = executableStatistics(context, pipelines);
    else // the pipelines still, with no stage and no statistics
        for (const auto& [name, pipeline] : pipelines)
            entries.push_back({{"pipeline", name}, {"stage", nullptr}, {"statistics", nlohmann::json::object()}});
    if (args.has("--json")) {
        std::printf("%s\n", entries.dump(2).c_str());
        return kExitOk;
    }
    std::printf("device: %s (%s %s), profile %s\n", context.properties().deviceName, context.driverProperties().driverName,
                context.driverProperties().driverInfo, context.profile().name);
    for (const auto& entry : entries) {
        std::string line;
        for (const auto& [statistic, value] : entry["statistics"].items()) line += (line.empty() ? "" : ", ") + statistic + " " + value.dump();
        const std::string stage = entry["stage"].is_null() ? "" : entry["stage"].get<std::string>();
        std::printf("%-44s %-9s %s\n", entry["pipeline"].get<std::string>().c_str(), stage.c_str(), line.c_str());
    }
    return kExitOk;
}

} // namespace

vk::ContextOptions contextOptions(const ParsedArgs& args) {
    vk::ContextOptions options;
    options.validate = args.has("--validate");
    const char* from_environment = std::getenv("BUBBLE_DEVICE"); // what the test suite pins
    options.device = args.getOr("--device", from_environment ? from_environment : "");
    if (!args.has("--device") && from_environment) options.device_source = "BUBBLE_DEVICE";
    options.profile = args.getOr("--profile", "");
    if (args.has("--profile") && !vk::findDeviceProfile(options.profile))
        throw UsageError("--profile: no profile '" + options.profile + "'; the profiles: " + vk::deviceProfileNames());
    return options;
}

void requireNoValidationErrors(const vk::Context& context) {
    if (const uint32_t n = context.validationErrorCount())
        throw std::runtime_error(std::to_string(n) + " Vulkan validation error(s); last: " +
                                 context.lastValidationMessage());
}

int runInfo(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kInfoSpec, arguments);
    if (args.has("--help")) {
        std::fputs(helpText(kInfoSpec).c_str(), stdout);
        return kExitOk;
    }
    if (args.has("--pipelines")) return printPipelineStatistics(args);
    vk::Context context(contextOptions(args));
    const auto& p = context.properties();
    const auto& d = context.driverProperties();
    const auto& l = p.limits;
    const nlohmann::json profile = profileJson(context.profile());
    if (args.has("--json")) {
        const nlohmann::json info = {{"device", p.deviceName}, {"type", vk::deviceTypeName(p.deviceType)},
                                     {"driver", std::string(d.driverName) + " " + d.driverInfo},
                                     {"api_version", vk::versionString(p.apiVersion)}, {"profile", profile}};
        std::printf("%s\n", info.dump(2).c_str());
        return kExitOk;
    }
    std::printf("device:      %s (%s)\n", p.deviceName, vk::deviceTypeName(p.deviceType));
    std::printf("driver:      %s %s\n", d.driverName, d.driverInfo);
    std::printf("api version: %s\n", vk::versionString(p.apiVersion).c_str());
    std::printf("validation:  %s\n", context.validationEnabled() ? "on" : "off");
    std::printf("profile:     %s (%s; --profile chooses another)\n", context.profile().name, context.profile().description);
    for (const auto& [field, value] : profile.items())
        if (field != "name" && field != "description") std::printf("  %-30s %s\n", field.c_str(), value.dump().c_str());
    std::printf("devices found:\n");
    for (const auto& dev : context.devicesFound())
        std::printf("  [%u] %s (%s)%s%s\n", dev.index, dev.name.c_str(), vk::deviceTypeName(dev.type),
                    dev.usable ? "" : " unusable: ", dev.why_not.c_str());
    std::printf("limits:\n");
    std::printf("  maxPushConstantsSize           %u\n", l.maxPushConstantsSize);
    std::printf("  maxComputeWorkGroupInvocations %u\n", l.maxComputeWorkGroupInvocations);
    std::printf("  maxComputeWorkGroupSize        %u x %u x %u\n", l.maxComputeWorkGroupSize[0],
                l.maxComputeWorkGroupSize[1], l.maxComputeWorkGroupSize[2]);
    std::printf("  maxComputeWorkGroupCount       %u x %u x %u\n", l.maxComputeWorkGroupCount[0],
                l.maxComputeWorkGroupCount[1], l.maxComputeWorkGroupCount[2]);
    std::printf("  maxStorageBufferRange          %u\n", l.maxStorageBufferRange);
    std::printf("  maxTexelBufferElements         %u\n", l.maxTexelBufferElements);
    std::printf("  maxImageDimension2D            %u\n", l.maxImageDimension2D);
    std::printf("  maxImageArrayLayers            %u\n", l.maxImageArrayLayers);
    std::printf("  maxBoundDescriptorSets         %u\n", l.maxBoundDescriptorSets);
    std::printf("  timestampPeriod                %g ns\n", double(l.timestampPeriod));

    uint32_t loader = 0;
    vkEnumerateInstanceVersion(&loader);
    std::printf("libraries:\n");
    std::printf("  Vulkan loader    %s (headers 1.3.%d)\n", vk::versionString(loader).c_str(), VK_HEADER_VERSION);
    std::printf("  GLFW             %s\n", glfwGetVersionString());
    std::printf("  GLM              %d.%d.%d\n", GLM_VERSION_MAJOR, GLM_VERSION_MINOR, GLM_VERSION_PATCH);
    std::printf("  OpenImageIO      %s\n", OIIO_VERSION_STRING);
    std::printf("  nlohmann-json    %d.%d.%d\n", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                NLOHMANN_JSON_VERSION_PATCH);
    std::printf("  OpenSubdiv       %d.%d.%d\n", OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR, OPENSUBDIV_VERSION_PATCH);
    std::printf("  tinygltf         %s\n", BUBBLE_TINYGLTF_VERSION);
    return kExitOk;
}

} // namespace bubble

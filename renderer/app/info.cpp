// `bubble info`: what Vulkan device runs bubble, and the versions of what it links.
#include "app/commands.h"

#include <GLFW/glfw3.h>
#include <OpenImageIO/oiioversion.h>
#include <glm/detail/setup.hpp>
#include <nlohmann/json.hpp>
#include <opensubdiv/version.h>

#include <cstdio>
#include <cstdlib>

namespace bubble {

namespace {
const CommandSpec kInfoSpec{"info", "", "Print the Vulkan device, driver, API version, the limits bubble relies on, and library versions.", {}, 0};
}

vk::ContextOptions contextOptions(const ParsedArgs& args) {
    vk::ContextOptions options;
    options.validate = args.has("--validate");
    const char* from_environment = std::getenv("BUBBLE_DEVICE"); // what the test suite pins
    options.device = args.getOr("--device", from_environment ? from_environment : "");
    if (!args.has("--device") && from_environment) options.device_source = "BUBBLE_DEVICE";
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
    vk::Context context(contextOptions(args));
    const auto& p = context.properties();
    const auto& d = context.driverProperties();
    const auto& l = p.limits;
    std::printf("device:      %s (%s)\n", p.deviceName, vk::deviceTypeName(p.deviceType));
    std::printf("driver:      %s %s\n", d.driverName, d.driverInfo);
    std::printf("api version: %s\n", vk::versionString(p.apiVersion).c_str());
    std::printf("validation:  %s\n", context.validationEnabled() ? "on" : "off");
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

// bubble: soap-bubble film flow and thin-film colour on Vulkan.
#include "app/commands.h"
#include "app/standard_output.h"
#include "scene/input_error.h"
#include "vk/check.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#ifndef BUBBLE_VERSION
#define BUBBLE_VERSION "unknown"
#endif

namespace bubble {
namespace {

struct Subcommand {
    const char* name;
    const char* summary;
    std::function<int(const Arguments&)> run;
};

const Subcommand kSubcommands[] = {
    {"view", "interactive viewer in a window (default when a display is present)", runView},
    {"render", "render frames headless into image files", runRender},
    {"simulate", "run the surface flow headless: statistics, checkpoints", runSimulate},
    {"export", "the simulated film as glTF with iridescence thickness textures, thickness maps", runExport},
    {"mesh", "load a glTF base mesh: JSON summary, limit surface as OBJ", runMesh},
    {"film", "thin-film reflectance, colours and lookup tables (reflectance, rgb, lut)", runFilm},
    {"info", "Vulkan device, driver, limits and library versions", runInfo},
    {"bench", "benchmarks: medians after warm-up, as a table or JSON", runBench},
};

void printHelp() {
    std::printf("usage: bubble [COMMAND] [options]\n\n"
                "Soap bubbles whose colours come from the liquid flowing in the film.\n"
                "With no command: the viewer on the default scene, or, with no display,\n"
                "a headless render into out/.\n\ncommands:\n");
    for (const auto& c : kSubcommands) std::printf("  %-10s %s\n", c.name, c.summary);
    std::printf("\n`bubble COMMAND --help` describes each command's options.\n"
                "  --version  print the version\n\n"
                "exit status: 0 success, 1 runtime failure, 2 bad usage or input, 3 no suitable Vulkan device\n");
}

int dispatch(int argc, char** argv) {
    Arguments args(argv + 1, argv + argc);
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
        printHelp();
        return kExitOk;
    }
    if (!args.empty() && args[0] == "--version") {
        std::printf("bubble %s\n", BUBBLE_VERSION);
        return kExitOk;
    }
    if (args.empty() || args[0].rfind("-", 0) == 0) {
        // No command: what a person double-clicking would want.
        if (displayAvailable()) return runView(args);
        std::fprintf(stderr, "bubble: no display found; rendering headless into out/\n");
        return runRender(args);
    }
    for (const auto& c : kSubcommands)
        if (args[0] == c.name) return c.run(Arguments(args.begin() + 1, args.end()));
    throw UsageError("unknown command '" + args[0] + "' (see `bubble --help`)");
}

} // namespace
} // namespace bubble

int main(int argc, char** argv) {
    using namespace bubble;
    // Past a file-size limit, a write should fail (and be reported, the partial file removed)
    // rather than kill the process with the temporary file left behind.
    std::signal(SIGXFSZ, SIG_IGN);
#if defined(__GLIBC__)
    // Frames are large buffers allocated and freed every frame (readback, conversion, encoding).
    // Kept in the heap once freed, the next frame reuses their pages instead of mapping fresh
    // ones, whose first touch costs a page fault each (docs/performance.md has the figures).
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
    reserveStandardStreams();
    try {
        const int status = dispatch(argc, argv);
        finishStandardOutput();
        return status;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "bubble: error: %s\n", e.what());
        return kExitUsage;
    } catch (const InputError& e) {
        std::fprintf(stderr, "bubble: error: %s\n", e.what());
        return kExitUsage;
    } catch (const vk::NoDeviceError& e) {
        std::fprintf(stderr, "bubble: error: %s\n", e.what());
        return kExitNoDevice;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bubble: error: %s\n", e.what());
        return kExitRuntime;
    }
}

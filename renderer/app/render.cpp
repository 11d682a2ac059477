// `bubble render`: frames drawn offscreen, read back and written as PNG or EXR files.
#include "app/commands.h"
#include "render/image_output.h"
#include "render/test_card.h"
#include "vk/image.h"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace bubble {

namespace {

const CommandSpec kRenderSpec{
    "render",
    "[options]",
    "Render frames headless (no window, no display needed) into image files.\n"
    "Until the bubble pass lands this draws the foundation's test card.",
    {
        {"--frames", "N", "number of frames (default 1)"},
        {"--size", "WxH", "image size (default 1280x720)"},
        {"--out", "PATTERN", "output file; %04d takes the frame number (default out/frame_%04d.png)"},
        {"--png-bits", "8|16", "PNG bit depth (default 8); EXR is always half float, linear"},
        {"--orbit", "DEGREES", "turn over the whole sequence (default 90)"},
    },
    0};

std::string framePath(const std::string& pattern, int frame) {
    if (pattern.find('%') == std::string::npos) return pattern;
    std::vector<char> buffer(pattern.size() + 32);
    std::snprintf(buffer.data(), buffer.size(), pattern.c_str(), frame);
    return buffer.data();
}

void checkPattern(const std::string& pattern, int frames) {
    const auto pos = pattern.find('%');
    if (pos == std::string::npos) {
        if (frames > 1) throw UsageError("--out: '" + pattern + "' has no %d for " + std::to_string(frames) + " frames");
        return;
    }
    // Exactly one integer conversion such as %d or %04d, nothing else printf would read.
    size_t i = pos + 1;
    while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i]))) ++i;
    if (i >= pattern.size() || pattern[i] != 'd' || pattern.find('%', i) != std::string::npos)
        throw UsageError("--out: '" + pattern + "' must contain one %d (or %04d) and no other %");
}

} // namespace

int runRender(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kRenderSpec, arguments);
    if (args.has("--help")) {
        std::fputs(helpText(kRenderSpec).c_str(), stdout);
        return kExitOk;
    }
    int width = 1280, height = 720;
    if (auto size = args.get("--size")) parseSize("--size", *size, width, height);
    const int frames = int(args.integer("--frames", 1, 1, 1000000));
    const std::string pattern = args.getOr("--out", "out/frame_%04d.png");
    checkPattern(pattern, frames);
    ImageWriteOptions write_options;
    write_options.png_bits = int(args.integer("--png-bits", 8, 8, 16));
    if (write_options.png_bits != 8 && write_options.png_bits != 16) throw UsageError("--png-bits: must be 8 or 16");
    const double orbit = args.number("--orbit", 90.0);

    vk::Context context(contextOptions(args));
    vk::OffscreenTarget target(context, uint32_t(width), uint32_t(height));
    TestCard card(context, target.color().desc().format, target.depth().desc().format);
    const bool progress = isatty(STDERR_FILENO);
    for (int frame = 0; frame < frames; ++frame) {
        const double t = frames > 1 ? double(frame) / (frames - 1) : 0.0;
        const float angle = float(orbit * t * M_PI / 180.0);
        context.submitOnce([&](VkCommandBuffer cmd) {
            const float clear[4] = {0, 0, 0, 1};
            target.beginRendering(cmd, clear);
            card.draw(cmd, angle, float(width) / float(height));
            target.endRendering(cmd);
        });
        const std::string path = framePath(pattern, frame);
        writeImage(path, width, height, target.readbackRgba(context), write_options);
        if (progress) std::fprintf(stderr, "\rbubble: frame %d/%d", frame + 1, frames);
        requireNoValidationErrors(context);
    }
    if (progress) std::fprintf(stderr, "\n");
    std::printf("wrote %d frame(s) to %s\n", frames, pattern.c_str());
    return kExitOk;
}

} // namespace bubble

#pragma once
// The subcommands of `bubble`; each takes the arguments after its name and returns an exit status.
#include "app/cli.h"
#include "vk/context.h"

#include <string>
#include <vector>

namespace bubble {

using Arguments = std::vector<std::string>;

int runInfo(const Arguments& args);
int runBench(const Arguments& args);
int runView(const Arguments& args);
int runRender(const Arguments& args);
int runFilm(const Arguments& args);
int runMesh(const Arguments& args);
int runExport(const Arguments& args);
int runSimulate(const Arguments& args);

// True when a window system is reachable (DISPLAY or WAYLAND_DISPLAY set).
bool displayAvailable();

// The Vulkan options every subcommand shares (--device, --profile, --validate); a --profile
// that names no profile is a UsageError.
vk::ContextOptions contextOptions(const ParsedArgs& args);
// The same checks for a command that may make no device (film, mesh without --obj), before any
// work: a bad --profile is refused there as everywhere.
inline void checkDeviceOptions(const ParsedArgs& args) { (void)contextOptions(args); }

// Fails a headless run or benchmark that produced validation errors.
void requireNoValidationErrors(const vk::Context& context);

} // namespace bubble

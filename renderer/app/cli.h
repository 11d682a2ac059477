#pragma once
// The command-line parser shared by every subcommand: option specs, help text, and the
// errors that map to bubble's exit statuses.
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bubble {

enum ExitStatus : int {
    kExitOk = 0,
    kExitRuntime = 1,  // runtime failure
    kExitUsage = 2,    // bad usage or bad input
    kExitNoDevice = 3, // no suitable Vulkan device
};

// Bad usage or bad input: exit status 2, message for people.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct OptionSpec {
    std::string name;      // "--size"
    std::string value;     // "WxH"; empty for a flag
    std::string help;
};

struct CommandSpec {
    std::string name;                 // "render"
    std::string usage;                // "[SCENE] [options]"
    std::string summary;              // one line
    std::vector<OptionSpec> options;  // besides the global ones
    size_t max_positionals = 0;
};

// `first` followed by `then`: a command's options from shared lists and its own.
std::vector<OptionSpec> withOptions(std::vector<OptionSpec> first, const std::vector<OptionSpec>& then);

// Options every subcommand takes.
const std::vector<OptionSpec>& globalOptions();

class ParsedArgs {
public:
    bool has(const std::string& name) const { return values_.count(name) != 0; }
    std::optional<std::string> get(const std::string& name) const;
    std::string getOr(const std::string& name, const std::string& fallback) const;
    double number(const std::string& name, double fallback) const;
    long integer(const std::string& name, long fallback, long min, long max) const;
    // A setting of scene/setting_ranges.h given as its flag (`key` "thickness_min_nm" is
    // --thickness-min-nm), checked against the range a scene file's key gets.
    double setting(const std::string& key, double fallback) const;
    const std::vector<std::string>& positionals() const { return positionals_; }

private:
    friend ParsedArgs parseArgs(const CommandSpec&, const std::vector<std::string>&);
    std::map<std::string, std::string> values_;
    std::vector<std::string> positionals_;
};

// Throws UsageError for unknown options, missing values and extra positionals.
ParsedArgs parseArgs(const CommandSpec& spec, const std::vector<std::string>& args);
std::string helpText(const CommandSpec& spec);

// Checks an output file name before any work: one of `extensions` (".png"; any case; none
// given: any), not a directory, its folder not a file. Throws UsageError naming `option`.
void checkOutputPath(const std::string& option, const std::string& path, std::initializer_list<const char*> extensions);

// A frame's file name from a pattern with one %d (or %04d); a name without one is used as it is.
std::string framePath(const std::string& pattern, int frame);
// Checks such a pattern for `frames` frames: exactly one integer conversion, width under 100.
void checkFramePattern(const std::string& option, const std::string& pattern, int frames);

// Parses "WxH" into positive integers.
void parseSize(const std::string& option, const std::string& text, int& width, int& height);

} // namespace bubble

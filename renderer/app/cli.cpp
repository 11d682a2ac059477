#include "app/cli.h"
#include "base/file_names.h"
#include "scene/setting_ranges.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace bubble {

const std::vector<OptionSpec>& globalOptions() {
    static const std::vector<OptionSpec> options = {
        {"--device", "NAME|INDEX", "Vulkan device to use (see `bubble info`)"},
        {"--profile", "NAME", "device-tuned choices: cpu, discrete or integrated (default: the device's type's)"},
        {"--validate", "", "enable the Vulkan validation layer (also BUBBLE_VALIDATE=1)"},
        {"--help", "", "show this help"},
    };
    return options;
}

std::optional<std::string> ParsedArgs::get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
}

std::string ParsedArgs::getOr(const std::string& name, const std::string& fallback) const {
    return get(name).value_or(fallback);
}

double ParsedArgs::number(const std::string& name, double fallback) const {
    auto text = get(name);
    if (!text) return fallback;
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text->c_str(), &end);
    if (text->empty() || *end != '\0' || errno == ERANGE)
        throw UsageError(name + ": expected a number, got '" + *text + "'");
    return value;
}

long ParsedArgs::integer(const std::string& name, long fallback, long min, long max) const {
    auto text = get(name);
    if (!text) return fallback;
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(text->c_str(), &end, 10);
    if (text->empty() || *end != '\0' || errno == ERANGE)
        throw UsageError(name + ": expected an integer, got '" + *text + "'");
    if (value < min || value > max)
        throw UsageError(name + ": " + *text + " is outside [" + std::to_string(min) + ", " +
                         std::to_string(max) + "]");
    return value;
}

double ParsedArgs::setting(const std::string& key, double fallback) const {
    const std::string flag = settingFlag(key);
    const double value = number(flag, fallback);
    if (!has(flag)) return value;
    const std::string problem = settingProblem(settingRange(key), value);
    if (!problem.empty()) throw UsageError(flag + ": " + problem);
    return value;
}

ParsedArgs parseArgs(const CommandSpec& spec, const std::vector<std::string>& args) {
    auto find = [&](const std::string& name) -> const OptionSpec* {
        for (const auto* list : {&spec.options, &globalOptions()})
            for (const auto& o : *list)
                if (o.name == name) return &o;
        return nullptr;
    };
    ParsedArgs parsed;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg.size() > 1 && arg[0] == '-' && !(arg.size() > 1 && (std::isdigit(arg[1]) || arg[1] == '.'))) {
            std::string name = arg, value;
            const auto eq = arg.find('=');
            const bool inline_value = eq != std::string::npos;
            if (inline_value) {
                name = arg.substr(0, eq);
                value = arg.substr(eq + 1);
            }
            const OptionSpec* option = find(name);
            if (!option)
                throw UsageError("unknown option '" + name + "' for `bubble " + spec.name +
                                 "` (see `bubble " + spec.name + " --help`)");
            if (option->value.empty()) {
                if (inline_value) throw UsageError(name + " takes no value");
                value = "1";
            } else if (!inline_value) {
                if (i + 1 >= args.size()) throw UsageError(name + " needs a value (" + option->value + ")");
                value = args[++i];
            }
            parsed.values_[name] = value;
        } else {
            if (parsed.positionals_.size() >= spec.max_positionals)
                throw UsageError("unexpected argument '" + arg + "' for `bubble " + spec.name + "`");
            parsed.positionals_.push_back(arg);
        }
    }
    return parsed;
}

namespace {
// A setting's accepted range, from the table a scene's key shares (" [0 to 0.01]"); empty for
// flags that are not one setting.
std::string rangeNote(const std::string& flag) {
    for (const SettingRange& r : kSettingRanges)
        if (settingFlag(r.key) == flag) return " [" + settingNumber(r.min) + " to " + settingNumber(r.max) + "]";
    return "";
}
} // namespace

std::string helpText(const CommandSpec& spec) {
    std::ostringstream out;
    out << "usage: bubble " << spec.name << (spec.usage.empty() ? "" : " " + spec.usage) << "\n\n"
        << spec.summary << "\n";
    auto list = [&](const char* title, const std::vector<OptionSpec>& options) {
        if (options.empty()) return;
        out << "\n" << title << ":\n";
        for (const auto& o : options) {
            std::string left = "  " + o.name + (o.value.empty() ? "" : " " + o.value);
            out << left << std::string(left.size() < 30 ? 30 - left.size() : 1, ' ') << o.help << rangeNote(o.name) << "\n";
        }
    };
    list("options", spec.options);
    list("global options", globalOptions());
    return out.str();
}

void checkOutputPath(const std::string& option, const std::string& path, std::initializer_list<const char*> extensions) {
    namespace fs = std::filesystem;
    if (path.empty()) throw UsageError(option + ": the file name is empty");
    std::error_code ec;
    if (fs::is_directory(path, ec) || path.back() == '/') throw UsageError(option + ": '" + path + "' is a directory, not a file name");
    if (extensions.size()) {
        const std::string ext = lowerExtension(path);
        if (std::find_if(extensions.begin(), extensions.end(), [&](const char* e) { return ext == e; }) == extensions.end()) {
            std::string list;
            for (const char* e : extensions) list += (list.empty() ? "" : " or ") + std::string(e);
            throw UsageError(option + ": '" + path + "' " + (ext.empty() ? "has no extension" : "is not a " + list + " file") +
                             " (use " + list + ")");
        }
    }
    // The nearest existing ancestor must be a folder: then create_directories can make the rest.
    for (fs::path dir = fs::path(path).parent_path(); !dir.empty(); dir = dir.parent_path()) {
        if (fs::exists(dir, ec)) {
            if (!fs::is_directory(dir, ec)) throw UsageError(option + ": '" + dir.string() + "' is a file, not a folder");
            break;
        }
        if (dir == dir.parent_path()) break;
    }
}

void parseSize(const std::string& option, const std::string& text, int& width, int& height) {
    const auto x = text.find('x');
    char* end = nullptr;
    if (x != std::string::npos) {
        const long w = std::strtol(text.c_str(), &end, 10);
        if (end == text.c_str() + x) {
            const long h = std::strtol(text.c_str() + x + 1, &end, 10);
            if (*end == '\0' && w > 0 && h > 0 && w <= 16384 && h <= 16384) {
                width = int(w);
                height = int(h);
                return;
            }
        }
    }
    throw UsageError(option + ": expected WIDTHxHEIGHT between 1x1 and 16384x16384, got '" + text + "'");
}

std::vector<OptionSpec> withOptions(std::vector<OptionSpec> first, const std::vector<OptionSpec>& then) {
    first.insert(first.end(), then.begin(), then.end());
    return first;
}

std::string framePath(const std::string& pattern, int frame) {
    if (pattern.find('%') == std::string::npos) return pattern;
    std::vector<char> buffer(pattern.size() + 128); // checkPattern keeps the width under 100
    std::snprintf(buffer.data(), buffer.size(), pattern.c_str(), frame);
    return buffer.data();
}

void checkFramePattern(const std::string& option, const std::string& pattern, int frames) {
    const auto pos = pattern.find('%');
    if (pos == std::string::npos) {
        if (frames > 1) throw UsageError(option + ": '" + pattern + "' has no %d for " + std::to_string(frames) + " frames");
        return;
    }
    // Exactly one integer conversion such as %d or %04d, nothing else printf would read.
    // Zeros after the % are printf's zero-padding flag; the digits after them the width.
    size_t i = pattern.find_first_not_of('0', pos + 1);
    const size_t width_start = std::min(i, pattern.size());
    while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i]))) ++i;
    if (i >= pattern.size() || pattern[i] != 'd' || pattern.find('%', i) != std::string::npos)
        throw UsageError(option + ": '" + pattern + "' must contain one %d (or %04d) and no other %");
    if (i - width_start > 2)
        throw UsageError(option + ": '" + pattern + "': the frame number's width is at most 99 digits, not " +
                         pattern.substr(width_start, i - width_start));
}

} // namespace bubble

#include "app/output_files.h"

#include "app/cli.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace bubble {

namespace {

namespace fs = std::filesystem;

// Absolute, with every link and ".." of its folder resolved. Not a link in the last place:
// files are written by renaming onto their name, which replaces the link, not what it names.
std::string resolved(const std::string& path) {
    std::error_code ec;
    const fs::path absolute = fs::absolute(path.empty() ? fs::path(".") : fs::path(path), ec).lexically_normal();
    if (!absolute.has_filename()) return fs::weakly_canonical(absolute, ec).string();
    fs::path folder = fs::weakly_canonical(absolute.parent_path(), ec);
    if (ec) folder = absolute.parent_path();
    return (folder / absolute.filename()).string();
}

std::string expand(const std::string& conversion, long number) {
    char text[128];
    std::snprintf(text, sizeof text, conversion.c_str(), int(number));
    return text;
}

} // namespace

void OutputFiles::input(const std::string& what, const std::string& path, const std::string& except) {
    if (path.empty()) return;
    Entry e;
    e.what = what;
    e.input = true;
    e.except = except;
    e.prefix = resolved(path);
    e.given = path;
    add(e);
}

void OutputFiles::output(const std::string& option, const std::string& path, std::initializer_list<const char*> extensions) {
    checkOutputPath(option, path, extensions);
    Entry e;
    e.what = option;
    e.prefix = resolved(path);
    e.given = path;
    add(e);
}

void OutputFiles::pattern(const std::string& option, const std::string& pattern, long first, long count,
                          std::initializer_list<const char*> extensions) {
    checkFramePattern(option, pattern, int(std::min<long>(count, INT32_MAX)));
    checkOutputPath(option, framePath(pattern, int(first)), extensions);
    const size_t percent = pattern.find('%');
    if (percent == std::string::npos) return output(option, pattern, {});
    Entry e;
    e.what = option;
    e.given = pattern;
    const size_t d = pattern.find('d', percent);
    e.conversion = pattern.substr(percent, d + 1 - percent);
    e.suffix = pattern.substr(d + 1);
    // The folder before the number resolved, the name's start as it is.
    const std::string head = pattern.substr(0, percent);
    const size_t slash = head.rfind('/');
    if (slash == std::string::npos) {
        e.prefix = resolved(".") + "/" + head;
    } else {
        e.prefix = resolved(head.substr(0, slash + 1));
        if (e.prefix.empty() || e.prefix.back() != '/') e.prefix += '/';
        e.prefix += head.substr(slash + 1);
    }
    e.first = first;
    e.last = first + count - 1;
    add(e);
}

void OutputFiles::add(Entry entry) {
    // Whether `name` (resolved) is one of e's files.
    auto names = [](const Entry& e, const std::string& name) {
        if (e.conversion.empty()) return name == e.prefix;
        if (name.size() <= e.prefix.size() + e.suffix.size() || name.compare(0, e.prefix.size(), e.prefix) != 0 ||
            name.compare(name.size() - e.suffix.size(), e.suffix.size(), e.suffix) != 0)
            return false;
        const std::string middle = name.substr(e.prefix.size(), name.size() - e.prefix.size() - e.suffix.size());
        const size_t digits = middle.find_first_not_of(' ');
        if (digits == std::string::npos || middle.size() - digits > 12 ||
            middle.find_first_not_of("0123456789", digits) != std::string::npos)
            return false;
        const long number = std::stol(middle.substr(digits));
        return number >= e.first && number <= e.last && expand(e.conversion, number) == middle;
    };
    // A file both write (or one writes over what the other reads): one name of `a` that `b` has
    // too. A pattern is tried at its ends and where its number gains a digit.
    auto shared = [&](const Entry& a, const Entry& b) -> std::optional<std::string> {
        if (a.conversion.empty()) {
            if (names(b, a.prefix)) return a.prefix;
            return std::nullopt;
        }
        std::vector<long> numbers = {a.first, a.last};
        for (long low = 1; low <= a.last && low < 1000000000000L; low *= 10)
            for (long n : {low, low * 10 - 1})
                if (n >= a.first && n <= a.last) numbers.push_back(n);
        for (long n : numbers)
            if (const std::string name = a.prefix + expand(a.conversion, n) + a.suffix; names(b, name)) return name;
        return std::nullopt;
    };
    for (const Entry& other : entries_) {
        if (entry.input && other.input) continue;
        if ((entry.input && entry.except == other.what) || (other.input && other.except == entry.what)) continue;
        std::optional<std::string> name = shared(entry, other);
        if (!name) name = shared(other, entry);
        if (!name) continue;
        const Entry& input = entry.input ? entry : other;
        const Entry& output = entry.input ? other : entry;
        if (entry.input || other.input)
            throw UsageError(output.what + " would overwrite " + input.what + " '" + input.given +
                             "': an output cannot be one of the command's inputs");
        const bool patterns = !entry.conversion.empty() || !other.conversion.empty();
        throw UsageError(other.what + " '" + other.given + "' and " + entry.what + " '" + entry.given + "' name the same file" +
                         (patterns ? " (" + *name + ")" : std::string()) + ": give each output its own");
    }
    entries_.push_back(std::move(entry));
}

} // namespace bubble

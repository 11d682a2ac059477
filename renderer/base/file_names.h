#pragma once
// Small facts about file names that several subsystems need the same way.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace bubble {

// The extension with its dot, in lower case (".exr" for "a/B.EXR"); empty when there is none.
inline std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

} // namespace bubble

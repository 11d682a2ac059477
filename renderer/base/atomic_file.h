#pragma once
// Every file bubble writes goes through here: the bytes land in a temporary file beside the
// target, every write and the close are checked, the data is fsynced, and only then is the
// file renamed into place. On any failure the temporary file is removed and the target is
// left as it was: no half-written output, ever.
#include <stdexcept>
#include <string>
#include <string_view>

namespace bubble {

// A file could not be written: names the file and the system's reason. Exit status 1.
class FileWriteError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

void writeFileAtomically(const std::string& path, std::string_view bytes);

// The temporary name writeFileAtomically uses for `path` (hidden, per process, same extension).
std::string temporaryPathFor(const std::string& path);

} // namespace bubble

#pragma once
// Every file bubble reads goes through here: a scene and the files it names, a checkpoint, an
// environment image, spectral data. It must be a regular file (not a directory, a device or a
// pipe: checked before it is opened and again on the descriptor, opened without blocking, so
// nothing hangs) of at most a size limit; a file a scene names must also lie inside the
// scene's folder, symbolic links followed, unless the reader allows otherwise.
#include "scene/input_error.h"

#include <cstdint>
#include <string>
#include <vector>

namespace bubble {

constexpr uint64_t kMaxInputFileBytes = uint64_t(2) << 30;

// What is wrong with reading `path` whole as `what` ("an environment image"), or empty when
// `out` holds its bytes. The problem does not name the file: the caller's message does.
std::string readInputFile(const std::string& path, const std::string& what, uint64_t max_bytes, std::string& out);
std::string readInputFile(const std::string& path, const std::string& what, uint64_t max_bytes,
                          std::vector<unsigned char>& out);

// The same, throwing InputError "PATH: problem".
std::string readInputFile(const std::string& path, const std::string& what, uint64_t max_bytes = kMaxInputFileBytes);

// What is wrong with `path` as `what` before it is opened (no such file, a directory, not a
// regular file, over the limit), or empty.
std::string inputFileProblem(const std::string& path, const std::string& what, uint64_t max_bytes = kMaxInputFileBytes);

// A file a scene names: its canonical path (symbolic links followed); unless `allow_outside`,
// an empty string and `problem` set when it lies outside `folder`.
std::string fileInsideFolder(const std::string& path, const std::string& folder, bool allow_outside, std::string& problem);

} // namespace bubble

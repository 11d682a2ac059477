#include "base/input_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace bubble {

namespace {

std::string statProblem(const struct stat& st, const std::string& what, uint64_t max_bytes) {
    if (S_ISDIR(st.st_mode)) return "is a directory, not " + what;
    if (!S_ISREG(st.st_mode)) return "is not a regular file (a device or a pipe?), not " + what;
    if (uint64_t(st.st_size) > max_bytes)
        return "is " + std::to_string(st.st_size) + " bytes, over the limit of " + std::to_string(max_bytes) + " for " + what;
    return {};
}

std::string systemProblem(int error) {
    if (error == ENOENT) return "no such file";
    return std::string("cannot be read: ") + std::strerror(error);
}

template <class Bytes>
std::string readInto(const std::string& path, const std::string& what, uint64_t max_bytes, Bytes& out) {
    if (std::string problem = inputFileProblem(path, what, max_bytes); !problem.empty()) return problem;
    // Non-blocking: a pipe swapped in after the check opens at once and is refused below.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return systemProblem(errno);
    struct stat st{};
    std::string problem = ::fstat(fd, &st) != 0 ? systemProblem(errno) : statProblem(st, what, max_bytes);
    if (problem.empty()) {
        out.resize(size_t(st.st_size));
        size_t done = 0;
        while (done < out.size()) {
            const ssize_t n = ::read(fd, reinterpret_cast<char*>(out.data()) + done, out.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) { problem = systemProblem(errno); break; }
            if (n == 0) { problem = "cannot be read: it shrank while being read"; break; }
            done += size_t(n);
        }
    }
    ::close(fd);
    if (!problem.empty()) out.clear();
    return problem;
}

} // namespace

std::string inputFileProblem(const std::string& path, const std::string& what, uint64_t max_bytes) {
    struct stat st{};
    if (::stat(path.c_str(), &st) != 0) return systemProblem(errno);
    return statProblem(st, what, max_bytes);
}

std::string readInputFile(const std::string& path, const std::string& what, uint64_t max_bytes, std::string& out) {
    return readInto(path, what, max_bytes, out);
}

std::string readInputFile(const std::string& path, const std::string& what, uint64_t max_bytes,
                          std::vector<unsigned char>& out) {
    return readInto(path, what, max_bytes, out);
}

std::string readInputFile(const std::string& path, const std::string& what, uint64_t max_bytes) {
    std::string bytes;
    if (const std::string problem = readInputFile(path, what, max_bytes, bytes); !problem.empty())
        throw InputError(path + ": " + problem);
    return bytes;
}

std::string fileInsideFolder(const std::string& path, const std::string& folder, bool allow_outside, std::string& problem) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path file = fs::weakly_canonical(fs::path(path), ec);
    if (ec) {
        problem = "cannot be resolved: " + ec.message();
        return {};
    }
    if (allow_outside) return file.string();
    const fs::path base = fs::weakly_canonical(fs::path(folder.empty() ? "." : folder), ec);
    const fs::path relative = file.lexically_relative(base);
    if (ec || relative.empty() || *relative.begin() == "..") {
        problem = "lies outside the scene's folder " + base.string() +
                  " (an absolute or ../ path, or a link out of it; --allow-outside-uris permits it)";
        return {};
    }
    return file.string();
}

} // namespace bubble

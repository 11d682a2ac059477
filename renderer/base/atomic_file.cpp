#include "base/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>

namespace bubble {

namespace fs = std::filesystem;

std::string temporaryPathFor(const std::string& path) {
    const fs::path target(path);
    return (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) +
                                    target.extension().string()))
        .string();
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
    const fs::path target(path);
    std::error_code ec;
    if (target.has_parent_path()) {
        fs::create_directories(target.parent_path(), ec);
        if (ec) throw FileWriteError(path + ": cannot create the folder " + target.parent_path().string() + ": " + ec.message());
    }
    if (fs::is_directory(target, ec)) throw FileWriteError(path + ": is a directory");
    const std::string temp = temporaryPathFor(path);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw FileWriteError(path + ": cannot write: " + std::strerror(errno));
    auto fail = [&](const char* what, int error, bool close_fd) {
        if (close_fd) ::close(fd);
        ::unlink(temp.c_str());
        throw FileWriteError(path + ": " + what + ": " + std::strerror(error));
    };
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail("cannot write", n < 0 ? errno : ENOSPC, true);
        done += size_t(n);
    }
    if (::fsync(fd) != 0) fail("cannot flush to disk", errno, true);
    if (::close(fd) != 0) fail("cannot close", errno, false);
    if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot rename the finished file into place", errno, false);
}

} // namespace bubble

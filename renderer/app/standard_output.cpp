#include "app/standard_output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace bubble {

namespace {

[[noreturn]] void failed(int error) {
    throw std::runtime_error(std::string("standard output: ") + (error ? std::strerror(error) : "write error"));
}

// stdio may drop what it could not write, and says only that a write failed: the reason is
// errno, if nothing has failed since (what a write fails with, else unknown).
int writeError(int error) {
    for (int e : {ENOSPC, EBADF, EPIPE, EIO, EFBIG, EDQUOT})
        if (error == e) return e;
    return 0;
}

} // namespace

void reserveStandardStreams() {
    for (int fd = 0; fd <= 2; ++fd)
        if (fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
            const int opened = open("/dev/null", fd == 2 ? O_WRONLY : O_RDONLY); // the lowest free number: fd
            if (opened != fd && opened >= 0) close(opened);
        }
}

void checkStandardOutput() {
    if (!std::ferror(stdout)) return;
    const int earlier = writeError(errno);
    errno = 0;
    std::fflush(stdout); // what stdio kept fails again, with its reason
    failed(errno ? errno : earlier);
}

void finishStandardOutput() {
    const int earlier = errno;
    if (std::fflush(stdout) != 0) failed(errno);
    errno = earlier;
    checkStandardOutput();
}

} // namespace bubble

#pragma once
// Standard output, checked: a command whose output was lost (a full disk, a closed stream)
// fails with exit status 1 and says why, rather than exit 0.
namespace bubble {

// Opens /dev/null on whichever of descriptors 0-2 is closed: else the next file opened takes
// its number, and printf writes into it. Standard output gets it read-only, so that a write
// fails and is reported.
void reserveStandardStreams();
// Throws std::runtime_error "standard output: REASON" once a write to it has failed (cheap:
// for loops that stream rows).
void checkStandardOutput();
// The same after flushing what is buffered: at the end of a command.
void finishStandardOutput();

} // namespace bubble

#pragma once
// Every file a command writes, checked before any work: each name as checkOutputPath checks it,
// and none the same file as another of its outputs or as one of its inputs. Names are compared
// resolved (absolute, through links); frame patterns by the names they expand to.
#include <initializer_list>
#include <string>
#include <vector>

namespace bubble {

class OutputFiles {
public:
    // A file the command reads, which no output may overwrite; `what` names it ("the scene",
    // "--load-state"). `except`: an output that may name it (a shot's checkpoints, resumed from
    // one of their own, are written only after it).
    void input(const std::string& what, const std::string& path, const std::string& except = "");
    // A file the command writes, one of `extensions` (none given: any).
    void output(const std::string& option, const std::string& path, std::initializer_list<const char*> extensions);
    // Files numbered by a pattern with one %d (checkFramePattern's rules for `count` frames),
    // for the frame numbers first .. first + count - 1.
    void pattern(const std::string& option, const std::string& pattern, long first, long count,
                 std::initializer_list<const char*> extensions);

private:
    struct Entry {
        std::string what;
        bool input = false;
        std::string except; // an input's output that may name it
        std::string prefix;     // resolved; the whole name where there is no conversion
        std::string conversion; // "%04d", or empty
        std::string suffix;
        long first = 0, last = 0;
        std::string given; // as given, for messages
    };
    void add(Entry entry);
    std::vector<Entry> entries_;
};

} // namespace bubble

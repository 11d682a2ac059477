#pragma once
// Bad input from a person's file: the message names the file, the object and what is wrong.
// The command line turns it into exit status 2.
#include <stdexcept>
#include <string>

namespace bubble {

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace bubble

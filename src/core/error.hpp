#pragma once
#include <stdexcept>
#include <string>

namespace gs {
// Bad input from the user: a configuration key, a file, an argument.  The CLI turns it into
// a one-line message and exit code 2.  The message names the key or file and the reason.
class InputError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};
} // namespace gs

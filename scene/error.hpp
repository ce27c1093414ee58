#pragma once
// Errors that leave valo with a documented exit code (docs/design.md, "Command line").

#include <stdexcept>
#include <string>

namespace valo::scene {

// Bad input from the user (a scene, mesh, image or option): exit code 2. The message is one
// line that names the file (and the key path or term) and says what is wrong.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace valo::scene

#pragma once
// The one error type for bad user input (files, options, fields). The command
// line prints what() as a single line and exits with status 2.
#include <stdexcept>
#include <string>

namespace gnep::cosim {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// "<where>: field '<field>': expected <expected>, got <got>"; `where` is a file
// (with ":line" where known) or "command line". Inline, so that libraries
// which must not link gnep_cosim (vil_bridge) report errors the same way.
inline InputError field_error(const std::string& where, const std::string& field, const std::string& expected,
                              const std::string& got) {
  std::string message = where + ": field '" + field + "': expected " + expected;
  if (!got.empty()) message += ", got " + got;
  return InputError(message);
}

}  // namespace gnep::cosim

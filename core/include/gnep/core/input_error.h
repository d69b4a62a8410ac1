// The one error type for bad user input (files, options, fields). The
// programs print what() as a single line and exit with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace gnep::core {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// "<where>: field '<field>': expected <expected>, got <got>"; `where` is a file
// (with ":line" where known) or "command line".
inline InputError field_error(const std::string& where, const std::string& field, const std::string& expected,
                              const std::string& got) {
  std::string message = where + ": field '" + field + "': expected " + expected;
  if (!got.empty()) message += ", got " + got;
  return InputError(message);
}

// Throws field_error(where, field, expected, got) unless ok: one check of an
// options struct's validate(), with the offending value printed.
void require_field(const std::string& where, bool ok, const std::string& field, const std::string& expected,
                   double got);

}  // namespace gnep::core

#include "cosim/input_error.hpp"

namespace gnep::cosim {

InputError field_error(const std::string& where, const std::string& field,
                       const std::string& expected, const std::string& got) {
  std::string message = where + ": field '" + field + "': expected " + expected;
  if (!got.empty()) message += ", got " + got;
  return InputError(message);
}

}  // namespace gnep::cosim

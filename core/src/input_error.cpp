#include "gnep/core/input_error.h"

#include <sstream>

namespace gnep::core {

void require_field(const std::string& where, bool ok, const std::string& field, const std::string& expected,
                   double got) {
  if (ok) return;
  std::ostringstream printed;
  printed << got;
  throw field_error(where, field, expected, printed.str());
}

}  // namespace gnep::core

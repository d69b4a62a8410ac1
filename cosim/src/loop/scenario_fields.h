#pragma once
// Private to the loop room: the reader of one scenario file's fields, shared
// by scenario.cpp and the sections parsed in their own files
// (scenario_traffic.cpp). Every error names file, line and field.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "gnep/core/input_error.h"

namespace gnep::cosim {

// Reads the fields of one YAML file, with every error naming file, line and field.
class FieldReader {
 public:
  explicit FieldReader(std::filesystem::path file) : file_(std::move(file)) {}

  std::string where(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    return mark.line >= 0 ? file_.string() + ":" + std::to_string(mark.line + 1) : file_.string();
  }

  core::InputError error(const YAML::Node& node, const std::string& field, const std::string& expected) const {
    std::string got;
    if (node.IsScalar()) got = "'" + node.Scalar() + "'";
    else if (node.IsSequence()) got = "a list";
    else if (node.IsMap()) got = "a mapping";
    return core::field_error(where(node), field, expected, got);
  }

  double number(const YAML::Node& node, const std::string& field, double lo, double hi,
                const std::string& unit) const {
    const std::string expected = "a number in [" + format_number(lo) + ", " + format_number(hi) + "]" +
                                 (unit.empty() ? "" : " " + unit);
    if (!node.IsScalar()) throw error(node, field, expected);
    double value = 0.0;
    try {
      std::size_t used = 0;
      value = std::stod(node.Scalar(), &used);
      if (used != node.Scalar().size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw error(node, field, expected);
    }
    if (!std::isfinite(value) || value < lo || value > hi) throw error(node, field, expected);
    return value;
  }

  int integer(const YAML::Node& node, const std::string& field, int lo, int hi) const {
    const double value = number(node, field, lo, hi, "");
    if (value != std::floor(value)) {
      throw error(node, field, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(value);
  }

  bool boolean(const YAML::Node& node, const std::string& field) const {
    if (node.IsScalar() && node.Scalar() == "true") return true;
    if (node.IsScalar() && node.Scalar() == "false") return false;
    throw error(node, field, "true or false");
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar() || node.Scalar().empty()) throw error(node, field, "a non-empty string");
    return node.Scalar();
  }

  std::filesystem::path existing_file(const YAML::Node& node, const std::string& field) const {
    std::filesystem::path path = text(node, field);
    if (path.is_relative()) path = file_.parent_path() / path;
    path = path.lexically_normal();
    if (!std::filesystem::is_regular_file(path)) {
      throw core::field_error(where(node), field, "an existing file", "'" + path.string() + "' (not found)");
    }
    return path;
  }

  // Calls handlers[key] for each key of the mapping; an unknown key is an error.
  using Handler = std::function<void(const YAML::Node&, const std::string& field)>;
  void each_field(const YAML::Node& map, const std::string& prefix,
                  const std::map<std::string, Handler>& handlers) const {
    if (!map.IsMap()) throw error(map, prefix.empty() ? "(top level)" : prefix, "a mapping of fields");
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      const std::string field = prefix.empty() ? key : prefix + "." + key;
      auto handler = handlers.find(key);
      if (handler == handlers.end()) {
        std::string known;
        for (const auto& [name, unused] : handlers) known += (known.empty() ? "" : ", ") + name;
        throw core::field_error(where(entry.first), field, "one of the known fields (" + known + ")",
                          "an unknown field");
      }
      handler->second(entry.second, field);
    }
  }

 private:
  static std::string format_number(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  }

  std::filesystem::path file_;
};

}  // namespace gnep::cosim

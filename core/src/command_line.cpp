#include "gnep/core/command_line.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gnep/core/input_error.h"

namespace gnep::core {

std::optional<std::string> ParsedOptions::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> ParsedOptions::get_all(const std::string& name) const {
  auto it = all_values_.find(name);
  return it == all_values_.end() ? std::vector<std::string>{} : it->second;
}

ParsedOptions parse_options(const std::vector<OptionSpec>& specs, const std::vector<std::string>& args,
                            const std::string& command, const std::string& program) {
  const std::string help = program + (command.empty() ? "" : " " + command) + " --help";
  ParsedOptions parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto spec = std::find_if(specs.begin(), specs.end(), [&](const OptionSpec& s) { return s.name == arg; });
    if (spec == specs.end()) {
      throw InputError("command line: unknown option '" + arg + "' (see '" + help + "')");
    }
    if (spec->value_name.empty()) {
      parsed.set(arg, "");
      continue;
    }
    if (i + 1 >= args.size()) {
      throw InputError("command line: option '" + arg + "' expects a value " + spec->value_name);
    }
    parsed.set(arg, args[++i]);
  }
  return parsed;
}

void reject_repeated_options(const std::vector<OptionSpec>& specs, const ParsedOptions& parsed) {
  for (const auto& spec : specs) {
    if (parsed.get_all(spec.name).size() > 1)
      throw field_error("command line", spec.name, "the option once", "it twice");
  }
}

std::string format_options_help(const std::vector<OptionSpec>& specs) {
  std::string out;
  for (const auto& spec : specs) {
    std::string left = "  " + spec.name + (spec.value_name.empty() ? "" : " " + spec.value_name);
    if (left.size() < 26)
      left.resize(26, ' ');
    else
      left += "\n" + std::string(26, ' ');
    // Continuation lines of a long help text line up under its first line.
    std::string help = spec.help;
    for (std::size_t pos = 0; (pos = help.find('\n', pos)) != std::string::npos; pos += 27) {
      help.insert(pos + 1, std::string(26, ' '));
    }
    out += left + help + "\n";
  }
  return out;
}

unsigned long long parse_count(const std::string& option, const std::string& text, unsigned long long lo,
                               unsigned long long hi) {
  const std::string expected = "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (text.empty() || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw field_error("command line", option, expected, "'" + text + "'");
  }
  unsigned long long value = 0;
  try {
    value = std::stoull(text);
  } catch (const std::exception&) {
    throw field_error("command line", option, expected, "'" + text + "'");
  }
  if (value < lo || value > hi) throw field_error("command line", option, expected, "'" + text + "'");
  return value;
}

namespace {

// "0.5", "100", "-1e+06": the shortest text that reads back as the bound.
std::string bound_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", v);
  return text;
}

}  // namespace

double parse_real(const std::string& option, const std::string& text, double lo, double hi, bool lo_open) {
  const std::string expected =
      "a number in " + std::string(lo_open ? "(" : "[") + bound_text(lo) + ", " + bound_text(hi) + "]";
  const auto refuse = [&] { return field_error("command line", option, expected, "'" + text + "'"); };
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) throw refuse();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) throw refuse();
  if ((lo_open ? value <= lo : value < lo) || value > hi) throw refuse();
  return value;
}

}  // namespace gnep::core

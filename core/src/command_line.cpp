#include "gnep/core/command_line.h"

#include <algorithm>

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
                            const std::string& command) {
  ParsedOptions parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto spec = std::find_if(specs.begin(), specs.end(), [&](const OptionSpec& s) { return s.name == arg; });
    if (spec == specs.end()) {
      throw InputError("command line: unknown option '" + arg + "' (see 'gnep-cosim " + command + " --help')");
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

std::string format_options_help(const std::vector<OptionSpec>& specs) {
  std::string out;
  for (const auto& spec : specs) {
    std::string left = "  " + spec.name + (spec.value_name.empty() ? "" : " " + spec.value_name);
    if (left.size() < 26) left.resize(26, ' ');
    else left += "\n" + std::string(26, ' ');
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

}  // namespace gnep::core

#pragma once
// A small option parser for the programs' commands (gnep-cosim run, sweep,
// solve, vil, and gnep-car-sim): --name VALUE options and --name flags, each
// with its help text, so that --help and the errors come from the same table.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gnep::core {

struct OptionSpec {
  std::string name;        // "--scenario"
  std::string value_name;  // "FILE"; empty for a flag
  std::string help;
};

class ParsedOptions {
 public:
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> get(const std::string& name) const;
  // Every value given to a repeatable option, in order (get() has the last).
  std::vector<std::string> get_all(const std::string& name) const;
  void set(const std::string& name, std::string value) {
    all_values_[name].push_back(value);
    values_[name] = std::move(value);
  }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
};

// Throws core::InputError for an unknown option or a missing value. The
// unknown-option error points at "<program> <command> --help" (no command:
// "<program> --help", for a program without subcommands).
ParsedOptions parse_options(const std::vector<OptionSpec>& specs, const std::vector<std::string>& args,
                            const std::string& command, const std::string& program = "gnep-cosim");
// Throws core::InputError naming the first option of `specs` given more than
// once, for programs where a repeated option is a mistake rather than a list.
void reject_repeated_options(const std::vector<OptionSpec>& specs, const ParsedOptions& parsed);
std::string format_options_help(const std::vector<OptionSpec>& specs);

// Reads a whole number in [lo, hi] given to `option`; throws core::InputError.
unsigned long long parse_count(const std::string& option, const std::string& text, unsigned long long lo,
                               unsigned long long hi);

// Reads a finite real number in [lo, hi], or (lo, hi] when lo_open, given to
// `option`; throws core::InputError ("expected a number in (0, 100], got
// 'fast'"). Leading blanks, trailing text, inf and nan are refused.
double parse_real(const std::string& option, const std::string& text, double lo, double hi, bool lo_open = false);

}  // namespace gnep::core

// Command-line options for one subcommand: declared with their help text,
// parsed strictly (unknown options and malformed values are errors naming
// the option, the value and what was expected), read back typed and bounded.
#pragma once

#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace telenano::app {

class Args {
 public:
  // `command` is e.g. "telenano sample"; `synopsis` the one-line usage after it.
  Args(std::string command, std::string synopsis, std::string description);

  // Declarations (chainable). Option names include the dashes: "--pixels".
  Args& option(const std::string& name, const std::string& value_name, const std::string& help);
  Args& flag(const std::string& name, const std::string& help);
  Args& positional(const std::string& name, const std::string& help, bool required = true);
  // Any number (0 or more) of this last positional: "NAME..." once in --help.
  Args& repeated_positional(const std::string& name, const std::string& help);
  // Alias, e.g. "-o" for "--output".
  Args& alias(const std::string& short_name, const std::string& long_name);
  // The file a command writes: --output VALUE_NAME, with -o for it (every
  // command that writes one file spells it so).
  Args& output(const std::string& value_name, const std::string& help);

  // Parse argv (without the program and subcommand names). Returns false when
  // --help was given (the help has been printed to stdout). Throws
  // telenano::InputError on bad usage.
  bool parse(const std::vector<std::string>& argv);
  std::string help_text() const;

  bool has(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  std::string positional_at(std::size_t i) const;

  std::string str(const std::string& name, const std::string& fallback = "") const;
  std::optional<std::string> opt_str(const std::string& name) const;
  // Finite number within [min, max]; `fallback` when the option is absent.
  double number(const std::string& name, double fallback, double min, double max) const;
  std::optional<double> opt_number(const std::string& name, double min, double max) const;
  long long integer(const std::string& name, long long fallback, long long min, long long max) const;
  // Comma-separated numbers, between min_count and max_count of them.
  std::vector<double> numbers(const std::string& name, std::size_t min_count, std::size_t max_count, double min,
                              double max) const;
  // One of `allowed`.
  std::string choice(const std::string& name, const std::string& fallback,
                     std::initializer_list<const char*> allowed) const;
  bool boolean(const std::string& name, bool fallback) const;  // true|false|1|0|yes|no

  // Throws a usage error that names this command.
  [[noreturn]] void fail(const std::string& why) const;

 private:
  struct Spec {
    std::string value_name;  // empty for flags
    std::string help;
  };
  std::string command_, synopsis_, description_;
  std::vector<std::pair<std::string, Spec>> specs_;  // declaration order, for --help
  std::map<std::string, std::string> aliases_;
  std::vector<std::pair<std::string, std::string>> positional_specs_;
  std::size_t required_positionals_ = 0;
  bool repeated_last_ = false;
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
  const Spec* spec(const std::string& name) const;
};

// Parse "1e-6" or "-3.5" strictly (whole string, finite). nullopt otherwise.
std::optional<double> parse_double(const std::string& text);
// Why `text` is not a finite number within [min, max] ("" when it is): how
// the command line (and the GUI's scripts) refuse a number.
std::string number_problem(const std::string& text, double min, double max);
std::optional<long long> parse_integer(const std::string& text);

}  // namespace telenano::app

// Command-line flags of every cfsnav binary: `--name value`, `--name=value`, boolean `--name`,
// comma-separated lists of numbers, repeatable flags, positional arguments, and `--help`. A
// binary registers what it accepts, then Parse() returns the first error as a one-line Status
// naming the flag and the value. Every number has its range: a value outside it is such an
// error. A flag whose default comes from elsewhere (the config) is an optional that stays empty
// unless the flag is given. Single-threaded: used from main() only.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/util/status.h"

namespace cfsnav {

// Closed ranges of numeric flags.
struct IntRange {
  int64_t min = 0, max = std::numeric_limits<int64_t>::max();
};
struct DoubleRange {
  double min = 0, max = std::numeric_limits<double>::max();
};

class FlagParser {
 public:
  FlagParser(std::string program, std::string summary);

  void AddString(const std::string& name, std::string* out, std::string help);
  void AddInt(const std::string& name, int64_t* out, IntRange range, std::string help);
  void AddInt(const std::string& name, std::optional<int64_t>* out, IntRange range, std::string help);
  void AddDouble(const std::string& name, double* out, DoubleRange range, std::string help);
  void AddDouble(const std::string& name, std::optional<double>* out, DoubleRange range, std::string help);
  // A comma-separated list ("1,2,4"), every item in `range`; given, it replaces the default.
  void AddIntList(const std::string& name, std::vector<int64_t>* out, IntRange range, std::string help);
  void AddDoubleList(const std::string& name, std::vector<double>* out, DoubleRange range, std::string help);
  void AddBool(const std::string& name, bool* out, std::string help);
  void AddRepeated(const std::string& name, std::vector<std::string>* out, std::string help);
  // Accept positional arguments (collected in order); without this they are an error.
  void AllowPositional(std::vector<std::string>* out, std::string usage);

  // Stops at the first error. `--help` sets help_requested() and stops parsing.
  Status Parse(int argc, const char* const* argv);
  Status Parse(const std::vector<std::string>& args);  // args without the program name

  bool help_requested() const { return help_requested_; }
  std::string Usage() const;

 private:
  struct Flag {
    std::string name;
    std::string help;
    bool takes_value = true;
    bool seen = false;
    bool repeatable = false;
    std::function<Status(const std::string&)> set;
  };
  Flag* Find(const std::string& name);
  void Add(Flag flag);

  std::string program_;
  std::string summary_;
  std::vector<Flag> flags_;
  std::vector<std::string>* positional_ = nullptr;
  std::string positional_usage_;
  bool help_requested_ = false;
};

}  // namespace cfsnav

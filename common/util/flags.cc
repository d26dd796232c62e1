#include "common/util/flags.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <sstream>

namespace cfsnav {
namespace {

Status BadValue(const std::string& name, const std::string& value, const std::string& why) {
  return InvalidArgument("--" + name + " = \"" + value + "\": " + why);
}

// The reason `v` is not a value in `range`, or "" when it is one (then *out holds it).
std::string ReadInt(const std::string& v, IntRange range, int64_t* out) {
  int64_t parsed = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), parsed);
  if (ec != std::errc() || end != v.data() + v.size() || v.empty()) return "expected an integer";
  if (parsed < range.min || parsed > range.max) {
    return "must be in [" + std::to_string(range.min) + ", " + std::to_string(range.max) + "]";
  }
  *out = parsed;
  return "";
}

std::string ReadDouble(const std::string& v, DoubleRange range, double* out) {
  double parsed = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), parsed);
  if (ec != std::errc() || end != v.data() + v.size() || v.empty() || !std::isfinite(parsed)) {
    return "expected a finite number";
  }
  if (parsed < range.min || parsed > range.max) {
    std::ostringstream why;
    why << "must be in [" << range.min << ", " << range.max << "]";
    return why.str();
  }
  *out = parsed;
  return "";
}

template <typename T, typename Range>
Status ParseOne(const std::string& name, const std::string& v, Range range, T* out,
                std::string (*read)(const std::string&, Range, T*)) {
  const std::string why = read(v, range, out);
  return why.empty() ? Status::Ok() : BadValue(name, v, why);
}

// A comma-separated list: every item read by `read`, at least one item, no empty ones.
template <typename T, typename Range>
Status ParseList(const std::string& name, const std::string& v, Range range, std::vector<T>* out,
                 std::string (*read)(const std::string&, Range, T*)) {
  std::vector<T> items;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = std::min(v.find(',', start), v.size());
    const std::string item = v.substr(start, comma - start);
    T parsed{};
    if (const std::string why = read(item, range, &parsed); !why.empty()) {
      return BadValue(name, v, "item " + std::to_string(items.size() + 1) + " (\"" + item + "\") " + why);
    }
    items.push_back(parsed);
    if (comma == v.size()) break;
    start = comma + 1;
  }
  *out = std::move(items);
  return Status::Ok();
}

}  // namespace

FlagParser::FlagParser(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

void FlagParser::Add(Flag flag) {
  assert(Find(flag.name) == nullptr && "flag registered twice");
  flags_.push_back(std::move(flag));
}

FlagParser::Flag* FlagParser::Find(const std::string& name) {
  for (auto& f : flags_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void FlagParser::AddString(const std::string& name, std::string* out, std::string help) {
  Add({name, std::move(help), true, false, false, [out](const std::string& v) {
         *out = v;
         return Status::Ok();
       }});
}

void FlagParser::AddInt(const std::string& name, int64_t* out, IntRange range, std::string help) {
  Add({name, std::move(help), true, false, false,
       [name, out, range](const std::string& v) { return ParseOne(name, v, range, out, ReadInt); }});
}

void FlagParser::AddInt(const std::string& name, std::optional<int64_t>* out, IntRange range, std::string help) {
  Add({name, std::move(help), true, false, false, [name, out, range](const std::string& v) {
         int64_t parsed = 0;
         CFSNAV_RETURN_IF_ERROR(ParseOne(name, v, range, &parsed, ReadInt));
         *out = parsed;
         return Status::Ok();
       }});
}

void FlagParser::AddDouble(const std::string& name, double* out, DoubleRange range, std::string help) {
  Add({name, std::move(help), true, false, false,
       [name, out, range](const std::string& v) { return ParseOne(name, v, range, out, ReadDouble); }});
}

void FlagParser::AddDouble(const std::string& name, std::optional<double>* out, DoubleRange range, std::string help) {
  Add({name, std::move(help), true, false, false, [name, out, range](const std::string& v) {
         double parsed = 0;
         CFSNAV_RETURN_IF_ERROR(ParseOne(name, v, range, &parsed, ReadDouble));
         *out = parsed;
         return Status::Ok();
       }});
}

void FlagParser::AddIntList(const std::string& name, std::vector<int64_t>* out, IntRange range, std::string help) {
  Add({name, std::move(help), true, false, false,
       [name, out, range](const std::string& v) { return ParseList(name, v, range, out, ReadInt); }});
}

void FlagParser::AddDoubleList(const std::string& name, std::vector<double>* out, DoubleRange range, std::string help) {
  Add({name, std::move(help), true, false, false,
       [name, out, range](const std::string& v) { return ParseList(name, v, range, out, ReadDouble); }});
}

void FlagParser::AddBool(const std::string& name, bool* out, std::string help) {
  Add({name, std::move(help), false, false, false, [name, out](const std::string& v) {
         if (v == "true" || v == "1") {
           *out = true;
         } else if (v == "false" || v == "0") {
           *out = false;
         } else {
           return BadValue(name, v, "expected true or false");
         }
         return Status::Ok();
       }});
}

void FlagParser::AddRepeated(const std::string& name, std::vector<std::string>* out, std::string help) {
  Add({name, std::move(help), true, false, true, [out](const std::string& v) {
         out->push_back(v);
         return Status::Ok();
       }});
}

void FlagParser::AllowPositional(std::vector<std::string>* out, std::string usage) {
  positional_ = out;
  positional_usage_ = std::move(usage);
}

Status FlagParser::Parse(int argc, const char* const* argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return Parse(args);
}

Status FlagParser::Parse(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      help_requested_ = true;
      return Status::Ok();
    }
    if (arg.rfind("--", 0) != 0 || arg.size() == 2) {
      if (positional_ == nullptr) {
        return InvalidArgument("unexpected argument \"" + arg + "\" (see --help)");
      }
      positional_->push_back(arg);
      continue;
    }
    const auto eq = arg.find('=');
    const std::string name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    Flag* flag = Find(name);
    if (flag == nullptr) return InvalidArgument("unknown flag --" + name + " (see --help)");
    if (flag->seen && !flag->repeatable) {
      return InvalidArgument("--" + name + " given more than once");
    }
    flag->seen = true;
    std::string value;
    if (eq != std::string::npos) {
      value = arg.substr(eq + 1);
    } else if (!flag->takes_value) {
      value = "true";
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      return InvalidArgument("--" + name + ": missing value");
    }
    CFSNAV_RETURN_IF_ERROR(flag->set(value));
  }
  return Status::Ok();
}

std::string FlagParser::Usage() const {
  std::ostringstream out;
  out << "usage: " << program_ << (positional_ ? " " + positional_usage_ : std::string()) << " [flags]\n"
      << summary_ << "\n\nflags:\n";
  for (const auto& f : flags_) {
    std::string left = "  --" + f.name + (f.takes_value ? " VALUE" : "");
    if (left.size() < 28) left.resize(28, ' ');
    out << left << " " << f.help << (f.repeatable ? " (repeatable)" : "") << "\n";
  }
  out << "  --help                       this text\n";
  return out.str();
}

}  // namespace cfsnav

#include "common/config/config_loader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

namespace cfsnav {
namespace {

// The text between the first `open` and the next double quote, or nothing.
std::optional<std::string> Quoted(const std::string& message, const std::string& open) {
  const std::size_t at = message.find(open);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t begin = at + open.size(), close = message.find('"', begin);
  if (close == std::string::npos) return std::nullopt;
  return message.substr(begin, close - begin);
}

bool IsWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// "name" when `before` ends in "name :" (spaces allowed around the colon), else nothing.
std::optional<std::string> FieldBeforeColon(std::string_view before) {
  std::size_t end = before.size();
  while (end > 0 && std::isspace(static_cast<unsigned char>(before[end - 1]))) --end;
  if (end == 0 || before[end - 1] != ':') return std::nullopt;
  --end;
  while (end > 0 && std::isspace(static_cast<unsigned char>(before[end - 1]))) --end;
  std::size_t start = end;
  while (start > 0 && IsWordChar(before[start - 1])) --start;
  if (start == end) return std::nullopt;
  return std::string(before.substr(start, end - start));
}

// Moves *column back to where `token` starts on the line, when it is found before it.
void BackToToken(std::string_view line_text, const std::string& token, int* column) {
  const auto start = line_text.substr(0, static_cast<std::size_t>(*column) + 1).rfind(token);
  if (start != std::string_view::npos) *column = static_cast<int>(start);
}

// Protobuf's messages name fields by their full proto name and sometimes omit which field a
// bad value belongs to; rewrite them into the house form.
// Protobuf reports an unknown field or enum value after the token; *column is moved back to
// where the token starts. Plain string scanning, no std::regex: the fuzzer found regex
// matching to cost milliseconds per error, growing with the line's length.
std::string Rephrase(const std::string& message, std::string_view line_text, int* column) {
  if (message.rfind("Message type \"", 0) == 0) {
    const auto type = Quoted(message, "Message type \"");
    const auto name = Quoted(message, "\" has no field named \"");
    if (type && name) {
      BackToToken(line_text, *name, column);
      return "unknown field \"" + *name + "\" in " + type->substr(type->rfind('.') + 1);
    }
  }
  std::string text = message;
  if (!text.empty() && text.back() == '.') text.pop_back();
  if (!text.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  if (const auto value = Quoted(message, "value of \""); value && message.find("\" for field") != std::string::npos) {
    BackToToken(line_text, *value, column);  // the message already names the field
    return text;
  }
  // Value errors ("Expected integer, got: abc") point at the value: name the field before it.
  if (const auto field = FieldBeforeColon(line_text.substr(0, std::min<std::size_t>(*column, line_text.size())))) {
    return *field + ": " + text;
  }
  return text;
}

class FirstErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  explicit FirstErrorCollector(std::string_view text) : text_(text) {}

  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    if (has_error_) return;
    has_error_ = true;
    line_ = line;
    column_ = column;  // Rephrase may move it
    message_ = Rephrase(message, LineText(line), &column_);
  }

  bool has_error() const { return has_error_; }
  std::string Format(std::string_view source) const {
    std::ostringstream out;
    out << source << ":" << line_ + 1 << ":" << column_ + 1 << ": " << message_;
    return out.str();
  }

 private:
  std::string_view LineText(int line) const {
    std::size_t start = 0;
    for (int i = 0; i < line && start != std::string_view::npos; ++i) {
      start = text_.find('\n', start);
      if (start != std::string_view::npos) ++start;
    }
    if (start == std::string_view::npos) return {};
    const std::size_t end = text_.find('\n', start);
    return text_.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
  }

  std::string_view text_;
  bool has_error_ = false;
  int line_ = 0;
  int column_ = 0;
  std::string message_;
};

// Clears in `*base` every repeated field that `over` sets, in every message `over` sets.
void ClearListsSetIn(const google::protobuf::Message& over, google::protobuf::Message* base) {
  const google::protobuf::Reflection* r = over.GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  r->ListFields(over, &fields);
  for (const google::protobuf::FieldDescriptor* f : fields) {
    if (f->is_repeated()) {
      base->GetReflection()->ClearField(base, f);
    } else if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      ClearListsSetIn(r->GetMessage(over, f), base->GetReflection()->MutableMessage(base, f));
    }
  }
}

}  // namespace

Status ParseTextProto(std::string_view text, std::string_view source, google::protobuf::Message* out) {
  FirstErrorCollector errors(text);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  const bool ok = parser.ParseFromString(std::string(text), out);
  if (errors.has_error()) return InvalidArgument(errors.Format(source));
  if (!ok) return InvalidArgument(std::string(source) + ": not a valid " + out->GetDescriptor()->name());
  return Status::Ok();
}

Status LoadTextProtoFile(const std::string& path, const std::string& what, google::protobuf::Message* out) {
  // A device or a pipe (--config /dev/zero, --set realism=@/dev/stdin) would be read forever.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    return InvalidArgument(path + ": not a regular file (a " + what + " is read from one)");
  }
  if (!ec && std::filesystem::is_regular_file(status)) {
    const auto bytes = std::filesystem::file_size(path, ec);
    if (!ec && bytes > kMaxTextProtoBytes) {
      return InvalidArgument(path + ": " + std::to_string(bytes) + " bytes, more than a " + what + "'s limit of " +
                             std::to_string(kMaxTextProtoBytes));
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(path + ": cannot open " + what);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return InvalidArgument(path + ": read error");
  return ParseTextProto(buffer.str(), path, out);
}

Expected<config::Config> ParseConfigText(std::string_view text, std::string_view source) {
  config::Config cfg;
  CFSNAV_RETURN_IF_ERROR(ParseTextProto(text, source, &cfg));
  return cfg;
}

void OverlayConfig(const config::Config& over, config::Config* base) {
  ClearListsSetIn(over, base);
  base->MergeFrom(over);  // now a set list is appended to an empty one: it replaces the base's
}

Expected<config::Config> LoadConfigFile(const std::string& path) {
  // The chain from `path` down to the file that names no base, each with its text's source.
  std::vector<std::pair<std::string, config::Config>> chain;
  std::vector<std::string> seen;  // the files' canonical paths, to tell a cycle
  std::string file = path;
  while (true) {
    config::Config cfg;
    CFSNAV_RETURN_IF_ERROR(LoadTextProtoFile(file, "config file", &cfg));
    std::error_code ec;
    const std::string canonical = std::filesystem::weakly_canonical(file, ec).string();
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) {
      std::string names;
      for (const auto& [name, ignored] : chain) names += name + " -> ";
      return InvalidArgument(path + ": base: the bases form a cycle: " + names + file);
    }
    seen.push_back(canonical);
    const std::string base = cfg.base();
    chain.emplace_back(file, std::move(cfg));
    if (base.empty()) break;
    if (static_cast<int>(chain.size()) > kMaxConfigBases) {
      return InvalidArgument(path + ": base: more than " + std::to_string(kMaxConfigBases) + " bases deep");
    }
    const std::filesystem::path next = std::filesystem::path(file).parent_path() / base;
    if (!std::filesystem::exists(next, ec)) {
      return NotFound(file + ": base = \"" + base + "\": no such file (" + next.lexically_normal().string() + ")");
    }
    file = next.lexically_normal().string();
  }
  config::Config resolved = std::move(chain.back().second);
  for (auto it = chain.rbegin() + 1; it != chain.rend(); ++it) OverlayConfig(it->second, &resolved);
  resolved.clear_base();
  return resolved;
}

}  // namespace cfsnav

#include "common/config/config_override.h"

#include "common/config/config_loader.h"

#include <charconv>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

namespace cfsnav {
namespace {

namespace pb = google::protobuf;

class MessageCollector : public pb::io::ErrorCollector {
 public:
  void AddError(int, pb::io::ColumnNumber, const std::string& message) override {
    if (message_.empty()) message_ = message;
  }
  std::string message() const {
    std::string m = message_.empty() ? "cannot parse the value" : message_;
    if (m.back() == '.') m.pop_back();
    m[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(m[0])));
    return m;
  }

 private:
  std::string message_;
};

struct PathSegment {
  std::string name;
  int index = -1;  // -1: no index given
};

Expected<std::vector<PathSegment>> SplitPath(const std::string& path) {
  std::vector<PathSegment> segments;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t dot = path.find('.', start);
    if (dot == std::string::npos) dot = path.size();
    std::string part = path.substr(start, dot - start);
    PathSegment seg;
    if (const auto open = part.find('['); open != std::string::npos) {
      if (part.back() != ']') return InvalidArgument("malformed index in \"" + part + "\"");
      const std::string digits = part.substr(open + 1, part.size() - open - 2);
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), seg.index);
      if (ec != std::errc() || end != digits.data() + digits.size() || seg.index < 0) {
        return InvalidArgument("malformed index in \"" + part + "\"");
      }
      part.resize(open);
    }
    if (part.empty()) return InvalidArgument("empty field name in path \"" + path + "\"");
    seg.name = std::move(part);
    segments.push_back(std::move(seg));
    start = dot + 1;
  }
  return segments;
}

Status SetValue(pb::Message* msg, const pb::FieldDescriptor* field, int index, const std::string& value) {
  const pb::Reflection* refl = msg->GetReflection();
  MessageCollector errors;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (field->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
    pb::Message* target =
        field->is_repeated() ? refl->MutableRepeatedMessage(msg, field, index) : refl->MutableMessage(msg, field);
    // @FILE: the message's text is that file (a realism profile, ...), which replaces it whole.
    if (!value.empty() && value.front() == '@') {
      target->Clear();
      return LoadTextProtoFile(value.substr(1), "file", target);
    }
    std::string body = value;
    if (body.size() >= 2 && body.front() == '{' && body.back() == '}') body = body.substr(1, body.size() - 2);
    if (!parser.ParseFromString(body, target)) return InvalidArgument(errors.message());
    return Status::Ok();
  }
  if (field->is_repeated()) return InvalidArgument("repeated scalar fields cannot be set with --set");
  std::string text = value;
  if (field->type() == pb::FieldDescriptor::TYPE_STRING && (text.empty() || text.front() != '"')) {
    // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
    std::string quoted(1, '"');
    quoted.append(pb::CEscape(text)).push_back('"');
    text = std::move(quoted);
  }
  if (!parser.ParseFieldValueFromString(text, field, msg)) return InvalidArgument(errors.message());
  return Status::Ok();
}

Status ApplyOne(const std::string& path, const std::string& value, config::Config* config) {
  CFSNAV_ASSIGN_OR_RETURN(const auto segments, SplitPath(path));
  pb::Message* msg = config;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const PathSegment& seg = segments[i];
    const pb::Descriptor* type = msg->GetDescriptor();
    const pb::FieldDescriptor* field = type->FindFieldByName(seg.name);
    if (field == nullptr) {
      return InvalidArgument("unknown field \"" + seg.name + "\" in " + type->name());
    }
    const pb::Reflection* refl = msg->GetReflection();
    if (field->is_repeated()) {
      if (seg.index < 0) return InvalidArgument("\"" + seg.name + "\" is repeated: give an index, " + seg.name + "[i]");
      const int size = refl->FieldSize(*msg, field);
      if (seg.index > size) {
        return InvalidArgument("index " + std::to_string(seg.index) + " of \"" + seg.name + "\" past the end (it has " +
                               std::to_string(size) + ")");
      }
      if (seg.index == size) {
        if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
          return InvalidArgument("repeated scalar fields cannot be set with --set");
        }
        refl->AddMessage(msg, field);
      }
    } else if (seg.index >= 0) {
      return InvalidArgument("\"" + seg.name + "\" is not repeated: no index allowed");
    }
    const bool last = i + 1 == segments.size();
    if (last) return SetValue(msg, field, seg.index, value);
    if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      return InvalidArgument("\"" + seg.name + "\" in " + type->name() + " has no fields");
    }
    msg = field->is_repeated() ? refl->MutableRepeatedMessage(msg, field, seg.index) : refl->MutableMessage(msg, field);
  }
  return Status::Ok();
}

}  // namespace

Status ApplyOverride(const std::string& assignment, config::Config* config) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    return InvalidArgument("--set " + assignment + ": expected path.to.field=value");
  }
  return ApplyOne(assignment.substr(0, eq), assignment.substr(eq + 1), config).WithContext("--set " + assignment);
}

Status ApplyOverrides(const std::vector<std::string>& assignments, config::Config* config) {
  for (const auto& a : assignments) CFSNAV_RETURN_IF_ERROR(ApplyOverride(a, config));
  return Status::Ok();
}

}  // namespace cfsnav

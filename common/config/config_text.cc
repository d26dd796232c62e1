#include "common/config/config_text.h"

#include <google/protobuf/text_format.h>

namespace cfsnav {
namespace {

namespace pb = google::protobuf;

void FillDefaults(pb::Message* msg) {
  const pb::Descriptor* type = msg->GetDescriptor();
  const pb::Reflection* r = msg->GetReflection();
  for (int i = 0; i < type->field_count(); ++i) {
    const pb::FieldDescriptor* f = type->field(i);
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*msg, f); ++k) FillDefaults(r->MutableRepeatedMessage(msg, f, k));
      } else {
        FillDefaults(r->MutableMessage(msg, f));
      }
      continue;
    }
    if (f->is_repeated() || r->HasField(*msg, f)) continue;
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_INT32:
        r->SetInt32(msg, f, f->default_value_int32());
        break;
      case pb::FieldDescriptor::CPPTYPE_INT64:
        r->SetInt64(msg, f, f->default_value_int64());
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT32:
        r->SetUInt32(msg, f, f->default_value_uint32());
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT64:
        r->SetUInt64(msg, f, f->default_value_uint64());
        break;
      case pb::FieldDescriptor::CPPTYPE_FLOAT:
        r->SetFloat(msg, f, f->default_value_float());
        break;
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        r->SetDouble(msg, f, f->default_value_double());
        break;
      case pb::FieldDescriptor::CPPTYPE_BOOL:
        r->SetBool(msg, f, f->default_value_bool());
        break;
      case pb::FieldDescriptor::CPPTYPE_ENUM:
        r->SetEnum(msg, f, f->default_value_enum());
        break;
      case pb::FieldDescriptor::CPPTYPE_STRING:
        r->SetString(msg, f, f->default_value_string());
        break;
      case pb::FieldDescriptor::CPPTYPE_MESSAGE:
        break;
    }
  }
}

}  // namespace

config::Config WithExplicitDefaults(const config::Config& config) {
  config::Config out = config;
  FillDefaults(&out);
  out.clear_base();  // a resolved config names no base (config_loader.h): the text stays as before bases existed
  return out;
}

std::string EffectiveConfigText(const config::Config& config) {
  std::string text;
  pb::TextFormat::Printer printer;
  printer.PrintToString(WithExplicitDefaults(config), &text);
  return text;
}

config::Config WithSecretsRedacted(const config::Config& config) {
  config::Config redacted = config;
  if (!config.dashboard().access_token().empty()) redacted.mutable_dashboard()->set_access_token(kRedactedSecret);
  return redacted;
}

}  // namespace cfsnav

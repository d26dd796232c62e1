#include "common/metrics/metrics_record.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

namespace cfsnav::metrics {
namespace {

// A JSON string, nlohmann's escaping; bytes that are not UTF-8 (only a bad line's excerpt in an
// error can hold them) become U+FFFD.
std::string Quoted(std::string_view s) {
  return nlohmann::json(std::string(s)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

constexpr std::string_view kPerActor = "per_actor";

void SetIn(MetricsRecord::Values* values, std::string_view name, double value) {
  for (auto& [n, v] : *values) {
    if (n == name) {
      v = value;
      return;
    }
  }
  values->emplace_back(std::string(name), value);
}

std::optional<double> GetIn(const MetricsRecord::Values& values, std::string_view name) {
  for (const auto& [n, v] : values) {
    if (n == name) return v;
  }
  return std::nullopt;
}

void AppendNumber(double v, std::string* out) {
  if (!std::isfinite(v)) {
    out->append("null");
    return;
  }
  char buf[32];
  // Integral values (counters, update numbers) exactly, up to 2^53; the rest as ostream's default.
  if (v == std::floor(v) && std::fabs(v) < MetricsRecord::kExactIntegers) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", v);
  }
  out->append(buf);
}

void AppendObject(const MetricsRecord::Values& values, std::string* out) {
  out->push_back('{');
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out->push_back(',');
    out->append(Quoted(values[i].first)).push_back(':');
    AppendNumber(values[i].second, out);
  }
  out->push_back('}');
}

// A recursive-descent reader of the one shape ToJson writes (keys without escapes beyond \" and
// \\, numbers, null, and one nested level under "per_actor").
class Reader {
 public:
  explicit Reader(std::string_view text) : text_(text) {}

  Status ReadRecord(MetricsRecord* record) {
    CFSNAV_RETURN_IF_ERROR(Expect('{'));
    if (Peek() == '}') {
      ++pos_;
      return Finish();
    }
    while (true) {
      std::string key;
      CFSNAV_RETURN_IF_ERROR(ReadString(&key));
      CFSNAV_RETURN_IF_ERROR(Expect(':'));
      if (key == kPerActor) {
        CFSNAV_RETURN_IF_ERROR(ReadPerActor(record));
      } else {
        double v = 0;
        CFSNAV_RETURN_IF_ERROR(ReadNumber(&v));
        record->Set(key, v);
      }
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      CFSNAV_RETURN_IF_ERROR(Expect('}'));
      return Finish();
    }
  }

 private:
  Status ReadPerActor(MetricsRecord* record) {
    CFSNAV_RETURN_IF_ERROR(Expect('{'));
    if (Peek() == '}') {
      ++pos_;
      return Status::Ok();
    }
    while (true) {
      std::string id_text;
      const std::size_t at = pos_;
      CFSNAV_RETURN_IF_ERROR(ReadString(&id_text));
      uint32_t id = 0;
      const auto [end, ec] = std::from_chars(id_text.data(), id_text.data() + id_text.size(), id);
      if (ec != std::errc() || end != id_text.data() + id_text.size()) {
        return Error(at, "an actor id (a number as a string)");
      }
      CFSNAV_RETURN_IF_ERROR(Expect(':'));
      CFSNAV_RETURN_IF_ERROR(Expect('{'));
      bool first = true;
      while (Peek() != '}') {
        if (!first) CFSNAV_RETURN_IF_ERROR(Expect(','));
        first = false;
        std::string key;
        CFSNAV_RETURN_IF_ERROR(ReadString(&key));
        CFSNAV_RETURN_IF_ERROR(Expect(':'));
        double v = 0;
        CFSNAV_RETURN_IF_ERROR(ReadNumber(&v));
        record->SetActor(id, key, v);
      }
      ++pos_;
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      return Expect('}');
    }
  }

  Status ReadString(std::string* out) {
    CFSNAV_RETURN_IF_ERROR(Expect('"'));
    while (pos_ < text_.size() && text_[pos_] != '"') {
      char c = text_[pos_];
      // JSON has no raw control characters in a string, and ToJson would write them back as
      // \u escapes, which this reader does not take: refused, so that what reads writes back.
      if (static_cast<unsigned char>(c) < 0x20) return Error(pos_, "a printable character");
      ++pos_;
      if (c == '\\') {
        if (pos_ >= text_.size() || (text_[pos_] != '"' && text_[pos_] != '\\')) return Error(pos_, "\\\" or \\\\");
        c = text_[pos_++];
      }
      out->push_back(c);
    }
    return Expect('"');
  }

  Status ReadNumber(double* v) {
    SkipSpace();
    const std::string_view rest = text_.substr(pos_);
    for (const auto& [token, value] : {std::pair<std::string_view, double>{"null", std::nan("")},
                                       {"nan", std::nan("")},
                                       {"-nan", std::nan("")},
                                       {"inf", std::numeric_limits<double>::infinity()},
                                       {"-inf", -std::numeric_limits<double>::infinity()}}) {
      if (rest.substr(0, token.size()) == token) {
        pos_ += token.size();
        *v = value;
        return Status::Ok();
      }
    }
    const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), *v);
    if (ec != std::errc() || end == rest.data()) return Error(pos_, "a number or null");
    pos_ += static_cast<std::size_t>(end - rest.data());
    return Status::Ok();
  }

  Status Expect(char c) {
    SkipSpace();
    if (pos_ >= text_.size() || text_[pos_] != c) return Error(pos_, std::string("'") + c + "'");
    ++pos_;
    return Status::Ok();
  }

  Status Finish() {
    SkipSpace();
    return pos_ == text_.size() ? Status::Ok() : Error(pos_, "the end of the line");
  }

  char Peek() {
    SkipSpace();
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }

  void SkipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r')) ++pos_;
  }

  Status Error(std::size_t at, const std::string& wanted) const {
    const std::string found = at < text_.size() ? Quoted(text_.substr(at, 12)) : "the end of the line";
    return InvalidArgument("metrics line, offset " + std::to_string(at) + ": expected " + wanted + ", found " + found);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

void MetricsRecord::Set(std::string_view name, double value) { SetIn(&values_, name, value); }

void MetricsRecord::SetActor(uint32_t actor, std::string_view name, double value) {
  SetIn(&per_actor_[actor], name, value);
}

std::optional<double> MetricsRecord::Get(std::string_view name) const { return GetIn(values_, name); }

std::optional<double> MetricsRecord::GetActor(uint32_t actor, std::string_view name) const {
  const auto it = per_actor_.find(actor);
  return it == per_actor_.end() ? std::nullopt : GetIn(it->second, name);
}

std::string MetricsRecord::ToJson() const {
  std::string out;
  out.reserve(64 + 24 * values_.size());
  AppendObject(values_, &out);
  if (!per_actor_.empty()) {
    out.pop_back();  // the closing brace: per_actor goes inside
    out.append(values_.empty() ? "" : ",").append(Quoted(kPerActor)).append(":{");
    bool first = true;
    for (const auto& [id, values] : per_actor_) {
      out.append(first ? "" : ",").append(Quoted(std::to_string(id))).push_back(':');
      AppendObject(values, &out);
      first = false;
    }
    out.append("}}");
  }
  return out;
}

Expected<MetricsRecord> MetricsRecord::Parse(std::string_view line) {
  MetricsRecord record;
  CFSNAV_RETURN_IF_ERROR(Reader(line).ReadRecord(&record));
  return record;
}

Expected<MetricsRecord> ReadLastMetricsRecord(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound(path + ": cannot open metrics log");
  // Only the last two lines can matter: the last one, or the one before it when a crash cut it.
  std::string line, last, before_last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    before_last = std::move(last);
    last = std::move(line);
  }
  for (const std::string* candidate : {&last, &before_last}) {
    if (auto record = MetricsRecord::Parse(*candidate); record.ok()) return record;
  }
  return NotFound(path + ": no complete metrics line yet");
}

}  // namespace cfsnav::metrics

#include "flight/raw_policy_file.h"

#include <charconv>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "common/config/config_loader.h"
#include "common/policy/policy.h"
#include "common/util/crc32.h"
#include "flight/policy_metadata.h"

namespace cfsnav::flight {
namespace {

using Json = nlohmann::json;

constexpr std::string_view kMagic = "CFSNVRAW";
constexpr std::string_view kFormat = "cfsnav-policy-raw";
constexpr int kVersion = 1;
constexpr std::size_t kMaxHeaderBytes = 64u << 20;

void PutU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

uint32_t GetU32(std::string_view bytes, std::size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

// A number of at most `digits` digits in `base` (16 or 10), the whole string; nullopt otherwise.
std::optional<uint64_t> ParseDigits(const std::string& s, int digits, int base) {
  if (s.empty() || s.size() > static_cast<std::size_t>(digits)) return std::nullopt;
  uint64_t v = 0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), v, base);
  if (error != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

bool IsRawPolicyFile(std::string_view bytes) { return bytes.substr(0, kMagic.size()) == kMagic; }

std::string RawPolicyBytes(PolicyRuntime& runtime) {
  const checkpoint::CheckpointPolicy& s = runtime.source();
  Json header;
  header["format"] = kFormat;
  header["version"] = kVersion;
  Json metadata = Json::object();
  for (const auto& [key, value] : ExportMetadata(runtime)) metadata[key] = value;
  header["metadata"] = metadata;
  header["values"] = s.policy.size();
  Json tensors = Json::array();
  int64_t offset = 0;
  for (const nn::Parameter* p : runtime.policy().Parameters()) {
    tensors.push_back({{"name", p->name}, {"rows", p->value.rows()}, {"cols", p->value.cols()}, {"offset", offset}});
    offset += p->value.size();
  }
  header["tensors"] = tensors;

  const std::string text = header.dump();
  std::string out(kMagic);
  PutU32(static_cast<uint32_t>(text.size()), &out);
  out += text;
  out.append((4 - out.size() % 4) % 4, '\0');
  for (float v : s.policy) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof(bits));
    PutU32(bits, &out);
  }
  PutU32(Crc32(std::as_bytes(std::span(out.data(), out.size()))), &out);
  return out;
}

Expected<checkpoint::CheckpointPolicy> ParseRawPolicy(std::string_view bytes, const std::string& name) {
  const auto bad = [&](const std::string& what) { return InvalidArgument(name + ": " + what); };
  if (!IsRawPolicyFile(bytes)) return bad("not a raw policy file (no \"CFSNVRAW\" magic)");
  if (bytes.size() < kMagic.size() + 8) return bad("truncated (" + std::to_string(bytes.size()) + " bytes)");
  const std::size_t header_bytes = GetU32(bytes, kMagic.size());
  const std::size_t header_at = kMagic.size() + 4;
  if (header_bytes > kMaxHeaderBytes || header_at + header_bytes + 4 > bytes.size()) {
    return bad("header length " + std::to_string(header_bytes) + " does not fit the file's " +
               std::to_string(bytes.size()) + " bytes");
  }
  const std::size_t crc_at = bytes.size() - 4;
  const uint32_t crc = Crc32(std::as_bytes(std::span(bytes.data(), crc_at)));
  if (crc != GetU32(bytes, crc_at)) return bad("CRC mismatch (corrupt)");

  Json header;
  try {
    header = Json::parse(bytes.substr(header_at, header_bytes));
  } catch (const Json::exception& e) {
    return bad(std::string("header is not JSON: ") + e.what());
  }
  checkpoint::CheckpointPolicy out;
  out.source = name;
  std::size_t values = 0;
  try {
    if (!header.is_object()) return bad("header is not a JSON object");
    if (header.value("format", "") != kFormat) return bad("header field \"format\" is not \"cfsnav-policy-raw\"");
    if (header.value("version", 0) != kVersion) {
      return bad("header field \"version\" is " + header["version"].dump() + "; this reader knows 1");
    }
    const Json& metadata = header.at("metadata");
    // A metadata value (ExportMetadata's) as a number of at most `digits` digits in `base`.
    const auto number = [&](const char* key, int digits, int base) -> Expected<uint64_t> {
      const std::string text = metadata.value(key, "");
      const std::optional<uint64_t> v = ParseDigits(text, digits, base);
      if (!v) {
        return bad("metadata \"" + std::string(key) + "\" is \"" + text + "\": " + std::to_string(digits) +
                   (base == 16 ? " hex digits" : " decimal digits") + " at most");
      }
      return *v;
    };
    CFSNAV_ASSIGN_OR_RETURN(out.fingerprint, number(kFingerprintKey, 16, 16));
    CFSNAV_ASSIGN_OR_RETURN(const uint64_t source_crc, number(kSourceCrcKey, 8, 16));
    CFSNAV_ASSIGN_OR_RETURN(const uint64_t updates, number(kUpdatesKey, 18, 10));
    out.crc32 = static_cast<uint32_t>(source_crc);
    out.updates = static_cast<int64_t>(updates);
    values = header.at("values").get<std::size_t>();
    if (values > bytes.size() / 4) {
      return bad("header field \"values\" is " + std::to_string(values) + ", more than the file's " +
                 std::to_string(bytes.size()) + " bytes hold");
    }
    std::size_t tiled = 0;
    for (const Json& t : header.at("tensors")) {
      const int64_t rows = t.at("rows").get<int64_t>(), cols = t.at("cols").get<int64_t>();
      const std::size_t offset = t.at("offset").get<std::size_t>();
      // rows and cols at most `values` (below 2^62 / 4 bytes): their product cannot overflow.
      const bool fits = rows >= 1 && cols >= 1 && static_cast<std::size_t>(rows) <= values &&
                        static_cast<std::size_t>(cols) <= values &&
                        static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) <= values - tiled;
      if (!fits || offset != tiled) {
        return bad("tensor \"" + t.value("name", "") + "\" has rows " + std::to_string(rows) + ", cols " +
                   std::to_string(cols) + ", offset " + std::to_string(offset) + ": the tensors must tile the data");
      }
      tiled += static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
    }
    if (tiled != values) {
      return bad("the tensors hold " + std::to_string(tiled) + " values and header field \"values\" says " +
                 std::to_string(values));
    }
    CFSNAV_ASSIGN_OR_RETURN(out.config, ParseConfigText(metadata.value(kConfigKey, ""), name + " (config)"));
  } catch (const Json::exception& e) {
    return bad(std::string("header: ") + e.what());
  }
  const std::size_t data_at = (header_at + header_bytes + 3) / 4 * 4;
  if (data_at > crc_at || (crc_at - data_at) / 4 != values || (crc_at - data_at) % 4 != 0) {
    return bad("header field \"values\" is " + std::to_string(values) + " but the data holds " +
               std::to_string(crc_at > data_at ? (crc_at - data_at) / 4 : 0) + " values");
  }
  out.policy.resize(values);
  for (std::size_t i = 0; i < values; ++i) {
    const uint32_t bits = GetU32(bytes, data_at + 4 * i);
    std::memcpy(&out.policy[i], &bits, sizeof(bits));
    if (!std::isfinite(out.policy[i])) return bad("value " + std::to_string(i) + " is not finite");
  }
  return out;
}

}  // namespace cfsnav::flight

#include "learner/http/access_token.h"

#include <fstream>

#include "common/config/config_text.h"

namespace cfsnav::learner::http {
namespace {

bool CookieSafe(char c) { return c > ' ' && c < 0x7f && c != '"' && c != ',' && c != ';' && c != '\\'; }

Status CheckToken(const std::string& token, const std::string& field) {
  if (token == kRedactedSecret) {
    return InvalidArgument(field + " = \"" + token +
                           "\": a config copied from a run directory or checkpoint, whose token was redacted; give "
                           "the token (dashboard.access_token_file)");
  }
  if (token.size() > kMaxTokenLength) {
    return InvalidArgument(field + ": a token longer than " + std::to_string(kMaxTokenLength) + " characters");
  }
  for (std::size_t i = 0; i < token.size(); ++i) {
    if (!CookieSafe(token[i])) {
      return InvalidArgument(field + ": character " + std::to_string(i) + " of the token (code " +
                             std::to_string(static_cast<unsigned char>(token[i])) +
                             ") is not printable ASCII without space, '\"', ',', ';' or '\\'");
    }
  }
  return Status::Ok();
}

}  // namespace

Expected<std::string> ResolveAccessToken(const config::DashboardConfig& config) {
  if (config.access_token_file().empty()) {
    CFSNAV_RETURN_IF_ERROR(CheckToken(config.access_token(), "dashboard.access_token"));
    return config.access_token();
  }
  const std::string field = "dashboard.access_token_file = \"" + config.access_token_file() + "\"";
  std::ifstream in(config.access_token_file(), std::ios::binary);
  if (!in) return InvalidArgument(field + ": cannot be read");
  std::string token;
  // One more than the longest token and its line end: anything longer is refused, not read whole.
  token.resize(kMaxTokenLength + 3);
  in.read(token.data(), static_cast<std::streamsize>(token.size()));
  token.resize(static_cast<std::size_t>(in.gcount()));
  if (!token.empty() && token.back() == '\n') token.pop_back();
  if (!token.empty() && token.back() == '\r') token.pop_back();
  if (token.empty()) return InvalidArgument(field + ": holds no token");
  CFSNAV_RETURN_IF_ERROR(CheckToken(token, field));
  return token;
}

std::string PresentedToken(std::string_view authorization, std::string_view cookie) {
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.starts_with(kBearer)) return std::string(authorization.substr(kBearer.size()));
  // Cookie: a=1; cfsnav_token=...; b=2
  const std::string name = std::string(kTokenCookie) + "=";
  while (!cookie.empty()) {
    const std::size_t end = cookie.find(';');
    std::string_view pair = cookie.substr(0, end);
    while (pair.starts_with(' ')) pair.remove_prefix(1);
    if (pair.starts_with(name)) return std::string(pair.substr(name.size()));
    if (end == std::string_view::npos) break;
    cookie.remove_prefix(end + 1);
  }
  return "";
}

bool TokenMatches(std::string_view presented, std::string_view token) {
  if (presented.size() != token.size()) return false;
  unsigned char difference = 0;
  for (std::size_t i = 0; i < token.size(); ++i) {
    difference |= static_cast<unsigned char>(presented[i] ^ token[i]);
  }
  return difference == 0;
}

std::string SignInCookie(std::string_view token) {
  return std::string(kTokenCookie) + "=" + std::string(token) + "; Path=/; HttpOnly; SameSite=Strict";
}

}  // namespace cfsnav::learner::http

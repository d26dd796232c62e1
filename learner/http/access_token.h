// The dashboard's access token: where it comes from and how a request shows it. A request
// presents the token as "Authorization: Bearer <token>" (scripts, Prometheus) or as the
// kTokenCookie cookie that the page's sign-in (POST /login) sets, HttpOnly and SameSite=Strict;
// never in a URL, where logs, history and Referer headers keep it. The comparison takes a time
// that depends on the lengths only. Pure functions (ResolveAccessToken reads a file);
// thread-safe.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::learner::http {

inline constexpr const char* kTokenCookie = "cfsnav_token";
inline constexpr std::size_t kMaxTokenLength = 1024;

// The token `config` asks for: dashboard.access_token, or the one line of
// dashboard.access_token_file (a trailing newline dropped); "" when neither is set. Refused,
// naming the field: an unreadable or empty file, a token over kMaxTokenLength, one with a
// character other than printable ASCII (space, '"', ',', ';' and '\' excluded: it must be able
// to travel in a cookie), and config_text's kRedactedSecret (a config copied from a run
// directory).
Expected<std::string> ResolveAccessToken(const config::DashboardConfig& config);

// The token a request presents: the bearer token of its Authorization header, else the value of
// its kTokenCookie cookie; "" when it presents none.
std::string PresentedToken(std::string_view authorization, std::string_view cookie);

// Whether `presented` is `token`, comparing every byte whatever the first difference.
bool TokenMatches(std::string_view presented, std::string_view token);

// The Set-Cookie value that signs a browser in with `token`.
std::string SignInCookie(std::string_view token);

}  // namespace cfsnav::learner::http

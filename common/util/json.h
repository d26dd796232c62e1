// JSON string literals for the hand-written JSON the processes emit (the learner's status and
// metrics, evaluation results): any label, path or host name comes out as valid JSON. Pure
// functions; thread-safe.
#pragma once

#include <string>
#include <string_view>

namespace cfsnav {

// `s` quoted, with '"' and '\' escaped and control characters as \u00XX.
std::string JsonQuote(std::string_view s);

// `v` as the shortest decimal that reads back as exactly `v` (so a reader recomputes sums and
// means bit for bit); a non-finite value as null.
std::string JsonNumber(double v);

}  // namespace cfsnav

// Numbers as text outside JSON documents (those are nlohmann's): CSV cells and the values an
// error message names. Pure functions; thread-safe.
#pragma once

#include <string>

namespace cfsnav {

// `v` as the shortest decimal that reads back as exactly `v` (so a reader recomputes sums and
// means bit for bit); a non-finite value as null, as the JSON documents and metrics lines write it.
std::string ShortestDecimal(double v);

}  // namespace cfsnav

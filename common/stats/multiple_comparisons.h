// p-values adjusted for a family of comparisons (a study's scenarios): with 25 scenarios and no
// adjustment, chance alone calls 25 x 0.05 = 1.25 of them different in expectation where nothing
// differs. Pure functions; thread-safe.
//   kNone   each p-value alone
//   kHolm   family-wise: the chance of any false verdict stays at alpha (Holm's step-down)
//   kBenjaminiHochberg  false discovery rate: the expected share of false verdicts among the
//           verdicts stays at alpha (valid for independent or positively dependent tests)
#pragma once

#include <string_view>
#include <vector>

namespace cfsnav::stats {

enum class Adjustment { kNone, kHolm, kBenjaminiHochberg };
std::string_view NameOf(Adjustment adjustment);

// The adjusted p-values, in the order given; NaN entries are not in the family and stay NaN.
std::vector<double> AdjustPValues(const std::vector<double>& p, Adjustment adjustment);

}  // namespace cfsnav::stats

// The distributions a study's statistics stand on: the standard normal, Student's t and the
// binomial (the Clopper-Pearson interval), through the regularized incomplete beta function.
// Accurate to about 1e-10 in the ranges a study uses (dof >= 1, n up to a few thousand).
// Pure functions; thread-safe.
#pragma once

namespace cfsnav::stats {

// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and x in [0, 1] (a
// continued fraction: Numerical Recipes' formulation, written here from the definition).
double RegularizedBeta(double x, double a, double b);

// The standard normal's CDF and its quantile (p in (0, 1); the quantile of 0 or 1 is -inf/+inf).
double NormalCdf(double x);
double NormalQuantile(double p);

// Student's t with `dof` degrees of freedom (> 0, not necessarily whole: Welch's): its CDF and
// quantile (p in (0, 1)).
double StudentTCdf(double t, double dof);
double StudentTQuantile(double p, double dof);

struct Interval {
  double low = 0, high = 0;
};

// The exact (Clopper-Pearson) interval of a binomial proportion: `successes` of `trials`, at
// `level` (0.95 by default); [0, 1] for no trials. It covers the true proportion with at least
// `level` probability for every proportion, which matters with the few trials of seed counts.
Interval ClopperPearsonInterval(int successes, int trials, double level = 0.95);

// The Wilson score interval of a success rate (95 % by default); [0, 1] for no trials.
Interval WilsonInterval(double successes, double trials, double z = 1.959963984540054);

}  // namespace cfsnav::stats

// clumpkit compare SIM LAB [--alpha 0.05] [--bins 6] [--column NAME] [--json]
// Two samples (simulated and measured seeds per oscillation, or any two) by Fisher's F test,
// Pearson's chi-squared test of normality and Student's (or Welch's) t test, as the paper does.
#include "cli.hpp"
#include "clumpkit/study/sample_input.hpp"

#include <fmt/format.h>

#include <memory>

namespace clumpkit::cli {
namespace {

struct CompareArgs {
  std::string a, b, column;
  double alpha = 0.05;
  int bins = 6;
  bool json = false;
};

void compare(const CompareArgs& args) {
  const auto c = study::compare_samples(study::read_sample(args.a, args.column), study::read_sample(args.b, args.column), args.alpha, args.bins);
  fmt::print("{}", args.json ? study::comparison_json(c) : study::comparison_text(c));
}

}  // namespace

void add_compare_command(CLI::App& app, Status&) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand("compare", "compare two samples: F test of variances, chi-squared normality, t test of means");
  cmd->add_option("SIM", a->a, "first sample: a CSV/text file of values, or a summary MEAN:VAR:N (variance with n - 1)")->required();
  cmd->add_option("LAB", a->b, "second sample, the same forms")->required();
  cmd->add_option("--alpha", a->alpha, "significance level of every test")->default_val(0.05);
  cmd->add_option("--bins", a->bins, "equal sections of the normality test's histogram (dof = bins - 3)")->default_val(6);
  cmd->add_option("--column", a->column, "the files' column: a header name or a number (default: the only one, or 'count')");
  cmd->add_flag("--json", a->json, "print the statistics as JSON (mean, var, n, F, F_crit, p_F, chi2, chi2_crit, t, t_crit, p_t, dof_t, ...)");
  cmd->callback([a] { compare(*a); });
}

}  // namespace clumpkit::cli

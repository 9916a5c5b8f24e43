// Cohen's kappa against scikit-learn's cohen_kappa_score, Fleiss' kappa against the formula of
// Fleiss (1971) written in numpy, on random ratings.
#include "graspscope/sessions/rater_agreement.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

TEST(RaterAgreement, CohenKappaIsScikitLearns) {
  std::mt19937 random(3);
  std::ostringstream program;
  program << "from sklearn.metrics import cohen_kappa_score\n";
  std::vector<double> ours;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<int> a(60), b(60);
    for (int i = 0; i < 60; ++i) {
      a[i] = static_cast<int>(random() % 4);
      b[i] = random() % 3 == 0 ? static_cast<int>(random() % 4) : a[i];
    }
    ours.push_back(*cohen_kappa(a, b, 4));
    program << "print('%.12f' % cohen_kappa_score([";
    for (int v : a) program << v << ",";
    program << "], [";
    for (int v : b) program << v << ",";
    program << "]))\n";
  }
  const auto reference = testing::run_python(program.str());
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  std::istringstream lines(reference.out);
  for (const double k : ours) {
    double expected = 0;
    lines >> expected;
    EXPECT_NEAR(k, expected, 1e-10);
  }
  const std::vector<int> same = {2, 2, 2};
  EXPECT_FALSE(cohen_kappa(same, same, 3));  // chance agreement 1: undefined
  EXPECT_FALSE(cohen_kappa({}, {}, 3));
}

TEST(RaterAgreement, FleissKappaIsTheFormulasInNumpy) {
  std::mt19937 random(8);
  std::vector<std::vector<int>> counts;
  std::ostringstream rows;
  for (int item = 0; item < 40; ++item) {
    std::vector<int> row(3, 0);
    const int truth = static_cast<int>(random() % 3);
    for (int rater = 0; rater < 5; ++rater) ++row[random() % 4 == 0 ? random() % 3 : truth];
    counts.push_back(row);
    rows << "[" << row[0] << "," << row[1] << "," << row[2] << "],";
  }
  const auto reference = testing::run_python(
      "import numpy as np\n"
      "m = np.array([" +
      rows.str() +
      "], float)\n"
      "n = m.sum(1)[0]; N = len(m)\n"
      "P = ((m * m).sum(1) - n) / (n * (n - 1))\n"
      "p = m.sum(0) / (N * n)\n"
      "Pe = (p * p).sum()\n"
      "print('%.12f' % ((P.mean() - Pe) / (1 - Pe)))\n");
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  EXPECT_NEAR(*fleiss_kappa(counts), std::stod(reference.out), 1e-10);
  EXPECT_NEAR(*fleiss_kappa({{3, 0}, {0, 3}, {3, 0}}), 1.0, 1e-12);  // full agreement
  EXPECT_FALSE(fleiss_kappa({{3, 0}, {3, 0}}));                      // one category only: undefined
}

}  // namespace
}  // namespace graspscope::sessions

// The wrench hull's ball radius against Qhull's full 6-D hull (the reference dex-net and scipy
// use), on random point sets and on grasp-like sets with their degeneracies, and analytic cases.
#include "graspscope/sessions/wrench_hull.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace graspscope::sessions {
namespace {

// Qhull's answer: min over facets of -offset when every offset is negative, else 0; 0 when
// Qhull finds the input flat.
double qhull_radius(const std::vector<Wrench>& wrenches) {
  std::vector<coordT> coords;
  for (const Wrench& w : wrenches) coords.insert(coords.end(), w.data(), w.data() + 6);
  qhT storage;
  qhT* qh = &storage;
  FILE* quiet = std::fopen("/dev/null", "w");
  qh_zero(qh, quiet);
  char options[] = "qhull";
  const int status = qh_new_qhull(qh, 6, static_cast<int>(wrenches.size()), coords.data(), False,
                                  options, nullptr, quiet);
  double radius = 0.0;
  if (status == 0) {
    radius = INFINITY;
    facetT* facet;
    FORALLfacets {
      if (facet->offset >= 0) {
        radius = 0.0;
        break;
      }
      radius = std::min(radius, -facet->offset);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(quiet);
  return radius;
}

TEST(WrenchHull, CrossPolytopeRadiusIsOneOverSqrtSix) {
  // The hull of +-e_i has facets x . (+-1, ..., +-1) = 1 at distance 1 / sqrt(6).
  std::vector<Wrench> w;
  for (int i = 0; i < 6; ++i)
    for (double s : {1.0, -1.0}) w.push_back(s * Wrench::Unit(i));
  const WrenchHullResult r = origin_ball_in_hull(w);
  EXPECT_TRUE(r.contains_origin);
  EXPECT_NEAR(r.radius, 1.0 / std::sqrt(6.0), 1e-12);
}

TEST(WrenchHull, HypercubeRadiusIsHalfItsSide) {
  std::vector<Wrench> w;
  for (int m = 0; m < 64; ++m) {
    Wrench v;
    for (int i = 0; i < 6; ++i) v[i] = (m >> i & 1) ? 0.5 : -0.5;
    w.push_back(v + Wrench::Constant(0.1));  // shifted: the nearest facets are at 0.4
  }
  EXPECT_NEAR(origin_ball_in_hull(w).radius, 0.4, 1e-12);
}

TEST(WrenchHull, OriginOutsideOnBoundaryOrFlatIsZero) {
  std::vector<Wrench> w;
  for (int i = 0; i < 6; ++i) w.push_back(Wrench::Unit(i));
  w.push_back(Wrench::Constant(0.5));
  EXPECT_EQ(origin_ball_in_hull(w).radius, 0.0);  // all in the positive orthant: outside
  w.push_back(Wrench::Zero());
  EXPECT_EQ(origin_ball_in_hull(w).radius, 0.0);  // the origin is a vertex: on the boundary
  std::vector<Wrench> flat;
  for (int i = 0; i < 5; ++i)
    for (double s : {1.0, -1.0}) flat.push_back(s * Wrench::Unit(i));
  const WrenchHullResult r = origin_ball_in_hull(flat);
  EXPECT_EQ(r.radius, 0.0);
  EXPECT_FALSE(r.full_dimensional);
}

TEST(WrenchHull, MatchesQhullOnRandomPointSets) {
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  int inside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 7 + trial % 40;
    std::vector<Wrench> w(n);
    const Wrench shift = Wrench::NullaryExpr([&] { return 0.4 * normal(random); });
    for (Wrench& v : w) v = Wrench::NullaryExpr([&] { return normal(random); }) + shift;
    const double expected = qhull_radius(w);
    inside += expected > 0;
    EXPECT_NEAR(origin_ball_in_hull(w).radius, expected, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(inside, 100);  // both outcomes are exercised
  EXPECT_LT(inside, 400);
}

// Two contacts' friction cones and torsion pairs: each contact's force wrenches lie in a 3-D
// subspace, the kind of degenerate input a grasp gives.
std::vector<Wrench> grasp_like(std::mt19937_64& random, int facets) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Wrench> w;
  for (int c = 0; c < 2; ++c) {
    const Eigen::Vector3d p = Eigen::Vector3d::NullaryExpr([&] { return normal(random); });
    Eigen::Vector3d n = Eigen::Vector3d::NullaryExpr([&] { return 0.3 * normal(random); });
    n += Eigen::Vector3d(c == 0 ? 1.0 : -1.0, 0.0, 0.0);
    n.normalize();
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int j = 0; j < facets; ++j) {
      const double a = 2 * M_PI * j / facets;
      const Eigen::Vector3d f = n + 0.5 * (std::cos(a) * t1 + std::sin(a) * t2);
      Wrench v;
      v << f, p.cross(f);
      w.push_back(v);
    }
    for (double s : {0.05, -0.05}) {
      Wrench v;
      v << Eigen::Vector3d::Zero(), s * n;
      w.push_back(v);
    }
  }
  return w;
}

TEST(WrenchHull, MatchesQhullOnGraspLikeSets) {
  std::mt19937_64 random(11);
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<Wrench> w = grasp_like(random, 3 + trial % 10);
    EXPECT_NEAR(origin_ball_in_hull(w).radius, qhull_radius(w), 1e-9) << "trial " << trial;
  }
}

}  // namespace
}  // namespace graspscope::sessions

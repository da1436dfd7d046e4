#include "libtopo/spm_fit.h"

#include <cmath>
#include <random>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

namespace topo {
namespace {

std::vector<Eigen::Vector2d> Model() {
  return {{-30, 4}, {-12, -6}, {0, 5}, {11, -3}, {25, 7}, {33, -5}};
}

std::vector<std::optional<Eigen::Vector2d>> Observe(const Spm& pose,
                                                    const std::vector<Eigen::Vector2d>& model,
                                                    std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<std::optional<Eigen::Vector2d>> observed;
  for (const auto& m : model) {
    observed.emplace_back(pose * m + (sigma > 0 ? Eigen::Vector2d(noise(rng), noise(rng))
                                                : Eigen::Vector2d::Zero()));
  }
  return observed;
}

TEST(SpmFit, RecoversAKnownPoseWithoutNoise) {
  std::mt19937_64 rng(1);
  const Spm truth = Spm::FromRotationScaleTranslation(1.1, 0.8, {320, 240});
  const auto fit = FitSpm(Model(), Observe(truth, Model(), rng, 0.0));
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->pose.a(), truth.a(), 1e-6);
  EXPECT_NEAR(fit->pose.b(), truth.b(), 1e-6);
  EXPECT_NEAR(fit->pose.e(), truth.e(), 1e-6);
  EXPECT_NEAR(fit->pose.f(), truth.f(), 1e-6);
  EXPECT_LT(fit->rms, 1e-6);
  EXPECT_EQ(fit->num_points, 6);
}

// The pose error measured where it matters: how far the fitted pose puts the model points.
double PointError(const Spm& a, const Spm& b) {
  double worst = 0.0;
  for (const auto& m : Model()) worst = std::max(worst, (a * m - b * m).norm());
  return worst;
}

TEST(SpmFit, OneGrossOutlierAmongSixStaysWithinTheNoise) {
  int within = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    std::mt19937_64 rng(seed);
    const Spm truth = Spm::FromRotationScaleTranslation(0.2 * seed, 1.0, {300, 200});
    auto observed = Observe(truth, Model(), rng, 1.0);
    *observed[seed % 6] += Eigen::Vector2d(40.0, -35.0);  // a swapped or mislabelled point
    const auto fit = FitSpm(Model(), observed);
    ASSERT_TRUE(fit);
    // Six points of 1-pixel noise place the model to about a pixel; 2.5 allows for the spread.
    if (PointError(fit->pose, truth) < 2.5) ++within;
  }
  EXPECT_GE(within, 49) << "of 50 seeds";
}

// The loss FitSpm minimises: sum_k c² log(1 + |M m_k - o_k|² / c²).
double CauchyCost(const Spm& pose, const std::vector<std::optional<Eigen::Vector2d>>& observed, double c) {
  double cost = 0.0;
  for (size_t k = 0; k < Model().size(); ++k) {
    if (observed[k]) cost += c * c * std::log1p((pose * Model()[k] - *observed[k]).squaredNorm() / (c * c));
  }
  return cost;
}

// The same loss solved by Ceres (a trust region over automatic derivatives, from the same
// closed-form start), as FitSpm did before its own reweighted steps.
struct CeresResidual {
  Eigen::Vector2d m, o;
  template <typename T>
  bool operator()(const T* const p, T* r) const {
    r[0] = p[0] * m.x() - p[1] * m.y() + p[2] - o.x();
    r[1] = p[1] * m.x() + p[0] * m.y() + p[3] - o.y();
    return true;
  }
};
Spm CeresFit(const std::vector<std::optional<Eigen::Vector2d>>& observed, double loss_scale) {
  const Spm start = *FitSimilarityClosedForm(Model(), observed);
  double p[4] = {start.a(), start.b(), start.e(), start.f()};
  ceres::Problem problem;
  for (size_t k = 0; k < Model().size(); ++k) {
    if (!observed[k]) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CeresResidual, 2, 4>(new CeresResidual{Model()[k], *observed[k]}),
                             new ceres::CauchyLoss(loss_scale), p);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 50;  // as FitSpm asked of it
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return Spm(p[0], p[1], p[2], p[3]);
}

// Over 400 noisy frames, a quarter with one gross outlier and a half with two, the reweighted
// steps reach the loss's minimum: the same pose as 100 000 steps would reach (each model point
// within a millionth of the loss scale), at no higher a loss than where Ceres's trust region (50
// iterations, as FitSpm had it) stops, near it: Ceres stops on the loss's relative change, 1e-6,
// and its points were 0.0002-0.074 px off (a loss scale is 2 px), its loss higher, in each frame.
TEST(SpmFit, ReachesTheMinimumCeresStopsNear) {
  const SpmFitOptions options;
  SpmFitOptions unlimited = options;
  unlimited.max_iterations = 100000;
  int converged = 0, no_higher = 0, near = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    std::mt19937_64 rng(seed + 5000);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Spm truth = Spm::FromRotationScaleTranslation(3.0 * u(rng), 1.0 + 0.3 * u(rng), {300 * u(rng), 200 * u(rng)});
    auto observed = Observe(truth, Model(), rng, 1.0);
    for (std::uint64_t o = 0; o < seed % 4 && o < 2; ++o) *observed[(seed + 3 * o) % 6] += Eigen::Vector2d(60 * u(rng), 60 * u(rng));
    const auto fit = FitSpm(Model(), observed, options);
    const auto limit = FitSpm(Model(), observed, unlimited);
    ASSERT_TRUE(fit && limit);
    const Spm ceres = CeresFit(observed, options.loss_scale);
    converged += PointError(fit->pose, limit->pose) < 1e-6 * options.loss_scale;
    no_higher += CauchyCost(fit->pose, observed, options.loss_scale) <=
                 CauchyCost(ceres, observed, options.loss_scale) * (1.0 + 1e-12);
    near += PointError(fit->pose, ceres) < 5e-2 * options.loss_scale;
  }
  EXPECT_EQ(converged, 400);
  EXPECT_EQ(no_higher, 400);
  EXPECT_EQ(near, 400);
}

TEST(SpmFit, LeastSquaresAloneIsWreckedByTheOutlier) {
  // What the robust loss is for: the closed form is pulled far off by the same outlier.
  std::mt19937_64 rng(3);
  const Spm truth = Spm::FromRotationScaleTranslation(0.4, 1.0, {300, 200});
  auto observed = Observe(truth, Model(), rng, 1.0);
  *observed[0] += Eigen::Vector2d(40.0, -35.0);
  EXPECT_GT(PointError(*FitSimilarityClosedForm(Model(), observed), truth), 5.0);
}

TEST(SpmFit, TwoPointsAreEnoughAndOneIsNot) {
  std::mt19937_64 rng(4);
  const Spm truth = Spm::FromRotationScaleTranslation(-0.7, 1.2, {10, 20});
  auto observed = Observe(truth, Model(), rng, 0.0);
  for (size_t k = 2; k < observed.size(); ++k) observed[k].reset();
  const auto fit = FitSpm(Model(), observed);
  ASSERT_TRUE(fit);
  EXPECT_LT(PointError(fit->pose, truth), 1e-6);
  observed[1].reset();
  EXPECT_FALSE(FitSpm(Model(), observed));
}

TEST(SpmFit, PoseTrackMarksFramesWithTooFewPointsMissing) {
  std::mt19937_64 rng(5);
  SegmentPoints2d segment{"arm", {}};
  for (int t = 0; t < 20; ++t) {
    const Spm pose = Spm::FromRotationScaleTranslation(0.05 * t, 1.0, {100.0 + t, 50});
    segment.frames.push_back(Observe(pose, Model(), rng, 0.5));
  }
  for (size_t k = 1; k < 6; ++k) segment.frames[7][k].reset();  // one point left
  const PoseTrack track = FitPoseTrack(segment);
  ASSERT_EQ(track.poses.size(), 20u);
  EXPECT_FALSE(track.poses[7].has_value());
  for (int t = 0; t < 20; ++t) EXPECT_EQ(track.poses[t].has_value(), t != 7);
  // The model is centred on its points, so frame 0's origin is the observed centroid.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : segment.frames[0]) centroid += *p / 6.0;
  EXPECT_LT((track.poses[0]->Translation() - centroid).norm(), 1e-6);
  // The noise figures follow the 0.5 px point noise: sigma / sqrt(n) for the centroid. Residuals
  // against a model taken from one noisy frame run about sqrt(2) high.
  EXPECT_GT(track.shift_sigma, 0.5 / std::sqrt(6.0) * 0.7);
  EXPECT_LT(track.shift_sigma, 0.5 / std::sqrt(6.0) * 2.0);
}

}  // namespace
}  // namespace topo

// Pareto analysis library: embeddings, clustering, continuous front, policy blending. Truth comes
// from hand computation, finite differences, known cluster structure and scikit-learn
// (test/unit/sklearn_analysis.py through /usr/bin/python3) as a second method.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "pgmorl/analysis/clustering.h"
#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/analysis/embedding.h"
#include "pgmorl/analysis/families.h"
#include "pgmorl/network.h"
#include "pgmorl/test_support/run_command.h"

namespace fs = std::filesystem;
using namespace pgmorl::analysis;

namespace {

// n points in `clusters` Gaussian blobs (std 1) whose centres are `sep` apart on the axes.
Matrix blobs(int per, int clusters, int dim, double sep, uint64_t seed, std::vector<int>* truth) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> nd(0, 1);
  Matrix x(per * clusters, dim);
  for (int c = 0; c < clusters; ++c)
    for (int i = 0; i < per; ++i) {
      for (int d = 0; d < dim; ++d) x(c * per + i, d) = nd(g) + (d == c ? sep : 0.0);
      if (truth) truth->push_back(c);
    }
  return x;
}

fs::path tmp(const std::string& name) {
  return fs::temp_directory_path() / ("pgmorl_analysis_" + std::to_string(::getpid()) + "_" + name);
}

void writeCsv(const fs::path& p, const Matrix& x) {
  std::ofstream f(p);
  f.precision(17);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) f << x(i, j) << (j + 1 < x.cols() ? ',' : '\n');
}

Matrix readCsv(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(f, line);) {
    std::vector<double> r;
    size_t s = 0;
    while (s <= line.size()) {
      const size_t e = line.find(',', s);
      r.push_back(std::stod(line.substr(s, e == std::string::npos ? std::string::npos : e - s)));
      if (e == std::string::npos) break;
      s = e + 1;
    }
    rows.push_back(r);
  }
  Matrix x(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) x(i, j) = rows[i][j];
  return x;
}

// scikit-learn on `in`; returns its output matrix.
Matrix sklearn(const std::string& mode, const Matrix& in, const std::string& arg = "") {
  const fs::path a = tmp(mode + "_in.csv"), b = tmp(mode + "_out.csv");
  writeCsv(a, in);
  const auto r = pgmorl::test_support::runCommand("/usr/bin/python3 test/unit/sklearn_analysis.py " + mode + " " +
                                                  a.string() + " " + b.string() + " " + arg);
  EXPECT_EQ(r.status, 0) << r.output;
  Matrix out = readCsv(b);
  fs::remove(a);
  fs::remove(b);
  return out;
}

// max |a - s b| over columns, each column's sign s chosen to match
double maxDiffUpToSign(const Matrix& a, const Matrix& b) {
  double worst = 0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    const double s = a.col(c).dot(b.col(c)) >= 0 ? 1.0 : -1.0;
    worst = std::max(worst, (a.col(c) - s * b.col(c)).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(Tsne, GradientMatchesFiniteDifferences) {
  std::vector<int> truth;
  const Matrix x = blobs(8, 3, 5, 4.0, 1, &truth);
  const Matrix p = tsneJointProbabilities(squaredDistances(x), 5.0);
  std::mt19937_64 g(2);
  std::normal_distribution<double> nd(0, 1);
  Matrix y(x.rows(), 2);
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) = nd(g);
  Matrix grad;
  tsneKl(p, y, &grad);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < y.rows(); ++i)
    for (int c = 0; c < 2; ++c) {
      Matrix yp = y, ym = y;
      yp(i, c) += h;
      ym(i, c) -= h;
      const double fd = (tsneKl(p, yp, nullptr) - tsneKl(p, ym, nullptr)) / (2 * h);
      EXPECT_NEAR(grad(i, c), fd, 1e-6 * (1 + std::fabs(fd))) << i << "," << c;
    }
}

TEST(Tsne, JointProbabilitiesByHandAndAgainstSklearn) {
  // equidistant points (a regular simplex): every conditional row is uniform, P = 1 / (n (n - 1))
  const int n = 7;
  const Matrix eq = Matrix::Identity(n, n) * std::sqrt(0.5);
  const Matrix pe = tsneJointProbabilities(squaredDistances(eq), 3.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) EXPECT_NEAR(pe(i, j), i == j ? 0.0 : 1.0 / (n * (n - 1)), 1e-12);
  // random data: each conditional row reaches the perplexity, and sklearn agrees
  std::vector<int> truth;
  const Matrix x = blobs(15, 3, 4, 3.0, 3, &truth);
  const Matrix d = squaredDistances(x);
  const Matrix p = tsneJointProbabilities(d, 10.0);
  EXPECT_NEAR(p.sum(), 1.0, 1e-9);
  const Matrix s = sklearn("joint", d, "10");
  ASSERT_EQ(s.rows(), p.rows());
  EXPECT_LT((p - s).cwiseAbs().maxCoeff(), 1e-4 * p.maxCoeff());
  EXPECT_THROW(tsneJointProbabilities(d, 44.0), std::invalid_argument);  // 45 points: needs n - 1 > 44
}

TEST(Tsne, RecoversWellSeparatedClustersDeterministically) {
  std::vector<int> truth;
  const Matrix x = blobs(40, 4, 30, 12.0, 4, &truth);
  TsneOptions o;
  o.perplexity = 30;
  o.iterations = 1000;
  const TsneResult a = tsne(x, o);
  const TsneResult b = tsne(x, o);
  EXPECT_EQ(a.embedding, b.embedding);
  const ChooseKResult ck = chooseK(a.embedding, 8, 10, 0);
  EXPECT_EQ(ck.k, 4);
  EXPECT_DOUBLE_EQ(adjustedRandIndex(truth, ck.best.labels), 1.0);
  EXPECT_GT(a.kl, 0.0);
  o.pca_init = false;
  o.seed = 9;
  EXPECT_DOUBLE_EQ(adjustedRandIndex(truth, kmeans(tsne(x, o).embedding, 4, 10, 0).labels), 1.0);
}

TEST(Embeddings, PcaIsomapLleAgreeWithSklearn) {
  // points on a curved 2-D sheet in 3-D with a little noise in 5 more dimensions
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 70;
  Matrix x(n, 8);
  for (int i = 0; i < n; ++i) {
    const double t = 3.0 * u(g), h = 2.0 * u(g);
    x(i, 0) = std::cos(t);
    x(i, 1) = std::sin(t);
    x(i, 2) = h;
    for (int d = 3; d < 8; ++d) x(i, d) = 0.01 * (u(g) - 0.5);
  }
  EXPECT_LT(maxDiffUpToSign(pca2(x), sklearn("pca", x)), 1e-8);
  EXPECT_LT(maxDiffUpToSign(isomap2(x, 8), sklearn("isomap", x, "8")), 1e-7);
  EXPECT_LT(maxDiffUpToSign(lle2(x, 8), sklearn("lle", x, "8")), 1e-5);
  EXPECT_THROW(isomap2(x, n), std::invalid_argument);
  EXPECT_THROW(embed2("umap", x, TsneOptions(), 5), std::invalid_argument);
}

TEST(Embeddings, IsomapRefusesADisconnectedGraph) {
  std::vector<int> truth;
  const Matrix x = blobs(10, 2, 3, 100.0, 6, &truth);
  try {
    isomap2(x, 3);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("disconnected"), std::string::npos);
  }
}

TEST(Clustering, KMeansMatchesSklearnOnSeparatedData) {
  std::vector<int> truth;
  const Matrix x = blobs(30, 3, 2, 10.0, 7, &truth);
  const KMeansResult r = kmeans(x, 3, 10, 1);
  EXPECT_DOUBLE_EQ(adjustedRandIndex(truth, r.labels), 1.0);
  const Matrix s = sklearn("kmeans", x, "3");
  std::vector<int> sl;
  for (Eigen::Index i = 0; i < s.cols(); ++i) sl.push_back(static_cast<int>(s(0, i)));
  EXPECT_DOUBLE_EQ(adjustedRandIndex(sl, r.labels), 1.0);
  EXPECT_NEAR(r.inertia, s(1, 0), 1e-9 * s(1, 0));
  EXPECT_EQ(kmeans(x, 3, 10, 1).labels, r.labels);  // deterministic for a seed
  try {
    kmeans(x, 91, 1, 0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the 90 samples"), std::string::npos) << e.what();
  }
}

TEST(Clustering, AriAndSilhouetteByHandAndAgainstSklearn) {
  EXPECT_NEAR(adjustedRandIndex({0, 0, 1, 1}, {0, 0, 1, 2}), 4.0 / 7.0, 1e-15);
  EXPECT_DOUBLE_EQ(adjustedRandIndex({0, 0, 1, 1, 2}, {5, 5, 3, 3, 9}), 1.0);
  Matrix pts(4, 2);
  pts << 0, 0, 1, 0, 10, 0, 11, 0;
  EXPECT_NEAR(silhouette(pts, {0, 0, 1, 1}), 0.5 * (9.5 / 10.5 + 8.5 / 9.5), 1e-15);
  std::mt19937_64 g(8);
  std::uniform_int_distribution<int> lab(0, 3);
  Matrix pairs(10, 50);
  for (Eigen::Index i = 0; i < pairs.size(); ++i) pairs(i) = lab(g);
  const Matrix s = sklearn("ari", pairs);
  for (int k = 0; k < 5; ++k) {
    std::vector<int> a, b;
    for (int j = 0; j < 50; ++j) {
      a.push_back(static_cast<int>(pairs(2 * k, j)));
      b.push_back(static_cast<int>(pairs(2 * k + 1, j)));
    }
    EXPECT_NEAR(adjustedRandIndex(a, b), s(k, 0), 1e-12);
  }
  std::vector<int> truth;
  const Matrix x = blobs(12, 3, 2, 2.0, 9, &truth);
  Matrix xl(x.rows(), 3);
  xl << x, Eigen::VectorXd::Map(std::vector<double>(truth.begin(), truth.end()).data(), x.rows());
  EXPECT_NEAR(silhouette(x, truth), sklearn("silhouette", xl)(0, 0), 1e-12);
}

TEST(ContinuousFront, TwoObjectiveSegmentsByHand) {
  // five points on the line f1 + f2 = 4 in f1 order; families 0 0 1 1 0 (the last one out of order)
  const std::vector<std::vector<double>> f = {{0, 4}, {1, 3}, {2, 2}, {3, 1}, {4, 0}};
  const ContinuousFront front(f, {0, 0, 1, 1, 0});
  ASSERT_EQ(front.intraElements().size(), 3u);  // 0-1, 1-4 (family 0), 2-3 (family 1)
  EXPECT_EQ(front.intraElements()[0].vertices, (std::vector<int>{0, 1}));
  EXPECT_EQ(front.intraElements()[1].vertices, (std::vector<int>{1, 4}));
  EXPECT_EQ(front.intraElements()[2].vertices, (std::vector<int>{2, 3}));
  ASSERT_EQ(front.interElements().size(), 2u);  // 1-2 and 3-4
  EXPECT_EQ(front.interElements()[0].vertices, (std::vector<int>{1, 2}));
  // normalised by range 4: segment 0-1 has projected length (0.25 + 0.25) / sqrt(2)
  EXPECT_NEAR(front.intraElements()[0].measure, 0.5 / std::sqrt(2.0), 1e-15);
  const FrontLocation l = front.locate({0.25, 3.75});
  ASSERT_TRUE(l.found);
  EXPECT_EQ(l.element->vertices, (std::vector<int>{0, 1}));
  EXPECT_NEAR(l.coefficients[0], 0.75, 1e-12);
  EXPECT_NEAR(l.offset, 0.0, 1e-12);
  // the target 2.5,1.5 lies on family 0's 1-4 segment (intra first) at 1.5/3 of the way
  const FrontLocation l2 = front.locate({2.5, 1.5});
  ASSERT_TRUE(l2.found);
  EXPECT_EQ(l2.element->family, 0);
  EXPECT_NEAR(l2.coefficients[1], 0.5, 1e-12);
  // a target above the front: same projection, offset = distance along (1, 1)/4
  const FrontLocation l3 = front.locate({1.25, 3.25});
  EXPECT_NEAR(l3.offset, 0.0625 * std::sqrt(2.0), 1e-12);  // (0.0625, 0.0625) above (1, 3)
  EXPECT_FALSE(front.locate({6, 0}).found);   // projects beyond the end (4, 0)
  EXPECT_TRUE(front.locate({5, 1}).found);    // projects onto (4, 0) itself, off the front by 1 / 4 along (1, 1)
  EXPECT_NEAR(front.locate({5, 1}).offset, 0.25 * std::sqrt(2.0), 1e-12);
  // preference (1, 1): the ray through the normalised (0.5, 0.5), i.e. F = (2, 2) on segment 1-4
  const FrontLocation lp = front.locatePreference({1, 1});
  ASSERT_TRUE(lp.found);
  EXPECT_NEAR(lp.on_front[0], 2.0, 1e-12);
  EXPECT_NEAR(lp.on_front[1], 2.0, 1e-12);
  // samples lie on their elements with coefficients summing to 1
  for (const auto& s : front.sample(front.intraElements(), 50, 3)) {
    EXPECT_NEAR(s.coefficients[0] + s.coefficients[1], 1.0, 1e-12);
    EXPECT_NEAR(s.on_front[0] + s.on_front[1], 4.0, 1e-12);
  }
}

TEST(ContinuousFront, ThreeObjectiveMeshCoversTheSimplex) {
  // a triangular grid on the simplex f1 + f2 + f3 = 1 (q = 6 divisions), two families split at f1
  const int q = 6;
  std::vector<std::vector<double>> f;
  std::vector<int> fam;
  for (int i = 0; i <= q; ++i)
    for (int j = 0; i + j <= q; ++j) {
      f.push_back({double(i) / q, double(j) / q, double(q - i - j) / q});
      fam.push_back(i * 2 <= q ? 0 : 1);
    }
  const ContinuousFront front(f, fam);
  double area = 0;
  for (const auto* set : {&front.intraElements(), &front.interElements()})
    for (const auto& e : *set) {
      area += e.measure;
      ASSERT_EQ(e.vertices.size(), 3u);
      const bool same = fam[e.vertices[0]] == fam[e.vertices[1]] && fam[e.vertices[0]] == fam[e.vertices[2]];
      EXPECT_EQ(same, e.family >= 0);
    }
  // the projected simplex is an equilateral triangle of side sqrt(2): area sqrt(3) / 2, q^2 triangles
  EXPECT_NEAR(area, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(front.intraElements().size() + front.interElements().size(), static_cast<size_t>(q * q));
  const std::vector<double> t = {0.1, 0.3, 0.6};
  const FrontLocation l = front.locate(t);
  ASSERT_TRUE(l.found);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(l.on_front[k], t[k], 1e-12);
  EXPECT_EQ(l.element->family, 0);
  const FrontLocation lp = front.locatePreference({1, 1, 1});
  ASSERT_TRUE(lp.found);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(lp.on_front[k], 1.0 / 3, 1e-12);
  EXPECT_THROW(ContinuousFront({{1, 2, 3, 4}, {2, 1, 3, 4}}, {0, 0}), std::invalid_argument);
}

pgmorl::PolicyState randomPolicy(uint64_t seed) {
  pgmorl::NetShape s{5, 2, 2, 8};
  pgmorl::PolicyState p = pgmorl::PolicyState::fresh(s, seed);
  std::mt19937_64 g(seed);
  std::normal_distribution<double> nd(0, 1);
  for (int j = 0; j < 5; ++j) {
    p.obs_rms.mean[j] = nd(g);
    p.obs_rms.var[j] = 0.5 + std::fabs(nd(g));
  }
  p.obs_rms.count = 100;
  for (auto& w : p.actor) w += 0.1f * static_cast<float>(nd(g));
  return p;
}

// first-layer pre-activations of the actor on a raw observation, through the policy's normaliser
std::vector<double> firstLayer(const pgmorl::PolicyState& p, const std::vector<double>& raw) {
  const int obs = p.shape.obs_dim, h = p.shape.hidden;
  std::vector<double> out(h);
  for (int r = 0; r < h; ++r) {
    double s = p.actor[static_cast<size_t>(h) * obs + r];
    for (int j = 0; j < obs; ++j)
      s += p.actor[static_cast<size_t>(r) * obs + j] * (raw[j] - p.obs_rms.mean[j]) / std::sqrt(p.obs_rms.var[j] + 1e-8);
    out[r] = s;
  }
  return out;
}

TEST(Blend, CornersComeBackAndFirstLayerIsTheBlendOnRawObservations) {
  const pgmorl::PolicyState a = randomPolicy(1), b = randomPolicy(2);
  const std::vector<double> raw = {0.3, -0.2, 1.1, 0.0, -0.7};
  const pgmorl::PolicyState ca = blendPolicies({&a, &b}, {1.0, 0.0});
  for (size_t i = 0; i < a.actor.size(); ++i) EXPECT_NEAR(ca.actor[i], a.actor[i], 1e-5 * (1 + std::fabs(a.actor[i])));
  EXPECT_EQ(ca.obs_rms.mean, a.obs_rms.mean);
  const pgmorl::PolicyState m = blendPolicies({&a, &b}, {0.3, 0.7});
  const auto fa = firstLayer(a, raw), fb = firstLayer(b, raw), fm = firstLayer(m, raw);
  for (size_t r = 0; r < fm.size(); ++r) EXPECT_NEAR(fm[r], 0.3 * fa[r] + 0.7 * fb[r], 1e-5);
  // the rest of the actor blends linearly; the normaliser is the moment mixture
  const size_t first = static_cast<size_t>(8) * 5 + 8;
  for (size_t i = first; i < a.actor.size(); ++i) EXPECT_NEAR(m.actor[i], 0.3 * a.actor[i] + 0.7 * b.actor[i], 1e-6);
  for (int j = 0; j < 5; ++j) {
    const double mean = 0.3 * a.obs_rms.mean[j] + 0.7 * b.obs_rms.mean[j];
    EXPECT_NEAR(m.obs_rms.mean[j], mean, 1e-12);
    const double second = 0.3 * (a.obs_rms.var[j] + a.obs_rms.mean[j] * a.obs_rms.mean[j]) +
                          0.7 * (b.obs_rms.var[j] + b.obs_rms.mean[j] * b.obs_rms.mean[j]);
    EXPECT_NEAR(m.obs_rms.var[j], second - mean * mean, 1e-12);
  }
  EXPECT_EQ(m.adam_step, 0u);
  // plain: every number linear, the normaliser too
  const pgmorl::PolicyState pl = blendPolicies({&a, &b}, {0.3, 0.7}, BlendMode::kPlain);
  for (size_t i = 0; i < a.actor.size(); ++i) EXPECT_NEAR(pl.actor[i], 0.3 * a.actor[i] + 0.7 * b.actor[i], 1e-6);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(pl.obs_rms.var[j], 0.3 * a.obs_rms.var[j] + 0.7 * b.obs_rms.var[j], 1e-12);
  EXPECT_THROW(blendPolicies({&a, &b}, {0.5}), std::invalid_argument);
  EXPECT_THROW(blendPolicies({&a, &b}, {-0.5, 1.5}), std::invalid_argument);
  pgmorl::PolicyState other = pgmorl::PolicyState::fresh({5, 2, 2, 4}, 3);
  EXPECT_THROW(blendPolicies({&a, &other}, {0.5, 0.5}), std::invalid_argument);
  EXPECT_NEAR(relativeError({3, 4}, {0, 5}), std::sqrt(9.0 + 1.0) / 5.0, 1e-15);
}

TEST(Families, FileRoundTripAndStaleFile) {
  pgmorl::Manifest m;
  m.path = "manifest.csv";
  m.objective_names = {"a", "b"};
  for (int i = 0; i < 3; ++i) {
    pgmorl::ManifestEntry e;
    e.policy_id = 10 + i;
    e.objectives = {double(i), 2.0 - i};
    m.entries.push_back(e);
  }
  FamilyResult r;
  r.family = {1, 0, 1};
  r.embedding = Matrix::Zero(3, 2);
  const fs::path p = tmp("families.csv");
  writeFamilies(p.string(), m, r);
  EXPECT_EQ(readFamilies(p.string(), m), r.family);
  {
    std::ofstream bad(p);
    bad << "policy_id,family,embed_x,embed_y\n10,0,0,0\n11,1000000000,0,0\n12,1,0,0\n";
  }
  EXPECT_THROW(readFamilies(p.string(), m), std::invalid_argument);  // a label beyond any k <= n
  writeFamilies(p.string(), m, r);
  m.entries[1].policy_id = 99;
  EXPECT_THROW(readFamilies(p.string(), m), std::invalid_argument);
  fs::remove(p);
  EXPECT_THROW(readFamilies(p.string(), m), std::runtime_error);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

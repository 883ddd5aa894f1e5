// PolicyState: orthogonal init properties, bit-exact save/load, the stream record shared with the
// checkpoint, a committed file of the format still loading (and rewritten byte for byte),
// validation messages, and hand-made corrupt files (empty, wrong magic, truncated, huge lengths
// and dimensions) refused with the file and the field named, without allocating more than the
// file's size.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <sstream>
#include <string>

#include "pgmorl/actor_policy.h"
#include "pgmorl/policy_state.h"
#include "pgmorl/rng.h"

using namespace pgmorl;

namespace {
// max |W W^T - gain^2 I| (rows <= cols) or |W^T W - gain^2 I| (rows > cols) for a row-major W.
double orthoError(const float* w, int rows, int cols, double gain) {
  const bool tall = rows > cols;
  const int k = tall ? cols : rows;
  double err = 0;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) {
      double s = 0;
      if (tall)
        for (int i = 0; i < rows; ++i) s += double(w[i * cols + a]) * w[i * cols + b];
      else
        for (int j = 0; j < cols; ++j) s += double(w[a * cols + j]) * w[b * cols + j];
      err = std::max(err, std::abs(s - (a == b ? gain * gain : 0.0)));
    }
  return err;
}
}  // namespace

TEST(PolicyState, FreshIsOrthogonalWithZeroBiases) {
  NetShape s{11, 3, 2, 64};
  PolicyState p = PolicyState::fresh(s, 42);
  p.validate();
  const int o = s.obs_dim, h = s.hidden;
  const float* a = p.actor.data();
  EXPECT_LT(orthoError(a, h, o, std::sqrt(2.0)), 1e-5);
  for (int i = 0; i < h; ++i) EXPECT_EQ(a[h * o + i], 0.0f);
  EXPECT_LT(orthoError(a + h * o + h, h, h, std::sqrt(2.0)), 1e-5);
  const float* wm = a + h * o + h + h * h + h;
  EXPECT_LT(orthoError(wm, s.act_dim, h, 1.0), 1e-5);
  for (int i = 0; i < 2 * s.act_dim; ++i) EXPECT_EQ(wm[s.act_dim * h + i], 0.0f);  // b_mean and log_std
  const float* wv = p.critic.data() + h * o + h + h * h + h;
  EXPECT_LT(orthoError(wv, s.obj_dim, h, std::sqrt(2.0)), 1e-5);
  EXPECT_EQ(p.adam_step, 0u);
  EXPECT_EQ(p.adam_m.size(), p.actor.size() + p.critic.size());
  // deterministic in the seed, different across seeds
  EXPECT_TRUE(PolicyState::fresh(s, 42) == p);
  EXPECT_FALSE(PolicyState::fresh(s, 43) == p);
}

TEST(PolicyState, SaveLoadRoundTripsBitExactly) {
  NetShape s{5, 2, 3, 16};
  PolicyState p = PolicyState::fresh(s, 1);
  Rng rng(5);
  for (auto& v : p.adam_m) v = static_cast<float>(rng.normal());
  for (auto& v : p.adam_v) v = static_cast<float>(rng.uniform());
  p.adam_step = 1234567;
  p.learning_rate = 2.9e-4 / 3.0;
  p.obs_rms.mean[1] = 1.0 / 3.0;
  p.obs_rms.var[4] = 0.1 + 1e-17;
  p.obs_rms.count = 8192.0001;
  p.obj_rms.var[2] = 123.456;
  const std::string path = ::testing::TempDir() + "/ps_roundtrip.bin";
  p.save(path);
  PolicyState q = PolicyState::load(path);
  EXPECT_TRUE(q == p);
  q.actor[0] = std::nextafter(q.actor[0], 10.0f);
  EXPECT_FALSE(q == p);
  std::remove(path.c_str());
}

TEST(PolicyState, LoadRejectsBadFiles) {
  const std::string path = ::testing::TempDir() + "/ps_bad.bin";
  {
    std::ofstream f(path, std::ios::binary);
    f << "garbage file";
  }
  EXPECT_THROW(PolicyState::load(path), std::invalid_argument);
  PolicyState p = PolicyState::fresh(NetShape{3, 1, 2, 4}, 0);
  p.save(path);
  {  // truncate
    std::ifstream in(path, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(all.data(), all.size() / 2);
  }
  EXPECT_THROW(PolicyState::load(path), std::invalid_argument);
  EXPECT_THROW(PolicyState::load(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

namespace {
std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
template <class T>
void put(std::string& bytes, size_t offset, T x) {
  ASSERT_LE(offset + sizeof x, bytes.size());
  std::memcpy(&bytes[offset], &x, sizeof x);
}
// The file layout written by save(): magic 8, version 4, dims 4 x int32, then length-prefixed
// arrays (uint64 count + data), so the actor's length is at byte 28.
constexpr size_t kVersionAt = 8, kDimsAt = 12, kActorLengthAt = 28;

// Expects load(path) to throw std::invalid_argument whose message holds the path and every part.
void expectRefused(const std::string& path, std::initializer_list<std::string> parts) {
  try {
    PolicyState::load(path);
    ADD_FAILURE() << "loaded a corrupt file, expected a message with " << *parts.begin();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    for (const std::string& p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in " << m;
  }
}

// Lowers the address-space limit to the current size + `headroom` bytes while alive: an
// allocation beyond that fails with std::bad_alloc instead of succeeding on an overcommitting system.
class AddressSpaceLimit {
 public:
  explicit AddressSpaceLimit(uint64_t headroom) {
    getrlimit(RLIMIT_AS, &old_);
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    rlimit lim = old_;
    lim.rlim_cur = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + headroom;
    if (old_.rlim_max != RLIM_INFINITY && lim.rlim_cur > old_.rlim_max) lim.rlim_cur = old_.rlim_max;
    active_ = setrlimit(RLIMIT_AS, &lim) == 0;
  }
  ~AddressSpaceLimit() {
    if (active_) setrlimit(RLIMIT_AS, &old_);
  }
  bool active() const { return active_; }

 private:
  rlimit old_{};
  bool active_ = false;
};
}  // namespace

TEST(PolicyState, LoadRefusesEmptyShortAndForeignFiles) {
  const std::string path = ::testing::TempDir() + "/ps_foreign.bin";
  writeAll(path, "");
  expectRefused(path, {"empty", "0 bytes"});
  writeAll(path, "PGM");
  expectRefused(path, {"3 bytes", "too short"});
  writeAll(path, "garbage file, long enough to hold a header and more");
  expectRefused(path, {"bad magic"});
  PolicyState::fresh(NetShape{3, 1, 2, 4}, 0).save(path);
  std::string bytes = readAll(path);
  put<uint32_t>(bytes, kVersionAt, 7);
  writeAll(path, bytes);
  expectRefused(path, {"version is 7", "expected 1"});
  std::remove(path.c_str());
}

TEST(PolicyState, LoadNamesTheFieldWhereATruncatedFileEnds) {
  const std::string path = ::testing::TempDir() + "/ps_truncated.bin";
  const NetShape shape{3, 1, 2, 4};
  PolicyState::fresh(shape, 0).save(path);
  const std::string full = readAll(path);
  const size_t na = GaussianActor::numParams(shape);
  // cut inside the header, inside the actor's data, and inside the last field (obj_rms.count)
  writeAll(path, full.substr(0, 14));
  expectRefused(path, {"truncated at obs_dim", "offset 12", "14 bytes"});
  writeAll(path, full.substr(0, kActorLengthAt + 8 + 4 * (na / 2)));
  expectRefused(path, {"truncated in actor", std::to_string(na) + " entries need " + std::to_string(4 * na) + " bytes"});
  writeAll(path, full.substr(0, full.size() - 1));
  expectRefused(path, {"truncated at obj_rms.count"});
  // a byte too many is refused as well
  writeAll(path, full + '\0');
  expectRefused(path, {"1 bytes after the end"});
  // the untouched file still loads
  writeAll(path, full);
  EXPECT_TRUE(PolicyState::load(path) == PolicyState::fresh(shape, 0));
  std::remove(path.c_str());
}

TEST(PolicyState, LoadChecksLengthsAndDimensionsBeforeAllocating) {
  const std::string path = ::testing::TempDir() + "/ps_huge.bin";
  const NetShape shape{3, 1, 2, 4};
  PolicyState::fresh(shape, 0).save(path);
  const std::string full = readAll(path);
  const size_t na = GaussianActor::numParams(shape);
  // nothing below may allocate more than a few MB: 256 MiB of headroom turns a large allocation
  // into std::bad_alloc, which the expectations below would report
  AddressSpaceLimit limit(256ull << 20);
  ASSERT_TRUE(limit.active());

  // 40 bytes: the header and an actor length of 2^31 (8 GiB of floats)
  std::string bytes = full.substr(0, 40);
  put<uint64_t>(bytes, kActorLengthAt, uint64_t(1) << 31);
  writeAll(path, bytes);
  expectRefused(path, {"actor has length 2147483648", "shape needs " + std::to_string(na)});
  // the same length in a complete file
  bytes = full;
  put<uint64_t>(bytes, kActorLengthAt, ~uint64_t(0));
  writeAll(path, bytes);
  expectRefused(path, {"actor has length 18446744073709551615"});
  // a later field: adam_v's length (after actor, critic, adam_m)
  const size_t nc = VectorCritic::numParams(shape);
  const size_t adam_v_at = kActorLengthAt + (8 + 4 * na) + (8 + 4 * nc) + (8 + 4 * (na + nc));
  bytes = full;
  put<uint64_t>(bytes, adam_v_at, uint64_t(3) << 40);
  writeAll(path, bytes);
  expectRefused(path, {"adam_v has length 3298534883328", "needs " + std::to_string(na + nc)});
  // dimensions out of range
  bytes = full;
  put<int32_t>(bytes, kDimsAt + 12, 0);
  writeAll(path, bytes);
  expectRefused(path, {"hidden is 0", "expected 1..65536"});
  bytes = full;
  put<int32_t>(bytes, kDimsAt, -5);
  writeAll(path, bytes);
  expectRefused(path, {"obs_dim is -5"});
  bytes = full;
  put<int32_t>(bytes, kDimsAt + 12, 1 << 30);
  writeAll(path, bytes);
  expectRefused(path, {"hidden is 1073741824"});
  // the largest dimensions with a matching actor length: the file cannot hold the 17 GB it claims
  bytes = full.substr(0, 40);
  for (int i = 0; i < 4; ++i) put<int32_t>(bytes, kDimsAt + 4 * i, PolicyState::kMaxFileDim);
  const NetShape big{PolicyState::kMaxFileDim, PolicyState::kMaxFileDim, PolicyState::kMaxFileDim,
                     PolicyState::kMaxFileDim};
  put<uint64_t>(bytes, kActorLengthAt, GaussianActor::numParams(big));
  writeAll(path, bytes);
  expectRefused(path, {"truncated in actor", "the file has 40 bytes"});
  std::remove(path.c_str());
}

// A policy file written before the record was shared with the checkpoint: a MO-Swimmer-v2 policy
// (obs 8, act 2, obj 2, hidden 64) with Adam moments, 400 Adam steps, lr 2.5e-4, obs_rms updated
// with the 5 rows x[r][j] = 0.1 (8 r + j) - 1 and obj_rms with the rows (3, -1), (2.5, 0.5).
TEST(PolicyState, CommittedFileStillLoadsAndIsRewrittenByteForByte) {
  const std::string path = "test/data/swimmer_policy_v1.bin";
  const std::string bytes = readAll(path);
  ASSERT_FALSE(bytes.empty()) << "cannot read " << path << " (tests run from the package folder)";
  const PolicyState s = PolicyState::load(path);
  EXPECT_EQ(s.shape, (NetShape{8, 2, 2, 64}));
  // sizes by hand: actor 8*64+64 + 64*64+64 + 2*64+2 + 2 (log_std), critic the same without log_std
  const size_t na = 512 + 64 + 4096 + 64 + 128 + 2 + 2, nc = 512 + 64 + 4096 + 64 + 128 + 2;
  EXPECT_EQ(s.actor.size(), na);
  EXPECT_EQ(s.critic.size(), nc);
  EXPECT_EQ(s.adam_m.size(), na + nc);
  EXPECT_EQ(s.adam_v.size(), na + nc);
  EXPECT_EQ(bytes.size(), 8u + 4 + 16 + (8 + 4 * na) + (8 + 4 * nc) + 2 * (8 + 4 * (na + nc)) + 8 + 8 +
                              (2 * (8 + 8 * 8) + 8) + (2 * (8 + 8 * 2) + 8));
  EXPECT_EQ(s.adam_step, 400u);
  EXPECT_EQ(s.learning_rate, 2.5e-4);
  EXPECT_FLOAT_EQ(s.adam_m[1], 1e-3f - 0.05f);
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(s.obs_rms.mean[j], 0.6 + 0.1 * j, 1e-4) << j;
  EXPECT_NEAR(s.obj_rms.mean[0], 2.75, 1e-3);
  EXPECT_NEAR(s.obj_rms.mean[1], -0.25, 1e-3);
  const std::string again = ::testing::TempDir() + "/ps_committed_again.bin";
  s.save(again);
  EXPECT_TRUE(readAll(again) == bytes) << "save() no longer writes the committed format";
  std::remove(again.c_str());
}

TEST(PolicyState, StreamRecordIsTheFileWithoutItsHeader) {
  PolicyState a = PolicyState::fresh(NetShape{5, 2, 3, 8}, 4);
  a.adam_step = 9;
  a.learning_rate = 1e-4;
  const PolicyState b = PolicyState::fresh(NetShape{3, 1, 2, 4}, 5);
  const std::string path = ::testing::TempDir() + "/ps_record.bin";
  a.save(path);
  std::ostringstream one;
  writePolicyState(one, a);
  EXPECT_TRUE(one.str() == readAll(path).substr(12));  // magic 8 + version 4
  std::remove(path.c_str());
  // two records back to back, then other data (as in a checkpoint): each read stops at its end
  std::stringstream both;
  both << "head";
  writePolicyState(both, a);
  writePolicyState(both, b);
  both << "tail";
  char head[4];
  both.read(head, 4);
  EXPECT_TRUE(readPolicyState(both, "test") == a);
  EXPECT_TRUE(readPolicyState(both, "test") == b);
  std::string rest;
  both >> rest;
  EXPECT_EQ(rest, "tail");
  // a record cut short names the source, the field and the offset counted from the stream's start
  std::istringstream cut(one.str().substr(0, 30));  // the dims, the actor length, 6 bytes of it
  try {
    readPolicyState(cut, "source X");
    ADD_FAILURE() << "read a truncated record";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("source X: truncated"), std::string::npos) << m;
    EXPECT_NE(m.find("actor"), std::string::npos) << m;
    EXPECT_NE(m.find("offset 24"), std::string::npos) << m;
  }
  // a record whose values are not finite is refused by the same read
  PolicyState nan = a;
  nan.critic[3] = NAN;
  std::stringstream bad;
  writePolicyState(bad, nan);
  EXPECT_THROW(readPolicyState(bad, "nan"), std::invalid_argument);
}

TEST(ActorPolicy, IsTheActingPartOfAState) {
  const PolicyState s = PolicyState::fresh(NetShape{5, 2, 3, 8}, 6);
  const ActorPolicy v(s);
  EXPECT_EQ(v.shape, s.shape);
  EXPECT_EQ(v.actor, s.actor);
  EXPECT_EQ(v.obs_rms, s.obs_rms);
  ActorPolicy w = v;
  EXPECT_TRUE(w == v);
  w.actor[0] += 1.0f;
  EXPECT_FALSE(w == v);
}

TEST(PolicyState, ValidateNamesFieldAndSizes) {
  PolicyState p = PolicyState::fresh(NetShape{3, 1, 2, 4}, 0);
  p.critic.pop_back();
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("critic"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(p.critic.size())), std::string::npos) << m;
  }
  PolicyState r = PolicyState::fresh(NetShape{3, 1, 2, 4}, 0);
  r.actor[0] = NAN;
  EXPECT_THROW(r.validate(), std::invalid_argument);
}

TEST(Rng, DeterministicAndUniform) {
  Rng a(9), b(9);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  Rng c(1);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = c.normal();
    s += z;
    s2 += z * z;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  std::vector<int> v(10);
  for (int i = 0; i < 10; ++i) v[i] = i;
  c.shuffle(v);
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(sorted[i], i);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

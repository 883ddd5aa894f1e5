// SessionTable on its own: ids, explicit close, idle expiry at exactly the timeout, least-recently-
// used reclaiming at the limit (and refusal while every session is in recent use), the history
// behind "unknown session" messages. Times are explicit, so every boundary is checked exactly;
// values are shared_ptrs whose weak twins show that a freed session's value is really destroyed.
#include "pgmorl_sim/session_table.h"

#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

using namespace pgmorl_sim;

namespace {

using Value = std::shared_ptr<int>;
using Table = SessionTable<Value>;

const SessionClock::time_point kT0{};  // the clock's epoch; offsets below are seconds after it

SessionClock::time_point at(double s) {
  return kT0 + std::chrono::duration_cast<SessionClock::duration>(std::chrono::duration<double>(s));
}

SessionLimits limits(size_t max_sessions, double idle_timeout, double reclaim_idle) {
  SessionLimits l;
  l.max_sessions = max_sessions;
  l.idle_timeout = idle_timeout;
  l.reclaim_idle = reclaim_idle;
  return l;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Opens a session at time t (makeRoom must agree); returns its id.
uint32_t open(Table& t, double when, std::vector<std::weak_ptr<int>>* alive = nullptr) {
  EXPECT_EQ(t.makeRoom(at(when)), "");
  auto v = std::make_shared<int>(0);
  if (alive) alive->push_back(v);
  return t.insert(std::move(v), at(when));
}

}  // namespace

TEST(SessionTable, RejectsBadLimits) {
  EXPECT_EQ(SessionLimits().validate(), "");
  EXPECT_TRUE(has(limits(0, 600, 60).validate(), "max_sessions"));
  EXPECT_TRUE(has(limits(1, 0, 60).validate(), "idle_timeout is 0"));
  EXPECT_TRUE(has(limits(1, -3, 60).validate(), "idle_timeout is -3"));
  EXPECT_TRUE(has(limits(1, std::numeric_limits<double>::quiet_NaN(), 60).validate(), "idle_timeout"));
  EXPECT_TRUE(has(limits(1, std::numeric_limits<double>::infinity(), 60).validate(), "idle_timeout"));
  EXPECT_TRUE(has(limits(1, 600, -1).validate(), "reclaim_idle is -1"));
  EXPECT_TRUE(has(limits(1, 600, std::numeric_limits<double>::quiet_NaN()).validate(), "reclaim_idle"));
  EXPECT_EQ(limits(1, 1e-3, 0).validate(), "");
  EXPECT_EQ(limits(1, 10, 1e9).validate(), "");  // reclaiming off: expiry comes first
  try {
    Table t(limits(1, 0, 0));
    ADD_FAILURE() << "accepted idle_timeout 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(has(e.what(), "idle_timeout")) << e.what();
  }
}

TEST(SessionTable, IdsAreNeverZeroNorReused) {
  Table t(limits(8, 600, 60));
  EXPECT_EQ(open(t, 0), 1u);
  EXPECT_EQ(open(t, 0), 2u);
  EXPECT_EQ(open(t, 0), 3u);
  EXPECT_TRUE(t.erase(2, SessionEnd::closed, at(1)));
  EXPECT_EQ(open(t, 1), 4u);
  EXPECT_EQ(t.size(), 3u);
  EXPECT_EQ(t.find(2), nullptr);
  EXPECT_NE(t.find(3), nullptr);
  EXPECT_EQ(t.find(0), nullptr);
}

TEST(SessionTable, CloseFreesTheValueAndExplainsLaterUse) {
  Table t(limits(4, 600, 60));
  std::vector<std::weak_ptr<int>> alive;
  const uint32_t a = open(t, 0, &alive);
  const uint32_t b = open(t, 0, &alive);
  EXPECT_TRUE(t.erase(a, SessionEnd::closed, at(2)));
  EXPECT_TRUE(alive[0].expired());
  EXPECT_FALSE(alive[1].expired());
  EXPECT_FALSE(t.erase(a, SessionEnd::closed, at(3)));  // twice: nothing to close
  EXPECT_EQ(t.unknown(a, at(5)), "unknown session 1 (closed 3.0 s ago)");
  EXPECT_TRUE(t.erase(b, SessionEnd::failed, at(5)));
  EXPECT_EQ(t.unknown(b, at(5)), "unknown session 2 (closed 0.0 s ago after a failed request)");
  EXPECT_EQ(t.unknown(77, at(5)), "unknown session 77");  // never opened
  EXPECT_EQ(t.counts().opened, 2u);
  EXPECT_EQ(t.counts().closed, 1u);
  EXPECT_EQ(t.counts().failed, 1u);
  EXPECT_EQ(t.size(), 0u);
}

TEST(SessionTable, ExpiryFreesSessionsUnusedForExactlyTheTimeout) {
  Table t(limits(4, 600, 60));
  std::vector<std::weak_ptr<int>> alive;
  const uint32_t a = open(t, 0, &alive);    // never used again
  const uint32_t b = open(t, 100, &alive);  // used until 400
  t.touch(b, at(400));
  EXPECT_NE(t.find(b), nullptr);  // looking a session up is not a use
  EXPECT_EQ(t.expire(at(599.999)), 0u);
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(t.expire(at(600)), 1u);  // a: unused for exactly 600 s
  EXPECT_TRUE(alive[0].expired());
  EXPECT_FALSE(alive[1].expired());
  EXPECT_EQ(t.unknown(a, at(603)), "unknown session 1 (freed 3.0 s ago after 600.0 s unused: idle timeout 600.0 s)");
  EXPECT_EQ(t.expire(at(999.999)), 0u);
  EXPECT_EQ(t.expire(at(1000)), 1u);  // b: 600 s after its last use, not after its opening
  EXPECT_TRUE(alive[1].expired());
  EXPECT_EQ(t.counts().expired, 2u);
  t.touch(b, at(1001));  // touching a freed id does not bring it back
  EXPECT_EQ(t.size(), 0u);
}

TEST(SessionTable, AtTheLimitTheLeastRecentlyUsedIdleSessionIsReclaimed) {
  Table t(limits(3, 600, 60));
  std::vector<std::weak_ptr<int>> alive;
  const uint32_t s1 = open(t, 0, &alive);
  const uint32_t s2 = open(t, 10, &alive);
  const uint32_t s3 = open(t, 20, &alive);
  t.touch(s1, at(30));
  // full; the least recently used is s2 (used at 10), unused for 40 s < 60: refused, nothing freed
  uint32_t reclaimed = 99;
  const std::string why = t.makeRoom(at(50), &reclaimed);
  EXPECT_EQ(why,
            "too many sessions: 3 open, the limit is 3, and none has been unused for 60.0 s (the least recently used, "
            "session 2, was used 40.0 s ago)");
  EXPECT_EQ(reclaimed, 0u);
  EXPECT_EQ(t.size(), 3u);
  // at 70 s2 has been unused for exactly 60 s: it makes room
  EXPECT_EQ(t.makeRoom(at(70), &reclaimed), "");
  EXPECT_EQ(reclaimed, s2);
  EXPECT_TRUE(alive[1].expired());
  EXPECT_EQ(t.unknown(s2, at(71)),
            "unknown session 2 (reclaimed for a new session 1.0 s ago after 60.0 s unused: the table was full)");
  const uint32_t s4 = t.insert(std::make_shared<int>(4), at(70));
  // next: s3 (used at 20), not yet reclaimable at 79.9, reclaimable at 80; s1 (used at 30) after it
  EXPECT_NE(t.makeRoom(at(79.9), &reclaimed), "");
  EXPECT_EQ(t.makeRoom(at(80), &reclaimed), "");
  EXPECT_EQ(reclaimed, s3);
  t.insert(std::make_shared<int>(5), at(80));
  EXPECT_EQ(t.makeRoom(at(90), &reclaimed), "");
  EXPECT_EQ(reclaimed, s1);
  EXPECT_TRUE(alive[0].expired());
  EXPECT_NE(t.find(s4), nullptr);
  EXPECT_EQ(t.counts().reclaimed, 3u);
  EXPECT_EQ(t.counts().expired, 0u);
}

TEST(SessionTable, ReclaimTiesGoToTheLowestIdAndZeroReclaimIdleIsPlainLru) {
  Table t(limits(2, 600, 0));
  const uint32_t a = open(t, 5);
  const uint32_t b = open(t, 5);
  uint32_t reclaimed = 0;
  EXPECT_EQ(t.makeRoom(at(5), &reclaimed), "");  // unused for 0 s >= 0 s
  EXPECT_EQ(reclaimed, a);
  t.insert(std::make_shared<int>(0), at(5));
  EXPECT_EQ(t.makeRoom(at(5), &reclaimed), "");
  EXPECT_EQ(reclaimed, b);
}

TEST(SessionTable, ExpiryComesBeforeReclaiming) {
  Table t(limits(2, 100, 10));
  open(t, 0);
  open(t, 50);
  // at 100 the first has been unused for the timeout: expired, the second stays, nothing reclaimed
  uint32_t reclaimed = 99;
  EXPECT_EQ(t.makeRoom(at(100), &reclaimed), "");
  EXPECT_EQ(reclaimed, 0u);
  EXPECT_EQ(t.size(), 1u);
  EXPECT_EQ(t.counts().expired, 1u);
  EXPECT_EQ(t.counts().reclaimed, 0u);
}

TEST(SessionTable, ThirtyTwoLeakedSessionsNoLongerBlockTheTable) {
  // the sim_node defaults: 32 sessions, 600 s idle timeout, 60 s reclaim age; a client opens 32 and vanishes
  Table t(SessionLimits{});
  std::vector<std::weak_ptr<int>> leaked;
  for (int i = 0; i < 32; ++i) open(t, 0.01 * i, &leaked);
  EXPECT_TRUE(has(t.makeRoom(at(1)), "too many sessions: 32 open, the limit is 32"));
  // a minute later each new session reclaims one leaked session, oldest first
  uint32_t reclaimed = 0;
  std::vector<uint32_t> fresh;
  for (uint32_t k = 1; k <= 3; ++k) {
    EXPECT_EQ(t.makeRoom(at(61), &reclaimed), "");
    EXPECT_EQ(reclaimed, k);
    fresh.push_back(t.insert(std::make_shared<int>(0), at(61)));
  }
  for (uint32_t id : fresh) t.touch(id, at(500));  // these clients are active
  // after the timeout the remaining 29 leaked sessions are gone without anyone asking for room
  EXPECT_EQ(t.expire(at(599)), 0u);
  EXPECT_EQ(t.expire(at(600.5)), 29u);
  for (const auto& w : leaked) EXPECT_TRUE(w.expired());
  EXPECT_EQ(t.size(), 3u);
  for (uint32_t id : fresh) EXPECT_NE(t.find(id), nullptr);
}

TEST(SessionTable, HistoryIsBounded) {
  Table t(limits(1, 600, 60));
  const size_t n = Table::kRemembered + 5;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t id = open(t, 0);
    t.erase(id, SessionEnd::closed, at(1));
  }
  EXPECT_EQ(t.unknown(1, at(2)), "unknown session 1");  // forgotten: the oldest explanations go first
  EXPECT_EQ(t.unknown(static_cast<uint32_t>(n), at(2)), "unknown session " + std::to_string(n) + " (closed 1.0 s ago)");
  EXPECT_EQ(t.counts().closed, n);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// writeFileAtomic / appendFileAtomic / AtomicFile: contents written exactly, replaced whole, appended,
// no temporary left behind; a missing folder named in the error; and on a real full disk (a tmpfs
// of 256 KB, mounted in a mount namespace of this process only, so it vanishes with the process
// whatever happens, and unmounted at the end of each test) the error names the file and the OS's
// "No space left on device", the earlier contents stay byte for byte (a policy file still loads and
// equals the one saved before), and no temporary is left. Where tmpfs cannot be mounted (not root,
// no CAP_SYS_ADMIN) the full-disk tests are skipped with a message.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "pgmorl/atomic_file.h"
#include "pgmorl/policy_state.h"

namespace fs = std::filesystem;
using pgmorl::appendFileAtomic;
using pgmorl::writeFileAtomic;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::string makeTempDir() {
  char tmpl[] = "/tmp/pgmorl_atomic.XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  if (!d) throw std::runtime_error(std::string("mkdtemp: ") + std::strerror(errno));
  return d;
}

// the message of what f throws as std::runtime_error ("" when it throws nothing)
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Every byte 0..255 and a few lines: the file must hold exactly these bytes (binary safe).
std::string sample(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s.push_back(static_cast<char>((i * 7 + 3) % 256));
  return s;
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = makeTempDir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

TEST_F(AtomicFileTest, WritesExactlyReplacesWholeAndLeavesNoTemporary) {
  const std::string p = dir_ + "/a.bin";
  const std::string first = sample(100000), second = "short\n";
  writeFileAtomic(p, first);
  EXPECT_EQ(slurp(p), first);
  writeFileAtomic(p, second);  // shorter: no tail of the first may remain
  EXPECT_EQ(slurp(p), second);
  EXPECT_EQ(fs::file_size(p), second.size());
  writeFileAtomic(p, "");
  EXPECT_TRUE(fs::exists(p));
  EXPECT_EQ(fs::file_size(p), 0u);
  EXPECT_FALSE(fs::exists(pgmorl::atomicTempPath(p)));
  // the only entry of the folder is the file itself
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(AtomicFileTest, AStaleTemporaryFromAKilledWriterIsReplaced) {
  const std::string p = dir_ + "/m.csv";
  std::ofstream(pgmorl::atomicTempPath(p)) << "half a row of an earlier writer that was killed, and more";
  writeFileAtomic(p, "x\n");
  EXPECT_EQ(slurp(p), "x\n");
  EXPECT_FALSE(fs::exists(pgmorl::atomicTempPath(p)));
}

TEST_F(AtomicFileTest, AppendCreatesThenAppends) {
  const std::string p = dir_ + "/t.csv";
  appendFileAtomic(p, "h\n");
  appendFileAtomic(p, "1\n");
  appendFileAtomic(p, "2\n");
  EXPECT_EQ(slurp(p), "h\n1\n2\n");
}

TEST_F(AtomicFileTest, StreamIsWrittenOnlyOnCommit) {
  const std::string p = dir_ + "/s.txt";
  {
    pgmorl::AtomicFile f(p);
    f.precision(17);
    f << "pi " << 3.141592653589793 << '\n';
    EXPECT_FALSE(fs::exists(p)) << "nothing may appear before commit()";
    f.commit();
  }
  EXPECT_EQ(slurp(p), "pi 3.1415926535897931\n");
  {
    pgmorl::AtomicFile g(p);
    g << "abandoned";  // no commit: e.g. an exception while formatting
  }
  EXPECT_EQ(slurp(p), "pi 3.1415926535897931\n");
}

TEST_F(AtomicFileTest, MissingFolderIsNamed) {
  const std::string p = dir_ + "/no/such/folder/f.txt";
  const std::string msg = errorOf([&] { writeFileAtomic(p, "x"); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  const std::string a = errorOf([&] { appendFileAtomic(p, "x"); });
  EXPECT_NE(a.find(p), std::string::npos) << a;
}

TEST_F(AtomicFileTest, AFolderInThePathOfTheFileIsAnErrorNotAnOverwrite) {
  const std::string p = dir_ + "/d";
  fs::create_directory(p);
  std::ofstream(p + "/inside") << "keep";
  const std::string msg = errorOf([&] { writeFileAtomic(p, "x"); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_EQ(slurp(p + "/inside"), "keep");
  EXPECT_FALSE(fs::exists(pgmorl::atomicTempPath(p)));
}

TEST_F(AtomicFileTest, ALinkKeepsPointingAtTheRewrittenFileAndADeviceIsWrittenInPlace) {
  const std::string target = dir_ + "/real.txt", link = dir_ + "/link.txt";
  std::ofstream(target) << "old";
  fs::create_symlink(target, link);
  writeFileAtomic(link, "new\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(slurp(target), "new\n");
  // /dev/null cannot be renamed over: it is written directly and stays the device
  writeFileAtomic("/dev/null", "discarded");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_FALSE(fs::exists("/dev/null.tmp"));
}

// A tmpfs of `kb` KB on a fresh folder, in this process's own mount namespace; unmounted (and the
// folder removed) by the destructor. ok() false with why() where it cannot be made.
class SmallTmpfs {
 public:
  explicit SmallTmpfs(int kb) {
    dir_ = makeTempDir();
    // a private mount namespace: the mount is invisible to every other process and disappears with
    // this one even if it is killed before the destructor runs
    static bool unshared = false;
    if (!unshared) {
      if (::unshare(CLONE_NEWNS) != 0) {
        why_ = std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno) + " (needs root / CAP_SYS_ADMIN)";
        return;
      }
      if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
        why_ = std::string("making / private: ") + std::strerror(errno);
        return;
      }
      unshared = true;
    }
    const std::string opts = "size=" + std::to_string(kb) + "k,mode=0755";
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, opts.c_str()) != 0) {
      why_ = std::string("mount -t tmpfs: ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    ::rmdir(dir_.c_str());
  }
  bool ok() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::string& dir() const { return dir_; }
  // bytes still free
  uint64_t freeBytes() const {
    struct statvfs s;
    if (::statvfs(dir_.c_str(), &s) != 0) return 0;
    return static_cast<uint64_t>(s.f_bavail) * s.f_frsize;
  }

 private:
  std::string dir_, why_;
  bool mounted_ = false;
};

#define REQUIRE_TMPFS(t)                                                          \
  if (!(t).ok()) {                                                                \
    GTEST_SKIP() << "SKIP: cannot mount a small tmpfs here (" << (t).why() << ")"; \
  }

TEST(AtomicFileFullDisk, WriteFailsNamingTheFileAndKeepsTheOldContents) {
  SmallTmpfs t(256);
  REQUIRE_TMPFS(t);
  const std::string p = t.dir() + "/stage.txt";
  const std::string old = sample(20000);
  writeFileAtomic(p, old);
  const uint64_t free_before = t.freeBytes();
  ASSERT_LT(free_before, 300u * 1024u);
  const std::string big = sample(400 * 1024);  // more than the whole tmpfs
  const std::string msg = errorOf([&] { writeFileAtomic(p, big); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  EXPECT_EQ(slurp(p), old) << "the earlier contents must survive a failed write";
  EXPECT_FALSE(fs::exists(pgmorl::atomicTempPath(p)));
  EXPECT_EQ(t.freeBytes(), free_before) << "the partial temporary must be gone";
  // appending on the full disk: the same error, the same old bytes
  const std::string a = errorOf([&] { appendFileAtomic(p, big); });
  EXPECT_NE(a.find(p), std::string::npos) << a;
  EXPECT_NE(a.find("No space left on device"), std::string::npos) << a;
  EXPECT_EQ(slurp(p), old);
  // a new file that does not fit never appears under its name
  const std::string q = t.dir() + "/new.csv";
  EXPECT_NE(errorOf([&] { writeFileAtomic(q, big); }).find(q), std::string::npos);
  EXPECT_FALSE(fs::exists(q));
  EXPECT_FALSE(fs::exists(pgmorl::atomicTempPath(q)));
  // once space is there again, the same write succeeds
  writeFileAtomic(p, "fits\n");
  EXPECT_EQ(slurp(p), "fits\n");
}

TEST(AtomicFileFullDisk, ReplacingNeedsRoomForBothCopiesAndFailsCleanlyWithout) {
  // a file of 60% of the disk cannot be replaced by one of the same size (both exist until the
  // rename), and the old one must stay complete
  SmallTmpfs t(256);
  REQUIRE_TMPFS(t);
  const std::string p = t.dir() + "/checkpoint.bin";
  const std::string old = sample(150 * 1024);
  writeFileAtomic(p, old);
  std::string next = old;
  next[0] = 'X';
  const std::string msg = errorOf([&] { writeFileAtomic(p, next); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  EXPECT_EQ(slurp(p), old);
  EXPECT_FALSE(fs::exists(pgmorl::atomicTempPath(p)));
}

TEST(AtomicFileFullDisk, PolicyFileOnAFullDiskStillLoads) {
  SmallTmpfs t(256);
  REQUIRE_TMPFS(t);
  const std::string p = t.dir() + "/7.policy";
  // Hopper-v3's sizes: 11 observations, 3 actions, 3 objectives, 64 hidden units
  const pgmorl::PolicyState a = pgmorl::PolicyState::fresh({11, 3, 3, 64}, 1);
  a.save(p);
  const std::string bytes = slurp(p);
  // fill the rest of the disk so the next policy no longer fits
  const uint64_t fill = t.freeBytes() > bytes.size() / 2 ? t.freeBytes() - bytes.size() / 2 : 0;
  std::ofstream(t.dir() + "/filler", std::ios::binary) << std::string(fill, 'f');
  const pgmorl::PolicyState b = pgmorl::PolicyState::fresh({11, 3, 3, 64}, 2);
  const std::string msg = errorOf([&] { b.save(p); });
  EXPECT_NE(msg.find(p), std::string::npos) << msg;
  EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  EXPECT_EQ(slurp(p), bytes);
  EXPECT_TRUE(pgmorl::PolicyState::load(p) == a);
  EXPECT_FALSE(fs::exists(pgmorl::atomicTempPath(p)));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// gtest: pgmorl_sim_render_policy on a fresh MO-Hopper-v2 policy. Checks the PNG frames (size,
// not blank, changing between frames), that the printed objectives equal pgmorl_sim::evaluate()
// of the same policy and seed (a second implementation of the episode), the GIF/MP4 outputs and
// bad input. Skipped only when no EGL display can be created.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

#ifndef PGMORL_RENDER_POLICY
#error "PGMORL_RENDER_POLICY (path of the tool) must be defined"
#endif

namespace fs = std::filesystem;

namespace {

bool eglAvailable(std::string& why) {
  auto get = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get) { why = "eglGetPlatformDisplayEXT missing"; return false; }
  EGLDisplay d = get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint a, b;
  if (d == EGL_NO_DISPLAY || !eglInitialize(d, &a, &b)) { why = "eglInitialize failed on the surfaceless platform"; return false; }
  eglTerminate(d);
  return true;
}

struct ToolRun { int rc; std::string out; };

ToolRun tool(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(PGMORL_RENDER_POLICY) + " " + args + " > " + log.string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

struct Image { int w = 0, h = 0; std::vector<unsigned char> rgb; };

Image readPng(const fs::path& p) {
  Image im;
  png_image img;
  std::memset(&img, 0, sizeof(img));
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, p.c_str())) return im;
  img.format = PNG_FORMAT_RGB;
  im.w = img.width;
  im.h = img.height;
  im.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, im.rgb.data(), 0, nullptr)) im.w = im.h = 0;
  return im;
}

std::string head(const fs::path& p, size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string s(n, '\0');
  in.read(&s[0], n);
  return s;
}

class RenderPolicy : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    // A machine without EGL fails here rather than passing silently: the suite's own set-up
    // (scripts/install_deps.sh) installs Mesa's EGL, so CI must render. Only a user who sets
    // PGMORL_ALLOW_NO_EGL=1 on a machine that cannot render gets a skip, and ctest reports it as
    // one; scripts/test.sh and .ci/run never set it.
    if (!eglAvailable(why)) {
      const char* allow = std::getenv("PGMORL_ALLOW_NO_EGL");
      if (allow && std::string(allow) == "1") GTEST_SKIP() << "no EGL display can be created here: " << why;
      FAIL() << "no EGL display can be created here (" << why << "); set PGMORL_ALLOW_NO_EGL=1 to skip";
    }
    char tmpl[] = "/tmp/pgmorl_render_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    const auto& info = pgmorl_sim::problemInfo("MO-Hopper-v2");
    policy_ = pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, 11);
    policy_.save((dir_ / "fresh.policy").string());
  }
  void TearDown() override { if (!dir_.empty()) fs::remove_all(dir_); }
  fs::path dir_;
  pgmorl::PolicyState policy_;
};

TEST_F(RenderPolicy, PngFramesAndObjectives) {
  fs::create_directories(dir_ / "png");
  const ToolRun r = tool("--problem MO-Hopper-v2 --policy " + (dir_ / "fresh.policy").string() + " --seed 3 --max-frames 4 --png-dir " +
                     (dir_ / "png").string(), dir_ / "log");
  ASSERT_EQ(r.rc, 0) << r.out;
  std::vector<Image> frames;
  for (int k = 0; k < 4; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", k);
    frames.push_back(readPng(dir_ / "png" / name));
    ASSERT_EQ(frames.back().w, 320) << name;
    ASSERT_EQ(frames.back().h, 240) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "png" / "frame_00004.png")) << "--max-frames 4 wrote a fifth frame";
  // not blank: many distinct colours and a spread of brightness
  for (const auto& im : frames) {
    std::vector<bool> seen(1 << 15, false);
    int distinct = 0, lo = 255, hi = 0;
    for (size_t i = 0; i < im.rgb.size(); i += 3) {
      const int key = (im.rgb[i] >> 3) << 10 | (im.rgb[i + 1] >> 3) << 5 | (im.rgb[i + 2] >> 3);
      if (!seen[key]) { seen[key] = true; ++distinct; }
      const int y = (im.rgb[i] + im.rgb[i + 1] + im.rgb[i + 2]) / 3;
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    EXPECT_GT(distinct, 20);
    EXPECT_GT(hi - lo, 50);
  }
  // the hopper moves: consecutive frames differ (the floor scrolls under the tracking camera too)
  for (int k = 1; k < 4; ++k) {
    size_t diff = 0;
    for (size_t i = 0; i < frames[k].rgb.size(); ++i) diff += frames[k].rgb[i] != frames[k - 1].rgb[i];
    EXPECT_GT(diff, 100u) << "frames " << k - 1 << " and " << k;
  }
  // the episode ran to its end after the last frame: objectives = evaluate() of the same policy
  const auto ev = pgmorl_sim::evaluate(policy_, "MO-Hopper-v2", 1, 3);
  const auto pos = r.out.find("objectives");
  ASSERT_NE(pos, std::string::npos) << r.out;
  std::istringstream line(r.out.substr(pos, r.out.find('\n', pos) - pos));
  std::string word;
  std::vector<double> printed;  // "objectives Running Speed=<v> Jumping Height=<v>"
  while (line >> word)
    if (word.find('=') != std::string::npos) printed.push_back(std::stod(word.substr(word.find('=') + 1)));
  ASSERT_EQ(printed.size(), 2u) << r.out;
  EXPECT_EQ(printed[0], ev.mean_objectives[0]);
  EXPECT_EQ(printed[1], ev.mean_objectives[1]);
  EXPECT_NE(r.out.find(std::to_string(ev.episode_lengths[0]) + " steps"), std::string::npos) << r.out;
}

TEST_F(RenderPolicy, GifAndMp4) {
  const std::string pol = " --problem MO-Hopper-v2 --policy " + (dir_ / "fresh.policy").string() + " --max-frames 5";
  ToolRun r = tool(pol + " --out " + (dir_ / "a.gif").string(), dir_ / "log");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(head(dir_ / "a.gif", 6), "GIF89a");
  r = tool(pol + " --out " + (dir_ / "a.mp4").string(), dir_ / "log");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(head(dir_ / "a.mp4", 8).substr(4), "ftyp");
  EXPECT_GT(fs::file_size(dir_ / "a.mp4"), 1000u);
}

TEST_F(RenderPolicy, BadInput) {
  ToolRun r = tool("--problem MO-Hopper-v2 --policy " + (dir_ / "missing.policy").string() + " --png-dir " + dir_.string(),
               dir_ / "log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("missing.policy"), std::string::npos) << r.out;
  r = tool("--problem MO-Hopper-v3 --policy " + (dir_ / "fresh.policy").string() + " --png-dir " + dir_.string(),
           dir_ / "log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("MO-Hopper-v3 has"), std::string::npos) << r.out;
  r = tool("--problem MO-Nope --policy " + (dir_ / "fresh.policy").string() + " --png-dir " + dir_.string(), dir_ / "log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("MO-Nope"), std::string::npos) << r.out;
  r = tool("--problem MO-Hopper-v2 --policy " + (dir_ / "fresh.policy").string() + " --out x.avi", dir_ / "log");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find(".mp4 or .gif"), std::string::npos) << r.out;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

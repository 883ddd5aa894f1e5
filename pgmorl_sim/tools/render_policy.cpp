// pgmorl_sim_render_policy: runs one deterministic episode of a saved policy (exactly as
// pgmorl_sim::evaluate does: env reset with --seed, Gaussian mean action, frozen obs statistics)
// and renders it headless with MuJoCo + EGL (Mesa surfaceless) from the model's "track" camera,
// which follows the torso. Frames go to ffmpeg (MP4 or GIF by the --out extension) and/or to PNG files.
//
//   pgmorl_sim_render_policy --problem MO-Hopper-v3 --policy p.policy --out hopper.mp4
//       [--seed 0] [--width 320] [--height 240] [--fps 30] [--max-frames N] [--png-dir DIR]
//
// Prints the episode's objectives and length. Exit status: 0 done, 2 bad input, 3 no EGL
// display/context could be created, 4 ffmpeg failed.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>
#include <png.h>
#include <signal.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/network.h"
#include "pgmorl/policy_state.h"
#include "pgmorl_sim/env.h"

namespace {

struct Options {
  std::string problem, policy, out, png_dir;
  uint64_t seed = 0;
  int width = 320, height = 240;
  double fps = 30.0;
  int max_frames = -1;  // -1: all frames of the episode
};

struct BadInput : std::runtime_error { using std::runtime_error::runtime_error; };
struct NoEgl : std::runtime_error { using std::runtime_error::runtime_error; };

void usage() {
  std::fprintf(stderr,
               "usage: pgmorl_sim_render_policy --problem NAME --policy FILE [--out X.mp4|X.gif] [--png-dir DIR]\n"
               "         [--seed S] [--width W] [--height H] [--fps F] [--max-frames N]\n");
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw BadInput("option " + a + " needs a value");
      return argv[++i];
    };
    auto number = [&](const std::string& v) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(x)) throw BadInput("option " + a + ": '" + v + "' is not a number");
      return x;
    };
    if (a == "--problem") o.problem = value();
    else if (a == "--policy") o.policy = value();
    else if (a == "--out") o.out = value();
    else if (a == "--png-dir") o.png_dir = value();
    else if (a == "--seed") { const double x = number(value()); if (x < 0) throw BadInput("--seed must be >= 0"); o.seed = static_cast<uint64_t>(x); }
    else if (a == "--width") o.width = static_cast<int>(number(value()));
    else if (a == "--height") o.height = static_cast<int>(number(value()));
    else if (a == "--fps") o.fps = number(value());
    else if (a == "--max-frames") o.max_frames = static_cast<int>(number(value()));
    else if (a == "-h" || a == "--help") { usage(); std::exit(0); }
    else throw BadInput("unknown option " + a);
  }
  if (o.problem.empty()) throw BadInput("--problem is required");
  if (o.policy.empty()) throw BadInput("--policy is required");
  if (o.width < 16 || o.width > 4096 || o.height < 16 || o.height > 4096)
    throw BadInput("--width/--height must be in 16..4096, got " + std::to_string(o.width) + "x" + std::to_string(o.height));
  if (o.width % 2 || o.height % 2) throw BadInput("--width and --height must be even (yuv420p video)");
  if (!(o.fps > 0.0 && o.fps <= 240.0)) throw BadInput("--fps must be in (0, 240]");
  if (o.max_frames < -1 || o.max_frames == 0) throw BadInput("--max-frames must be >= 1");
  if (!o.out.empty()) {
    const auto ext = o.out.size() > 4 ? o.out.substr(o.out.size() - 4) : std::string();
    if (ext != ".mp4" && ext != ".gif") throw BadInput("--out must end in .mp4 or .gif, got " + o.out);
  }
  if (o.out.empty() && o.png_dir.empty()) throw BadInput("give --out X.mp4|X.gif and/or --png-dir DIR");
  return o;
}

// Surfaceless Mesa EGL context with desktop OpenGL (the surfaceless driver needs EGL_PBUFFER_BIT in the config).
class EglContext {
 public:
  EglContext() {
    auto getDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!getDisplay) throw NoEgl("eglGetPlatformDisplayEXT is not available");
    dpy_ = getDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy_ == EGL_NO_DISPLAY || !eglInitialize(dpy_, &major, &minor))
      throw NoEgl("no EGL display (surfaceless Mesa platform; needs libegl-mesa0 and libgl1-mesa-dri)");
    const EGLint attrs[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
                            EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg;
    EGLint n = 0;
    if (!eglChooseConfig(dpy_, attrs, &cfg, 1, &n) || n < 1) throw NoEgl("no EGL config with RGBA8 + depth 24");
    if (!eglBindAPI(EGL_OPENGL_API)) throw NoEgl("eglBindAPI(EGL_OPENGL_API) failed");
    ctx_ = eglCreateContext(dpy_, cfg, EGL_NO_CONTEXT, nullptr);
    if (ctx_ == EGL_NO_CONTEXT) throw NoEgl("eglCreateContext failed");
    if (!eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) throw NoEgl("eglMakeCurrent failed");
  }
  ~EglContext() {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(dpy_, ctx_);
    eglTerminate(dpy_);
  }

 private:
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
};

void writePng(const std::string& path, const unsigned char* rgb, int w, int h) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw BadInput("cannot write " + path);
  png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(p);
  if (setjmp(png_jmpbuf(p))) {
    png_destroy_write_struct(&p, &info);
    std::fclose(f);
    throw std::runtime_error("libpng failed writing " + path);
  }
  png_init_io(p, f);
  png_set_compression_level(p, 1);
  png_set_IHDR(p, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(p, info);
  for (int y = 0; y < h; ++y) png_write_row(p, const_cast<png_bytep>(rgb + 3 * w * y));
  png_write_end(p, nullptr);
  png_destroy_write_struct(&p, &info);
  std::fclose(f);
}

int run(const Options& o) {
  const pgmorl_sim::ProblemInfo* info;
  try {
    info = &pgmorl_sim::problemInfo(o.problem);
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  pgmorl::PolicyState policy;
  try {
    policy = pgmorl::PolicyState::load(o.policy);
  } catch (const std::exception& e) {
    throw BadInput(std::string("cannot load policy: ") + e.what());
  }
  const pgmorl::NetShape& s = policy.shape;
  if (s.obs_dim != info->obs_dim || s.act_dim != info->act_dim || s.obj_dim != info->obj_dim)
    throw BadInput("policy " + o.policy + " has dims (obs " + std::to_string(s.obs_dim) + ", act " +
                   std::to_string(s.act_dim) + ", obj " + std::to_string(s.obj_dim) + ") but " + info->name +
                   " has (obs " + std::to_string(info->obs_dim) + ", act " + std::to_string(info->act_dim) +
                   ", obj " + std::to_string(info->obj_dim) + ")");

  EglContext egl;  // before any mjr_ call
  auto model = pgmorl_sim::loadModel(*info);
  // this tool's own copy of the model: the offscreen buffer size is a visual setting only
  mjModel* mm = const_cast<mjModel*>(model.get());
  mm->vis.global.offwidth = o.width;
  mm->vis.global.offheight = o.height;
  auto env = pgmorl_sim::makeEnv(info->name, model);

  mjvCamera cam;
  mjvOption opt;
  mjvScene scn;
  mjrContext con;
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjv_defaultScene(&scn);
  mjr_defaultContext(&con);
  const int camid = mj_name2id(mm, mjOBJ_CAMERA, "track");
  if (camid >= 0) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = camid;
  } else {
    cam.type = mjCAMERA_TRACKING;
    cam.trackbodyid = 1;
    cam.distance = 3.0;
  }
  mjv_makeScene(mm, &scn, 2000);
  mjr_makeContext(mm, &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  if (con.currentBuffer != mjFB_OFFSCREEN) throw NoEgl("MuJoCo could not bind its offscreen buffer");
  const mjrRect vp = {0, 0, o.width, o.height};
  std::vector<unsigned char> raw(3 * o.width * o.height), frame(raw.size());

  FILE* ff = nullptr;
  if (!o.out.empty()) {
    const bool gif = o.out.substr(o.out.size() - 4) == ".gif";
    char cmd[1024];
    std::snprintf(cmd, sizeof(cmd),
                  "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s %dx%d -r %.6g -i - %s '%s'",
                  o.width, o.height, o.fps,
                  gif ? "-vf \"split[a][b];[a]palettegen[p];[b][p]paletteuse\" -loop 0"
                      : "-c:v libx264 -pix_fmt yuv420p -crf 23 -movflags +faststart",
                  o.out.c_str());
    ff = popen(cmd, "w");
    if (!ff) throw std::runtime_error("cannot start ffmpeg (install it: scripts/install_deps.sh)");
  }

  std::vector<double> obs(info->obs_dim), rew(info->obj_dim), act(info->act_dim), sum(info->obj_dim, 0.0);
  std::vector<float> nobs(info->obs_dim), mean(info->act_dim);
  pgmorl::MlpCache cache;
  env->reset(o.seed, obs.data());
  int frames = 0, len = 0;
  double t = 0.0;
  auto render = [&]() {
    mjv_updateScene(mm, const_cast<mjData*>(env->data()), &opt, nullptr, &cam, mjCAT_ALL, &scn);
    mjr_render(vp, &scn, &con);
    mjr_readPixels(raw.data(), nullptr, vp, &con);
    for (int y = 0; y < o.height; ++y)  // OpenGL rows are bottom-up
      std::memcpy(&frame[3 * o.width * y], &raw[3 * o.width * (o.height - 1 - y)], 3 * o.width);
    if (!o.png_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof(name), "/frame_%05d.png", frames);
      writePng(o.png_dir + name, frame.data(), o.width, o.height);
    }
    if (ff && std::fwrite(frame.data(), 1, frame.size(), ff) != frame.size())
      throw std::runtime_error("writing to ffmpeg failed");
    ++frames;
  };
  // the reset state is frame 0 (reset ran mj_forward, so poses are set: pitfall R2)
  render();
  for (;;) {
    policy.obs_rms.normalize(obs.data(), nobs.data());
    pgmorl::GaussianActor::forwardMean(s, policy.actor.data(), nobs.data(), 1, mean.data(), cache);
    for (int d = 0; d < info->act_dim; ++d) act[d] = mean[d];
    const pgmorl_sim::StepResult r = env->step(act.data(), obs.data(), rew.data());
    ++len;
    t += info->dt;
    for (int j = 0; j < info->obj_dim; ++j) sum[j] += rew[j];
    if ((o.max_frames < 0 || frames < o.max_frames) && t + 1e-9 >= frames / o.fps) render();
    if (r.terminated || r.truncated || r.unstable || env->episodeStep() >= info->horizon) break;
  }
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  int rc = 0;
  if (ff && pclose(ff) != 0) {
    std::fprintf(stderr, "render_policy: ffmpeg failed writing %s\n", o.out.c_str());
    rc = 4;
  }
  std::printf("problem %s seed %llu: %d steps, %d frames%s%s\n", info->name.c_str(),
              static_cast<unsigned long long>(o.seed), len, frames, o.out.empty() ? "" : " -> ", o.out.c_str());
  std::printf("objectives");
  for (int j = 0; j < info->obj_dim; ++j) std::printf(" %s=%.17g", info->objective_names[j].c_str(), sum[j]);
  std::printf("\n");
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  signal(SIGPIPE, SIG_IGN);  // a failed ffmpeg makes fwrite fail instead of killing us
  try {
    return run(parse(argc, argv));
  } catch (const BadInput& e) {
    std::fprintf(stderr, "render_policy: %s\n", e.what());
    usage();
    return 2;
  } catch (const NoEgl& e) {
    std::fprintf(stderr, "render_policy: cannot render headless: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_policy: %s\n", e.what());
    return 1;
  }
}

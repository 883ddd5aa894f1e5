/* MO-Humanoid-v2 physics step for the PyTorch learning comparison (bench_parity).
 *
 * A second implementation of the problem, independent of pgmorl_sim: it reads the same MJCF file
 * and computes the observation, the two objectives and the termination the way gym's Humanoid
 * does under mujoco-py (docs/PROBLEMS.md, MO-Humanoid-v2). Python (mo_humanoid.py) calls it through
 * ctypes, one env step per call, so the per-step Python work stays that of a gym env.
 *
 * Observation (376): qpos[2:], qvel, cinert, cvel, qfrc_actuator, cfrc_ext. mj_step does not fill
 * cfrc_ext (no mj_rnePostConstraint without force sensors), so those entries are what the data holds.
 * Speed: the mass-weighted mean of the bodies' centres of mass (xipos), x component, before and after.
 * Energy: from the control clamped to ctrlrange, what MuJoCo 2.0 left in data.ctrl after a step.
 */
#include <mujoco/mujoco.h>
#include <stdlib.h>

typedef struct {
  mjModel* m;
  mjData* d;
  double total_mass;
} Humanoid;

static double com_x(const Humanoid* h) {
  double s = 0.0;
  for (int b = 0; b < h->m->nbody; ++b) s += h->m->body_mass[b] * h->d->xipos[3 * b];
  return s / h->total_mass;
}

void* hum_new(const char* xml, char* err, int err_len) {
  mjModel* m = mj_loadXML(xml, NULL, err, err_len);
  if (!m) return NULL;
  Humanoid* h = (Humanoid*)calloc(1, sizeof(Humanoid));
  h->m = m;
  h->d = mj_makeData(m);
  for (int b = 0; b < m->nbody; ++b) h->total_mass += m->body_mass[b];
  return h;
}

void hum_free(void* p) {
  Humanoid* h = (Humanoid*)p;
  if (!h) return;
  mj_deleteData(h->d);
  mj_deleteModel(h->m);
  free(h);
}

/* nq, nv, nu, nbody, obs_dim; dt = timestep * frame_skip is computed in Python from timestep. */
void hum_dims(void* p, int* out, double* timestep) {
  const Humanoid* h = (const Humanoid*)p;
  out[0] = h->m->nq;
  out[1] = h->m->nv;
  out[2] = h->m->nu;
  out[3] = h->m->nbody;
  out[4] = (h->m->nq - 2) + h->m->nv + 10 * h->m->nbody + 6 * h->m->nbody + h->m->nv + 6 * h->m->nbody;
  *timestep = h->m->opt.timestep;
}

void hum_ctrlrange(void* p, double* lo, double* hi) {
  const Humanoid* h = (const Humanoid*)p;
  for (int i = 0; i < h->m->nu; ++i) {
    lo[i] = h->m->actuator_ctrlrange[2 * i];
    hi[i] = h->m->actuator_ctrlrange[2 * i + 1];
  }
}

/* The state mj_makeData starts from: gym's init_qpos / init_qvel. */
void hum_initial_state(void* p, double* qpos, double* qvel) {
  const Humanoid* h = (const Humanoid*)p;
  for (int i = 0; i < h->m->nq; ++i) qpos[i] = h->m->qpos0[i];
  for (int i = 0; i < h->m->nv; ++i) qvel[i] = 0.0;
}

static void write_obs(const Humanoid* h, double* obs) {
  const mjModel* m = h->m;
  const mjData* d = h->d;
  int k = 0;
  for (int i = 2; i < m->nq; ++i) obs[k++] = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) obs[k++] = d->qvel[i];
  for (int i = 0; i < 10 * m->nbody; ++i) obs[k++] = d->cinert[i];
  for (int i = 0; i < 6 * m->nbody; ++i) obs[k++] = d->cvel[i];
  for (int i = 0; i < m->nv; ++i) obs[k++] = d->qfrc_actuator[i];
  for (int i = 0; i < 6 * m->nbody; ++i) obs[k++] = d->cfrc_ext[i];
}

/* gym's reset: mj_resetData, then set_state(qpos, qvel) = write the state and mj_forward. */
void hum_reset(void* p, const double* qpos, const double* qvel, double* obs) {
  Humanoid* h = (Humanoid*)p;
  mj_resetData(h->m, h->d);
  for (int i = 0; i < h->m->nq; ++i) h->d->qpos[i] = qpos[i];
  for (int i = 0; i < h->m->nv; ++i) h->d->qvel[i] = qvel[i];
  mj_forward(h->m, h->d);
  write_obs(h, obs);
}

/* One env step: ctrl = action as given, frame_skip mj_step calls. Returns 1 when terminated. */
int hum_step(void* p, const double* action, int frame_skip, double* obs, double* obj) {
  Humanoid* h = (Humanoid*)p;
  const mjModel* m = h->m;
  mjData* d = h->d;
  const double before = com_x(h);
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = action[i];
  for (int f = 0; f < frame_skip; ++f) mj_step(m, d);
  const double after = com_x(h);
  double sq = 0.0;
  for (int i = 0; i < m->nu; ++i) {
    double c = action[i];
    const double lo = m->actuator_ctrlrange[2 * i], hi = m->actuator_ctrlrange[2 * i + 1];
    if (c < lo) c = lo;
    if (c > hi) c = hi;
    sq += c * c;
  }
  const double dt = m->opt.timestep * frame_skip;
  obj[0] = 1.25 * (after - before) / dt + 3.0;
  obj[1] = 3.0 - 4.0 * sq + 3.0;
  write_obs(h, obs);
  return (d->qpos[2] < 1.0 || d->qpos[2] > 2.0) ? 1 : 0;
}

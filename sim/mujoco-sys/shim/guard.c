/* Error guard for MuJoCo 2.2.2.
 *
 * MuJoCo's default error handler prints "Press Enter to exit", writes MUJOCO_LOG.TXT into the
 * working directory and calls exit(). A user handler that simply returns lets MuJoCo carry on in a
 * state it never planned for. So every call that can raise mju_error goes through a wrapper below
 * that sets a jump point; the handler records the message and jumps back to it. The jump never
 * crosses a Rust frame: the wrappers are called from Rust and only C (and MuJoCo) frames lie
 * between the setjmp and the longjmp.
 *
 * All state is thread-local, so simulations on different threads do not see each other's errors.
 */
#define GL_GLEXT_PROTOTYPES
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <mujoco/mujoco.h>

#include <GL/gl.h>

#include "planes.h"

static _Thread_local jmp_buf *vf_jump = NULL;
static _Thread_local char vf_error[1024];
static _Thread_local char vf_warning[1024];
static _Thread_local unsigned long vf_warning_count = 0;

static void vf_error_handler(const char *msg) {
  snprintf(vf_error, sizeof vf_error, "%s", msg ? msg : "(no message)");
  if (vf_jump) {
    longjmp(*vf_jump, 1);
  }
  /* Outside a guarded call: record only. Every MuJoCo call that can raise an error is guarded. */
}

static void vf_warning_handler(const char *msg) {
  snprintf(vf_warning, sizeof vf_warning, "%s", msg ? msg : "(no message)");
  vf_warning_count++;
}

void vf_install_handlers(void) {
  mju_user_error = vf_error_handler;
  mju_user_warning = vf_warning_handler;
}

const char *vf_last_error(void) { return vf_error; }
const char *vf_last_warning(void) { return vf_warning; }
unsigned long vf_warning_counter(void) { return vf_warning_count; }

#define VF_GUARD_BEGIN                       \
  jmp_buf here;                              \
  jmp_buf *outer = vf_jump;                  \
  vf_error[0] = '\0';                        \
  if (setjmp(here) != 0) {                   \
    vf_jump = outer;                         \
    return 1;                                \
  }                                          \
  vf_jump = &here;

#define VF_GUARD_END \
  vf_jump = outer;   \
  return 0;

/* Returns 0 and sets *out on success; 1 when mju_error fired; 2 when the parser reported an error
 * in err (then *out is NULL). */
int vf_load_xml(const char *file, char *err, int err_size, mjModel **out) {
  *out = NULL;
  VF_GUARD_BEGIN
  *out = mj_loadXML(file, NULL, err, err_size);
  vf_jump = outer;
  return *out ? 0 : 2;
}

int vf_make_data(const mjModel *m, mjData **out) {
  *out = NULL;
  VF_GUARD_BEGIN
  *out = mj_makeData(m);
  VF_GUARD_END
}

int vf_step1(const mjModel *m, mjData *d) {
  VF_GUARD_BEGIN
  mj_step1(m, d);
  VF_GUARD_END
}

int vf_step2(const mjModel *m, mjData *d) {
  VF_GUARD_BEGIN
  mj_step2(m, d);
  VF_GUARD_END
}

int vf_make_context(const mjModel *m, mjrContext *con, int font_scale) {
  VF_GUARD_BEGIN
  mjr_makeContext(m, con, font_scale);
  mjr_setBuffer(mjFB_OFFSCREEN, con);
  VF_GUARD_END
}

/* Reads the offscreen viewport as RGBA (4 bytes per pixel), which Mesa copies from its RGBA8
 * colour buffer as it is, where mjr_readPixels' RGB makes it drop the alpha byte of every pixel
 * in a scalar loop: the same R, G, B bytes. Only without multisampling (MuJoCo's resolve blit is
 * not repeated here): returns 0 when it read nothing. Depth as mjr_readPixels reads it. */
static int read_rgba(mjrRect viewport, const mjrContext *con, unsigned char *rgba, float *depth) {
  if (con->offSamples) {
    return 0;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, con->offFBO);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(viewport.left, viewport.bottom, viewport.width, viewport.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  if (depth) {
    glReadPixels(viewport.left, viewport.bottom, viewport.width, viewport.height, GL_DEPTH_COMPONENT, GL_FLOAT, depth);
  }
  mjr_restoreBuffer(con);
  return 1;
}

/* Updates the abstract scene scn from (m, d) for camera cam. */
int vf_update_scene(const mjModel *m, mjData *d, const mjvOption *opt, mjvCamera *cam, mjvScene *scn) {
  VF_GUARD_BEGIN
  mjv_updateScene(m, d, opt, NULL, cam, mjCAT_ALL, scn);
  VF_GUARD_END
}

/* Renders the abstract scene scn offscreen and reads back the viewport; it reads neither the
 * model nor the data, so the simulation may step meanwhile. With planes (planes.c), the planes
 * are drawn from lists holding only the quads the camera may see and the model geoms wholly out
 * of view are left out; NULL draws MuJoCo's own lists and every geom. The colour comes back as
 * RGBA into rgba when it is not NULL and the context has no multisampling (*rgba_read = 1),
 * else as RGB into rgb; rgb or depth may be NULL. */
static int draw_guarded(mjvScene *scn, mjrContext *con, vf_planes *planes, int width, int height, unsigned char *rgb,
                        unsigned char *rgba, int *rgba_read, float *depth) {
  VF_GUARD_BEGIN
  mjrRect viewport = {0, 0, width, height};
  if (planes && !scn->enabletransform) {
    if (vf_cull(planes, scn, width, height)) {
      mju_error("no memory for the geoms in view");
    }
    con->basePlane = vf_planes_base(planes);
  }
  mjr_setBuffer(mjFB_OFFSCREEN, con);
  mjr_render(viewport, scn, con);
  *rgba_read = rgba ? read_rgba(viewport, con, rgba, depth) : 0;
  if (!*rgba_read) {
    mjr_readPixels(rgb, depth, viewport, con);
  }
  VF_GUARD_END
}

int vf_draw_scene(mjvScene *scn, mjrContext *con, vf_planes *planes, int width, int height, unsigned char *rgb,
                  unsigned char *rgba, int *rgba_read, float *depth) {
  /* MuJoCo's own plane lists are the context's again after every render, failed or not (its
   * mjr_freeContext deletes the range basePlane points at). */
  unsigned mujoco_planes = con->basePlane;
  /* And the scene its own geoms (vf_cull points it at a copy of those in view). */
  mjvGeom *geoms = scn->geoms;
  int ngeom = scn->ngeom;
  int rc = draw_guarded(scn, con, planes, width, height, rgb, rgba, rgba_read, depth);
  con->basePlane = mujoco_planes;
  scn->geoms = geoms;
  scn->ngeom = ngeom;
  return rc;
}

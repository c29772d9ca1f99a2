/* See shim.h. The error handler longjmps back into the guarded call that is running on
 * the same thread. Only calls into MuJoCo's C engine are guarded, so only C frames lie
 * between setjmp and longjmp; the XML loader (C++, with locks) is never guarded. */
#include "shim.h"

#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static _Thread_local jmp_buf* gm_jump = NULL;
static _Thread_local char gm_error_msg[1024];

static void gm_copy(char* dst, int dst_sz, const char* src) {
  if (dst == NULL || dst_sz <= 0) return;
  strncpy(dst, src ? src : "", (size_t)dst_sz - 1);
  dst[dst_sz - 1] = '\0';
}

static void gm_error_handler(const char* msg) {
  gm_copy(gm_error_msg, (int)sizeof gm_error_msg, msg);
  if (gm_jump != NULL) longjmp(*gm_jump, 1);
  /* Not inside a guarded call: MuJoCo cannot continue, so say why before stopping. */
  fprintf(stderr, "gaitmap: fatal MuJoCo error outside a guarded call: %s\n", msg);
  abort();
}

/* Warnings are counted in each mjData (mjData.warning), which is what gaitmap reads; the
 * handler only keeps MuJoCo from printing them and appending them to MUJOCO_LOG.TXT. */
static void gm_warning_handler(const char* msg) { (void)msg; }

void gm_install_handlers(void) {
  mju_user_error = gm_error_handler;
  mju_user_warning = gm_warning_handler;
}

#define GM_GUARD_BEGIN(err, err_sz)                 \
  jmp_buf gm_buf;                                   \
  jmp_buf* gm_prev = gm_jump;                       \
  if (setjmp(gm_buf) != 0) {                        \
    gm_jump = gm_prev;                              \
    gm_copy(err, err_sz, gm_error_msg);             \
    return 1;                                       \
  }                                                 \
  gm_jump = &gm_buf;

/* The same, running `on_error` (a statement) before returning from the longjmp. */
#define GM_GUARD_BEGIN_COUNTED(err, err_sz, on_error) \
  jmp_buf gm_buf;                                     \
  jmp_buf* gm_prev = gm_jump;                         \
  if (setjmp(gm_buf) != 0) {                          \
    gm_jump = gm_prev;                                \
    gm_copy(err, err_sz, gm_error_msg);               \
    on_error;                                         \
    return 1;                                         \
  }                                                   \
  gm_jump = &gm_buf;

#define GM_GUARD_END() gm_jump = gm_prev;

int gm_load_xml(const char* name, const char* xml, int xml_len, mjModel** out,
                char* err, int err_sz) {
  /* Not guarded: mj_loadXML is C++ that reports its errors in err and holds a lock a
   * longjmp would skip. An mju_error inside it (out of memory) ends the process with a
   * message (gm_error_handler outside a guard). */
  mjVFS* vfs = NULL;
  *out = NULL;
  gm_copy(err, err_sz, "");
  if (xml != NULL) {
    vfs = (mjVFS*)malloc(sizeof(mjVFS));
    if (vfs == NULL) {
      gm_copy(err, err_sz, "out of memory allocating the virtual file system");
      return 1;
    }
    mj_defaultVFS(vfs);
    if (mj_makeEmptyFileVFS(vfs, name, xml_len) != 0) {
      mj_deleteVFS(vfs);
      free(vfs);
      gm_copy(err, err_sz, "could not create the model's entry in MuJoCo's virtual file system");
      return 1;
    }
    int idx = mj_findFileVFS(vfs, name);
    memcpy(vfs->filedata[idx], xml, (size_t)xml_len);
  }
  *out = mj_loadXML(name, vfs, err, err_sz);
  if (vfs != NULL) {
    mj_deleteVFS(vfs);
    free(vfs);
  }
  return *out == NULL ? 1 : 0;
}

int gm_make_data(const mjModel* m, mjData** out, char* err, int err_sz) {
  *out = NULL;
  GM_GUARD_BEGIN(err, err_sz)
  *out = mj_makeData(m);
  GM_GUARD_END()
  if (*out == NULL) {
    gm_copy(err, err_sz, "mj_makeData returned NULL (out of memory?)");
    return 1;
  }
  return 0;
}

int gm_step(const mjModel* m, mjData* d, int nstep, int* done, char* err, int err_sz) {
  /* volatile: read after a longjmp back into this frame. */
  volatile int i = 0;
  volatile const int n = nstep;
  *done = 0;
  GM_GUARD_BEGIN_COUNTED(err, err_sz, *done = i)
  for (i = 0; i < n; i++) mj_step(m, d);
  GM_GUARD_END()
  *done = n;
  return 0;
}

int gm_forward(const mjModel* m, mjData* d, char* err, int err_sz) {
  GM_GUARD_BEGIN(err, err_sz)
  mj_forward(m, d);
  GM_GUARD_END()
  return 0;
}

int gm_reset(const mjModel* m, mjData* d, char* err, int err_sz) {
  GM_GUARD_BEGIN(err, err_sz)
  mj_resetData(m, d);
  GM_GUARD_END()
  return 0;
}

int gm_make_render_context(const mjModel* m, mjrContext* con, int width, int height,
                           int samples, int shadowsize, int fontscale, char* err,
                           int err_sz) {
  /* volatile: read after a longjmp back into this frame. */
  mjModel* volatile copy = NULL;
  gm_copy(err, err_sz, "");
  jmp_buf gm_buf;
  jmp_buf* gm_prev = gm_jump;
  if (setjmp(gm_buf) != 0) {
    gm_jump = gm_prev;
    gm_copy(err, err_sz, gm_error_msg);
    if (copy != NULL) mj_deleteModel(copy);
    return 1;
  }
  gm_jump = &gm_buf;
  copy = mj_copyModel(NULL, m);
  copy->vis.global.offwidth = width;
  copy->vis.global.offheight = height;
  copy->vis.quality.offsamples = samples;
  copy->vis.quality.shadowsize = shadowsize;
  mjr_makeContext(copy, con, fontscale);
  mjr_setBuffer(mjFB_OFFSCREEN, con);
  gm_jump = gm_prev;
  mj_deleteModel(copy);
  if (con->currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(con);
    gm_copy(err, err_sz, "the offscreen framebuffer is not available");
    return 1;
  }
  return 0;
}

int gm_free_render_context(mjrContext* con, char* err, int err_sz) {
  GM_GUARD_BEGIN(err, err_sz)
  mjr_freeContext(con);
  GM_GUARD_END()
  return 0;
}

int gm_make_scene(const mjModel* m, mjvScene* scn, int maxgeom, char* err, int err_sz) {
  GM_GUARD_BEGIN(err, err_sz)
  mjv_makeScene(m, scn, maxgeom);
  GM_GUARD_END()
  return 0;
}

int gm_update_scene(const mjModel* m, mjData* d, const mjvOption* opt, mjvCamera* cam,
                    mjvScene* scn, char* err, int err_sz) {
  GM_GUARD_BEGIN(err, err_sz)
  mjv_updateScene(m, d, opt, NULL, cam, mjCAT_ALL, scn);
  GM_GUARD_END()
  return 0;
}

int gm_render_offscreen(mjvScene* scn, const mjrContext* con, int width, int height,
                        const char* overlay, unsigned char* rgb, char* err, int err_sz) {
  mjrRect viewport = {0, 0, width, height};
  GM_GUARD_BEGIN(err, err_sz)
  mjr_render(viewport, scn, con);
  if (overlay != NULL && overlay[0] != '\0') {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay, NULL, con);
  }
  mjr_readPixels(rgb, NULL, viewport, con);
  GM_GUARD_END()
  int gl_error = mjr_getError();
  if (gl_error != 0) {
    char msg[64];
    snprintf(msg, sizeof msg, "OpenGL error 0x%x while rendering", gl_error);
    gm_copy(err, err_sz, msg);
    return 1;
  }
  return 0;
}

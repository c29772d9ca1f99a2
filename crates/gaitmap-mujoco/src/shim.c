/* See shim.h. The error handler longjmps back into the guarded call that is running on
 * the same thread. Only calls into MuJoCo's C engine are guarded, so only C frames lie
 * between setjmp and longjmp; the XML loader (C++, with locks) is never guarded: it
 * turns mju_error into its own error text while it compiles, and compile.cc stops the C++
 * exceptions it can throw. Every allocation MuJoCo makes goes through gm_malloc, which
 * refuses blocks beyond GM_MAX_ALLOC_BYTES, so a model that asks for tens of GB gets
 * MuJoCo's "Could not allocate memory" error instead of the machine's memory. */
#include "shim.h"
#include "compat.h"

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

/* MuJoCo's own allocator, bounded: 64-byte aligned, the size padded to a multiple of 64
 * (engine_util_errmem.c, mju_malloc), NULL beyond the bound (mju_malloc then raises
 * mju_error). Freed by free(), as aligned_alloc's memory is. */
static void* gm_malloc(size_t size) {
  if (size > GM_MAX_ALLOC_BYTES) return NULL;
  if (size % 64 != 0) size += 64 - size % 64;
  return aligned_alloc(64, size == 0 ? 64 : size);
}

static void gm_free(void* ptr) { free(ptr); }

void gm_install_handlers(void) {
  mju_user_error = gm_error_handler;
  mju_user_warning = gm_warning_handler;
  mju_user_malloc = gm_malloc;
  mju_user_free = gm_free;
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
  /* volatile: read after a longjmp back into this frame. */
  mjVFS* volatile vfs = NULL;
  *out = NULL;
  gm_copy(err, err_sz, "");
  if (xml != NULL) {
    if (xml_len <= 0) {
      gm_copy(err, err_sz, "the document is empty");
      return 1;
    }
    vfs = (mjVFS*)malloc(sizeof(mjVFS));
    if (vfs == NULL) {
      gm_copy(err, err_sz, "out of memory allocating the virtual file system");
      return 1;
    }
    mj_defaultVFS(vfs);
    /* Guarded: the VFS (C) raises mju_error on a name or size it cannot take. */
    jmp_buf gm_buf;
    jmp_buf* gm_prev = gm_jump;
    if (setjmp(gm_buf) != 0) {
      gm_jump = gm_prev;
      gm_copy(err, err_sz, gm_error_msg);
      mj_deleteVFS(vfs);
      free(vfs);
      return 1;
    }
    gm_jump = &gm_buf;
    int made = gm_vfs_add_buffer(vfs, name, xml, xml_len);
    gm_jump = gm_prev;
    if (made != 0) {
      mj_deleteVFS(vfs);
      free(vfs);
      gm_copy(err, err_sz, "could not create the model's entry in MuJoCo's virtual file system");
      return 1;
    }
  }
  int rc = gm_compile_xml(name, vfs, out, err, err_sz);
  if (vfs != NULL) {
    mj_deleteVFS(vfs);
    free(vfs);
  }
  return rc;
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

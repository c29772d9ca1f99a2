/* C side of gaitmap's MuJoCo layer: every MuJoCo call that can raise a fatal error
 * (mju_error) goes through one of these functions, which return non-zero with MuJoCo's
 * message instead of letting the default handler wait on stdin and exit. */
#ifndef GAITMAP_SHIM_H
#define GAITMAP_SHIM_H
#include <mujoco/mujoco.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The largest block MuJoCo may allocate at once (model, data, stack): 1 GiB. */
#define GM_MAX_ALLOC_BYTES ((size_t)1 << 30)

/* Installs the error and warning handlers and the bounded allocator; idempotent, call
 * before anything else (memory MuJoCo allocated before would be freed by another
 * allocator). */
void gm_install_handlers(void);

/* Loads a model from an XML string (name is used in messages and for the VFS entry) or,
 * when xml is NULL, from the file at name. On failure *out is NULL and err holds the
 * message. On success err holds the compiler's warning, if any ("" otherwise). An empty
 * document is refused; the VFS calls are guarded; the loader itself is called through
 * gm_compile_xml. */
int gm_load_xml(const char* name, const char* xml, int xml_len, mjModel** out,
                char* err, int err_sz);
/* mj_loadXML (C++, see compile.cc), with every C++ exception it lets out (std::bad_alloc
 * from the compiler's containers) caught and turned into err: none unwinds into Rust. */
int gm_compile_xml(const char* name, const mjVFS* vfs, mjModel** out, char* err,
                   int err_sz);
int gm_make_data(const mjModel* m, mjData** out, char* err, int err_sz);
/* Takes nstep steps; *done is how many completed (fewer after an error). */
int gm_step(const mjModel* m, mjData* d, int nstep, int* done, char* err, int err_sz);
int gm_forward(const mjModel* m, mjData* d, char* err, int err_sz);
int gm_reset(const mjModel* m, mjData* d, char* err, int err_sz);

/* Renderer (mjv_/mjr_), called with an OpenGL context current on this thread. */
/* mjr_makeContext on a copy of m whose offscreen buffer is width x height with `samples`
 * multisamples and whose shadow map is shadowsize square, with fonts at fontscale %,
 * then selects the offscreen buffer. The context needs no model after this. */
int gm_make_render_context(const mjModel* m, mjrContext* con, int width, int height,
                           int samples, int shadowsize, int fontscale, char* err,
                           int err_sz);
int gm_free_render_context(mjrContext* con, char* err, int err_sz);
int gm_make_scene(const mjModel* m, mjvScene* scn, int maxgeom, char* err, int err_sz);
int gm_update_scene(const mjModel* m, mjData* d, const mjvOption* opt, mjvCamera* cam,
                    mjvScene* scn, char* err, int err_sz);
/* Renders scn into the offscreen buffer at width x height, draws `overlay` (may be NULL)
 * in the top-left corner, and reads the pixels back (RGB, bottom row first). */
int gm_render_offscreen(mjvScene* scn, const mjrContext* con, int width, int height,
                        const char* overlay, unsigned char* rgb, char* err, int err_sz);
#ifdef __cplusplus
}
#endif
#endif

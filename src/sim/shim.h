/* C side of gaitmap's MuJoCo layer: every MuJoCo call that can raise a fatal error
 * (mju_error) goes through one of these functions, which return non-zero with MuJoCo's
 * message instead of letting the default handler wait on stdin and exit. */
#ifndef GAITMAP_SHIM_H
#define GAITMAP_SHIM_H
#include <mujoco/mujoco.h>

/* Installs the error and warning handlers; idempotent, call before anything else. */
void gm_install_handlers(void);

/* Loads a model from an XML string (name is used in messages and for the VFS entry) or,
 * when xml is NULL, from the file at name. On failure *out is NULL and err holds the
 * message. On success err holds the compiler's warning, if any ("" otherwise). Not
 * guarded (see shim.c): the loader reports its errors in err. */
int gm_load_xml(const char* name, const char* xml, int xml_len, mjModel** out,
                char* err, int err_sz);
int gm_make_data(const mjModel* m, mjData** out, char* err, int err_sz);
/* Takes nstep steps; *done is how many completed (fewer after an error). */
int gm_step(const mjModel* m, mjData* d, int nstep, int* done, char* err, int err_sz);
int gm_forward(const mjModel* m, mjData* d, char* err, int err_sz);
int gm_reset(const mjModel* m, mjData* d, char* err, int err_sz);
#endif

/* The C-side differences between the MuJoCo versions gaitmap builds against (Debian's
 * 2.2 and >= 3 from the PyPI wheel), one function per difference, each with its version.
 * The Rust side's are in engine.rs. Included by shim.c only. */
#ifndef GAITMAP_COMPAT_H
#define GAITMAP_COMPAT_H
#include <string.h>

#include <mujoco/mujoco.h>

/* Puts a copy of `data` into the virtual file system under `name`; 0 on success.
 * MuJoCo 2.x-3.1 exposes the VFS's arrays: an empty file is made, then filled in place.
 * From 3.1.2 mj_addBufferVFS copies a buffer in one call (and 3.2 made mjVFS opaque, so
 * the arrays are gone). Either may raise mju_error: call it guarded. */
static int gm_vfs_add_buffer(mjVFS* vfs, const char* name, const char* data, int len) {
#if mjVERSION_HEADER >= 312
  return mj_addBufferVFS(vfs, name, data, len);
#else
  int made = mj_makeEmptyFileVFS(vfs, name, len);
  if (made != 0) return made;
  memcpy(vfs->filedata[mj_findFileVFS(vfs, name)], data, (size_t)len);
  return 0;
#endif
}

#endif

/* Planes drawn only where the camera can see them (planes.c). */
#ifndef VF_PLANES_H
#define VF_PLANES_H
#include <mujoco/mujoco.h>

typedef struct vf_planes vf_planes;

/* Builds the grid of every finite plane of m and a range of display lists for the context con,
 * which must be current. NULL when out of memory or lists. */
vf_planes *vf_make_planes(const mjModel *m, const mjrContext *con);

/* Frees the lists (the context that made them current) and the grids. NULL is ignored. */
void vf_free_planes(vf_planes *p);

/* The first of the lists that stand in for the context's basePlane during a render. */
unsigned vf_planes_base(const vf_planes *p);

/* Quads in the planes' lists after the last vf_cull. */
int vf_planes_drawn_quads(const vf_planes *p);

/* Leaves out of the next render what the camera of scn cannot see in a width × height viewport,
 * with one frustum for both: recompiles the list of every tiled plane in scn with the quads it
 * may see, and points scn at a copy of its geoms without the model geoms whose bounding spheres
 * lie outside the frustum, in their order (the caller restores scn->geoms and scn->ngeom).
 * 0, or 1 when out of memory for that copy (then scn is unchanged). */
int vf_cull(vf_planes *p, mjvScene *scn, int width, int height);

/* Model geoms the last vf_cull left out. */
int vf_geoms_left_out(const vf_planes *p);
#endif

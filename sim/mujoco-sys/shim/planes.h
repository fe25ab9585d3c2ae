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

/* Recompiles the list of every tiled plane in scn with the quads the camera of scn may see in a
 * width × height viewport. */
void vf_cull_planes(vf_planes *p, const mjvScene *scn, int width, int height);

/* The first of the lists that stand in for the context's basePlane during a render. */
unsigned vf_planes_base(const vf_planes *p);

/* Quads in the planes' lists after the last vf_cull_planes. */
int vf_planes_drawn_quads(const vf_planes *p);

/* Points scn at a copy of its geoms without the model geoms the camera of scn cannot see in a
 * width × height viewport (their bounding spheres outside the frustum), in their order; the
 * caller restores scn->geoms and scn->ngeom. 0, or 1 when out of memory (scn unchanged). */
int vf_cull_geoms(vf_planes *p, mjvScene *scn, int width, int height);

/* Model geoms the last vf_cull_geoms left out. */
int vf_geoms_left_out(const vf_planes *p);
#endif

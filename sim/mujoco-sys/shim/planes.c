/* What the camera cannot see, left out of a render: the quads of planes (below) and the geoms
 * whose bounding sphere lies outside the frustum (cull_geoms, at the end); vf_cull does both.
 *
 * Planes drawn only where the camera can see them, with the vertices MuJoCo 2.2.2 draws.
 *
 * MuJoCo draws a finite plane as one display list of quads: cells of side 2·s with
 * s = max(size[2], size[k]/(mjMAXPLANEGRID − 2)), an even number n_k = floor(size[k]/s) of them
 * (rounded down to even) centred on the plane, and a padding strip of width
 * size[k] − n_k·s at each end, so the grid lines along axis k are
 *   −size[k],  −size[k] + pad + 2s·j  (j = 0 … n_k),  size[k].
 * The study's table (3 m × 5 m, s = 1 cm) is 30 400 quads, all transformed by the software
 * rasteriser on every frame although the in-hand camera sees a few hundred of them.
 *
 * Here the same grid lines are computed with the same double arithmetic and grouped in tiles of
 * TILE × TILE cells. Before each render, a plane's list is recompiled with the quads of the
 * tiles that are not entirely outside one side of the camera's frustum (widened a little), so
 * the quads drawn are MuJoCo's own, vertex for vertex, and the quads left out would have left no
 * fragment: the image is the same, bit for bit (tested against MuJoCo's own lists). The lists
 * are ours (a range of nplane + 1, like MuJoCo's); during a render the context's basePlane
 * points at them, and MuJoCo's own stay untouched. Infinite planes keep MuJoCo's list. */
#include <math.h>
#include <stdlib.h>
#include <GL/gl.h>
#include <mujoco/mujoco.h>

#include "planes.h"

#define TILE 4

typedef struct {
  int n[2];         /* cells along x and y */
  double *line[2];  /* n[k] + 1 grid lines along axis k; NULL for an infinite plane, which keeps
                       MuJoCo's own list */
} vf_plane;

struct vf_planes {
  int nplane;
  unsigned base;     /* our lists: base + 0 → MuJoCo's default list, base + 1 + k → plane k */
  vf_plane *plane;
  int drawn_quads;   /* quads in the lists of the last render (for tests and benchmarks) */
  mjvGeom *kept;     /* the geoms drawn by the last render (vf_cull), in the scene's order */
  int kept_capacity;
  int geoms_left_out; /* model geoms left out of the last render */
};

/* The grid lines of one finite axis, as MuJoCo's context builder lays them out. */
static int grid_lines(double size, double spacing, double **out) {
  double s = mju_max(spacing, size / (mjMAXPLANEGRID - 2));
  int n = (int)mju_floor(size / mju_max(mjMINVAL, s));
  n -= n % 2;
  double pad = size - n * s;
  int cells = n + 2;
  double *line = malloc(sizeof(double) * (cells + 1));
  if (!line) {
    return -1;
  }
  for (int c = 0; c < cells; c++) {
    double left, right;
    if (c == 0) {
      left = -size;
      right = left + pad;
    } else {
      left = -size + pad + (c - 1) * s * 2;
      right = left + (c == cells - 1 ? pad : s * 2);
    }
    line[c] = left;
    line[c + 1] = mjMAX(left, right);
  }
  *out = line;
  return cells;
}

void vf_free_planes(vf_planes *p) {
  if (!p) {
    return;
  }
  if (p->base) {
    glDeleteLists(p->base, p->nplane + 1);
  }
  for (int k = 0; k < p->nplane; k++) {
    free(p->plane[k].line[0]);
    free(p->plane[k].line[1]);
  }
  free(p->plane);
  free(p->kept);
  free(p);
}

vf_planes *vf_make_planes(const mjModel *m, const mjrContext *con) {
  vf_planes *p = calloc(1, sizeof *p);
  if (!p) {
    return NULL;
  }
  for (int i = 0; i < m->ngeom; i++) {
    p->nplane += m->geom_type[i] == mjGEOM_PLANE;
  }
  p->plane = calloc(p->nplane > 0 ? p->nplane : 1, sizeof *p->plane);
  if (!p->plane) {
    free(p);
    return NULL;
  }
  for (int i = 0, k = 0; i < m->ngeom; i++) {
    if (m->geom_type[i] != mjGEOM_PLANE) {
      continue;
    }
    const mjtNum *size = m->geom_size + 3 * i;
    vf_plane *pl = p->plane + k++;
    if (size[0] > 0 && size[1] > 0) {
      for (int a = 0; a < 2; a++) {
        pl->n[a] = grid_lines(size[a], size[2], &pl->line[a]);
        if (pl->n[a] < 0) {
          vf_free_planes(p);
          return NULL;
        }
      }
    }
  }
  p->base = glGenLists(p->nplane + 1);
  if (!p->base) {
    vf_free_planes(p);
    return NULL;
  }
  /* Until a render recompiles them, every list calls MuJoCo's own. */
  for (int k = 0; k <= p->nplane; k++) {
    glNewList(p->base + k, GL_COMPILE);
    glCallList(con->basePlane + k);
    glEndList();
  }
  return p;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void normalise3(double a[3]) {
  double l = sqrt(dot3(a, a));
  if (l > 0) {
    a[0] /= l;
    a[1] /= l;
    a[2] /= l;
  }
}

/* The camera's frustum as five half-spaces a · (X − eye) ≥ b, widened by a margin so that
 * rounding never cuts a quad that leaves a fragment. */
typedef struct {
  double eye[3];
  double a[5][3];
  double b[5];
} frustum;

static void make_frustum(const mjvScene *scn, int width, int height, frustum *fr) {
  /* As MuJoCo's setView for a mono render: the average of the two eyes, the frustum's half
   * width from the viewport's aspect ratio, and the axes of its lookAt. */
  mjvGLCamera cam = mjv_averageCamera(scn->camera, scn->camera + 1);
  double f[3] = {cam.forward[0], cam.forward[1], cam.forward[2]};
  double up[3] = {cam.up[0], cam.up[1], cam.up[2]};
  normalise3(f);
  double s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
  normalise3(s);
  double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
  double near = cam.frustum_near;
  double half = 0.5 * (double)width / (double)height * (cam.frustum_top - cam.frustum_bottom);
  double left = (cam.frustum_center - half) / near, right = (cam.frustum_center + half) / near;
  double bottom = cam.frustum_bottom / near, top = cam.frustum_top / near;
  /* Widened by 5 % of the field of view on every side, the near plane brought to half. */
  double mx = 0.05 * (right - left), my = 0.05 * (top - bottom);
  left -= mx;
  right += mx;
  bottom -= my;
  top += my;
  for (int j = 0; j < 3; j++) {
    fr->eye[j] = cam.pos[j];
    fr->a[0][j] = s[j] - left * f[j];    /* x ≥ left · depth */
    fr->a[1][j] = right * f[j] - s[j];   /* x ≤ right · depth */
    fr->a[2][j] = u[j] - bottom * f[j];  /* y ≥ bottom · depth */
    fr->a[3][j] = top * f[j] - u[j];     /* y ≤ top · depth */
    fr->a[4][j] = f[j];                  /* depth ≥ near / 2 */
  }
  for (int h = 0; h < 4; h++) {
    fr->b[h] = 0;
  }
  fr->b[4] = 0.5 * near;
}

/* Whether the tile with local corners (x0..x1) × (y0..y1) of a plane at (pos, mat) lies entirely
 * outside one of the half-spaces (then, the frustum being their intersection, outside it). */
static int outside(const frustum *fr, const float pos[3], const float mat[9], double x0, double x1, double y0,
                   double y1) {
  double corner[4][3];
  const double xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
  for (int c = 0; c < 4; c++) {
    for (int j = 0; j < 3; j++) {
      corner[c][j] = pos[j] + mat[3 * j] * xs[c] + mat[3 * j + 1] * ys[c] - fr->eye[j];
    }
  }
  for (int h = 0; h < 5; h++) {
    int all = 1;
    for (int c = 0; c < 4 && all; c++) {
      all = dot3(fr->a[h], corner[c]) < fr->b[h];
    }
    if (all) {
      return 1;
    }
  }
  return 0;
}

/* Recompiles the list of every tiled plane in scn with the quads inside the frustum fr. */
static void cull_planes(vf_planes *p, const mjvScene *scn, const frustum *fr) {
  p->drawn_quads = 0;
  for (int g = 0; g < scn->ngeom; g++) {
    const mjvGeom *geom = scn->geoms + g;
    if (geom->type != mjGEOM_PLANE || geom->dataid < 0 || geom->dataid >= p->nplane) {
      continue;
    }
    const vf_plane *pl = p->plane + geom->dataid;
    if (!pl->line[0]) {
      continue;
    }
    glNewList(p->base + 1 + geom->dataid, GL_COMPILE);
    glBegin(GL_QUADS);
    glNormal3d(0, 0, 1);
    for (int tx = 0; tx < pl->n[0]; tx += TILE) {
      int ex = tx + TILE < pl->n[0] ? tx + TILE : pl->n[0];
      for (int ty = 0; ty < pl->n[1]; ty += TILE) {
        int ey = ty + TILE < pl->n[1] ? ty + TILE : pl->n[1];
        const double *gx = pl->line[0], *gy = pl->line[1];
        if (outside(fr, geom->pos, geom->mat, gx[tx], gx[ex], gy[ty], gy[ey])) {
          continue;
        }
        for (int x = tx; x < ex; x++) {
          for (int y = ty; y < ey; y++) {
            glVertex3d(gx[x], gy[y], 0);
            glVertex3d(gx[x + 1], gy[y], 0);
            glVertex3d(gx[x + 1], gy[y + 1], 0);
            glVertex3d(gx[x], gy[y + 1], 0);
          }
        }
        p->drawn_quads += (ex - tx) * (ey - ty);
      }
    }
    glEnd();
    glEndList();
  }
}

/* Geoms out of view. A model geom (not a plane) whose bounding sphere (centre pos, radius the
 * model's rbound) lies entirely outside one half-space of the widened frustum above leaves no
 * fragment: with no shadow-casting light, no reflection and no haze (the renderer's settings),
 * a geom changes only the pixels it covers. The others are copied, in the scene's order (the
 * order in which MuJoCo draws opaque geoms, which decides depth ties), into p->kept, and scn is
 * pointed at that copy; the caller of vf_cull restores scn->geoms and scn->ngeom after the render.
 * Returns 0, or 1 when out of memory (then scn is unchanged). */
static int cull_geoms(vf_planes *p, mjvScene *scn, const frustum *fr) {
  p->geoms_left_out = 0;
  if (scn->ngeom > p->kept_capacity) {
    mjvGeom *grown = realloc(p->kept, sizeof(mjvGeom) * scn->ngeom);
    if (!grown) {
      return 1;
    }
    p->kept = grown;
    p->kept_capacity = scn->ngeom;
  }
  int kept = 0;
  for (int g = 0; g < scn->ngeom; g++) {
    const mjvGeom *geom = scn->geoms + g;
    int out = 0;
    if (geom->objtype == mjOBJ_GEOM && geom->type != mjGEOM_PLANE && geom->modelrbound > 0) {
      double c[3] = {geom->pos[0] - fr->eye[0], geom->pos[1] - fr->eye[1], geom->pos[2] - fr->eye[2]};
      for (int h = 0; h < 5 && !out; h++) {
        /* The sphere's nearest point to the half-space is r · |a| closer in a · (X − eye). */
        out = dot3(fr->a[h], c) + geom->modelrbound * sqrt(dot3(fr->a[h], fr->a[h])) < fr->b[h];
      }
    }
    if (out) {
      p->geoms_left_out++;
    } else {
      p->kept[kept++] = *geom;
    }
  }
  scn->geoms = p->kept;
  scn->ngeom = kept;
  return 0;
}

int vf_cull(vf_planes *p, mjvScene *scn, int width, int height) {
  frustum fr;
  make_frustum(scn, width, height, &fr);
  cull_planes(p, scn, &fr);
  return cull_geoms(p, scn, &fr);
}

int vf_geoms_left_out(const vf_planes *p) { return p->geoms_left_out; }

unsigned vf_planes_base(const vf_planes *p) { return p->base; }

int vf_planes_drawn_quads(const vf_planes *p) { return p->drawn_quads; }

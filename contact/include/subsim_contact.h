/** @file
 * subsim_contact: an engine-independent penetration ruler (issue 4: "Penetration measured
 * independently of the engine with libccd ... so ODE and Bullet are judged by the same ruler").
 *
 * A convex piece of the hull is given as its vertex list in the world frame (m), optionally
 * swept by a sphere of radius r >= 0 (r = 0: the polytope itself; a capsule is its two end
 * centres with r = its radius). An obstacle is an axis-aligned box [lo, hi] of the same frame;
 * a half-space is built as a box by ss_contact_halfspace_box. The depth and direction come from
 * libccd's MPR (ccdMPRPenetration) with support functions over the vertex lists; for polytopes
 * against a box face it is the depth of the deepest vertex beyond that face.
 *
 * C11, libccd and libm only; no engine header. Nothing is allocated or printed. */
#ifndef SUBSIM_CONTACT_H
#define SUBSIM_CONTACT_H

#ifdef __cplusplus
extern "C" {
#endif

/** A convex piece: n >= 1 vertices v[0..n-1] (world, m) swept by a sphere of radius >= 0. */
typedef struct ssContactPiece {
    /** the vertices v[0 .. n-1], world frame, m (not owned; must live during the call) */
    const double (*v)[3];
    /** number of vertices, >= 1 */
    int n;
    /** radius of the sweeping sphere, m, >= 0 (0: the polytope itself) */
    double radius;
} ssContactPiece;

/** An axis-aligned box obstacle, world frame, lo < hi on every axis, m. */
typedef struct ssContactBox {
    /** @var ssContactBox::hi
     *  the box's upper corner, world frame, m (hi > lo on every axis) */
    /** the box's lower corner, world frame, m */
    double lo[3], hi[3];
} ssContactBox;

/** Penetration of piece into box: returns 1 and the depth (m, > 0), the unit direction in which
 *  the piece must move to separate (out of the obstacle) and a contact position, when they
 *  overlap; returns 0 with depth 0 (direction and position zero) when separated; -1 on bad
 *  arguments (NULL, n < 1, negative radius, empty box, non-finite values). dir and pos may be
 *  NULL. */
int ss_contact_penetration(const ssContactPiece *piece, const ssContactBox *box, double *depth,
                           double dir[3], double pos[3]);

/** A half-space with an axis-aligned surface p[axis] = h, solid on the side sign * (h - p[axis])
 *  > 0: sign +1 is solid below the surface (a seabed in a z-up world, axis 2), -1 solid above
 *  it. Built as a box that covers the piece's bounding box with a margin laterally and in depth
 *  (so a way out through its side or far faces is always longer than through the surface).
 *  Returns 0, or -1 on bad arguments (axis not 0..2, sign not +-1, a bad piece). */
int ss_contact_halfspace_box(int axis, int sign, double h, const ssContactPiece *piece,
                             ssContactBox *out);

/** The largest penetration depth (m, >= 0) of any of the n_pieces pieces into any of the
 *  n_boxes boxes; its direction into dir when not NULL (zero when 0). -1 on bad arguments. */
double ss_contact_max_penetration(const ssContactPiece *pieces, int n_pieces, const ssContactBox *boxes,
                                  int n_boxes, double dir[3]);

/** The scenes of the runners: the deepest penetration of the pieces into an ice box
 *  (has_ice: the axis-aligned box ice_lo..ice_hi) and a seabed half-space (has_seabed: the points
 *  below height seabed_h along `up`, which must be an axis direction), engine world, m. Returns
 *  the depth (>= 0), or -1 when `up` is not axis-aligned or the ruler cannot measure. */
double ss_contact_scene_penetration(const ssContactPiece *pieces, int n_pieces, const double up[3],
                                    int has_ice, const double ice_lo[3], const double ice_hi[3],
                                    int has_seabed, double seabed_h);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_CONTACT_H */

/* Floaters: hydrostatics and simple drag for any floating or submerged rigid body (ice floes,
 * buoys, debris) from the same volume-cell machinery as the tanks and the hull (tank.h).
 *
 * A floater is a closed shape fixed in a rigid body — a box, sphere, cylinder, capsule or a
 * closed triangle mesh — built once as volume cells (ssTank with a BOX / CYLINDER shape, or a
 * CUSTOM shape whose line_intervals callback intersects the sphere, capsule or mesh). Each call
 * gets the body's pose and velocity in the NED world and returns:
 *   - buoyancy: rho g V_sub upwards (-z NED), acting at the centroid of the submerged part of the
 *     cell model (ss_tank_moments_below below the calm sea plane z = sea_z): continuous and
 *     piecewise linear in the depth through the surface, no jump at z = sea_z;
 *   - drag (documented model, coefficients settable in ssFloaterDef), all proportional to the
 *     submerged part so they fade with it:
 *       quadratic   F_q = -1/2 rho C_d A(d) f |v_c| v_c,    at the submerged centroid
 *       linear      F_l = -c_lin rho V_sub v_c,             at the submerged centroid
 *       angular     M_a = -c_ang rho V_sub L^2 omega,       a pure moment
 *     v_c = velocity of the submerged centroid relative to the water (current), d = v_c/|v_c|,
 *     f = submerged fraction, A(d) = sum_i |d_i| A_i the projected area of the whole shape along
 *     d built from its projections A_i on the three shape-axis planes (exact for a box, an
 *     approximation for the rest), L^2 = tr(I)/(2 V) the mean squared distance of the solid
 *     from its centroid (I of the unit-density solid).
 * The loads are returned as a force (NED, N) and a moment about the body origin (NED axes, N m);
 * apply the force at the body origin together with the moment, or use the parts separately.
 *
 * Frames and units: base.h (SI, NED world, z down). The floater's "body axes" are whatever axes
 * the caller uses for the body (FRD for subsim's own, an engine's body axes in the adapters):
 * the shape is placed in them by ssFloaterDef.position and .rotation, and the caller gives the
 * rotation from those axes to NED.
 *
 * Ownership and threads: ss_floater_create copies everything it needs (mesh arrays included);
 * the ssFloater is immutable afterwards and may be shared between threads. ss_floater_loads
 * allocates nothing and keeps no state: thread-safe.
 */
#ifndef SUBSIM_FLOATER_H
#define SUBSIM_FLOATER_H

#include "subsim/base.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Shape of a floater, in its own shape axes (origin at the shape's centre). */
typedef enum ssFloaterShape {
    SS_FLOATER_BOX = 0,      /**< box of edges size[0..2] along the shape axes */
    SS_FLOATER_SPHERE = 1,   /**< sphere of `radius` */
    SS_FLOATER_CYLINDER = 2, /**< circular cylinder of `radius`, total `length` along `axis` */
    SS_FLOATER_CAPSULE = 3,  /**< cylinder of `radius` and `length` (between the two cap centres)
                                  along `axis`, closed by hemispheres: total extent length + 2r */
    SS_FLOATER_MESH = 4      /**< closed, consistently oriented triangle mesh (every edge shared by
                                  exactly two triangles in opposite directions); shape axes = the
                                  mesh's own coordinates (no centring) */
} ssFloaterShape;

/** Definition of a floater. Start from ss_default_floater_def() and set the shape fields. */
typedef struct ssFloaterDef {
    ssFloaterShape shape;       /**< default SS_FLOATER_BOX */
    double size[3];             /**< BOX: full edge lengths, m (default 1, 1, 1) */
    double radius;              /**< SPHERE, CYLINDER, CAPSULE: radius, m (default 0.5) */
    double length;              /**< CYLINDER: total length; CAPSULE: distance between the cap
                                     centres (>= 0), m (default 1) */
    int axis;                   /**< CYLINDER, CAPSULE: axis 0 = x, 1 = y, 2 = z (default 2) */
    const double *vertices;     /**< MESH: 3 n_vertices coordinates, m, shape axes (copied) */
    int n_vertices;             /**< MESH: number of vertices, >= 4 */
    const int *triangles;       /**< MESH: 3 n_triangles vertex indices, counter-clockwise seen
                                     from outside (clockwise is accepted: the orientation is
                                     detected from the signed volume) (copied) */
    int n_triangles;            /**< MESH: number of triangles, >= 4 */
    double position[3];         /**< origin of the shape axes in the body axes, m (default 0) */
    double rotation[3][3];      /**< shape axes -> body axes, row-major, proper rotation (default
                                     identity) */
    int grid[3];                /**< volume cells along the shape axes over its bounding box
                                     (default 16 x 16 x 16) */
    double water_density;       /**< kg/m^3 (default 1025) */
    double gravity;             /**< m/s^2, >= 0 (default 9.81) */
    double sea_z;               /**< NED z of the calm sea surface, m (default 0) */
    double current[3];          /**< uniform water velocity, NED, m/s (default 0) */
    double drag_cd;             /**< quadratic drag coefficient C_d on the projected area, >= 0
                                     (default 1.0) */
    double linear_damping;      /**< c_lin, 1/s, >= 0 (default 0.5: a floating body of density rho_w/2 decays in heave at ~0.5/s) */
    double angular_damping;     /**< c_ang, 1/s, >= 0 (default 0.5) */
} ssFloaterDef;

/** Box 1 m cube, 16^3 cells, sea water, default drag; no mesh. */
ssFloaterDef ss_default_floater_def(void);

/** Opaque, immutable after creation; safe to share between threads. */
typedef struct ssFloater ssFloater;

/** Validates the definition (positive finite sizes, axis, grid 1..1024, finite position, proper
 *  rotation, non-negative coefficients; a MESH must have valid indices, be closed and
 *  consistently oriented and have a non-zero volume) and builds the cells. SS_ERR_INVALID with
 *  the offending field ("floater.size[1]", "floater.mesh", ...) and value; SS_ERR_NOMEM. */
ssFloater *ss_floater_create(const ssFloaterDef *def, ssError *err);
/** Frees the floater. NULL is a no-op. */
void ss_floater_destroy(ssFloater *f);

/** The definition as given (its mesh pointers point at the floater's own copies). */
const ssFloaterDef *ss_floater_def(const ssFloater *f);
/** Exact volume of the shape, m^3 (the cells are scaled to it). */
double ss_floater_volume(const ssFloater *f);
/** Centroid of the whole shape (body axes, m) and the inertia tensor of the solid about it for
 *  density 1 kg/m^3 (body axes, kg m^2 per kg/m^3), from the cells; either may be NULL. */
void ss_floater_solid(const ssFloater *f, double centroid[3], double inertia[3][3]);
/** Projected areas A_i of the shape on the planes normal to the shape axes, m^2. */
void ss_floater_projected_areas(const ssFloater *f, double area[3]);

/** Pose and velocity of the floater's body. */
typedef struct ssFloaterPose {
    double position[3];         /**< body origin, NED, m */
    double R[3][3];             /**< body axes -> NED, row-major, proper rotation */
    double velocity[3];         /**< velocity of the body origin, NED, m/s */
    double omega[3];            /**< angular velocity, NED axes, rad/s */
} ssFloaterPose;

/** What the water does to the floater now. */
typedef struct ssFloaterLoads {
    double force[3];            /**< total force (buoyancy + drag), NED, N */
    double moment[3];           /**< total moment about the body origin, NED axes, N m */
    double buoyancy[3];         /**< the buoyancy alone, NED, N (acts at cb_world) */
    double drag[3];             /**< quadratic + linear drag force, NED, N (acts at cb_world) */
    double drag_moment[3];      /**< angular damping moment, NED axes, N m */
    double cb[3];               /**< centroid of the submerged part, body axes, m (the whole
                                     shape's centroid when dry: a placeholder) */
    double cb_world[3];         /**< the same point in NED, m */
    double volume;              /**< submerged volume, m^3 */
    double fraction;            /**< submerged volume / total volume, 0..1 */
    double waterplane_area;     /**< area of the cut by the sea plane, m^2 (piecewise constant) */
} ssFloaterLoads;

/** Hydrostatic and drag loads at `pose` (see the header comment). No allocation; thread-safe.
 *  SS_ERR_INVALID (field "pose") for NULL arguments or a non-finite pose. */
ssStatus ss_floater_loads(const ssFloater *f, const ssFloaterPose *pose, ssFloaterLoads *out,
                          ssError *err);

/** Submerged volume (m^3) and its centroid (body axes, m; may be NULL) for a body at NED
 *  position p with rotation R (body -> NED), without the drag: the hydrostatic core. */
double ss_floater_submerged(const ssFloater *f, const double p[3], const double R[3][3],
                            double cb[3]);

#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_FLOATER_H */

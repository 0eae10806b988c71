/** @file
 * Public math: body->world quaternions (w, x, y, z), ZYX Euler angles, rotation matrices. */
#ifndef SUBSIM_QUAT_H
#define SUBSIM_QUAT_H

#include "subsim/base.h"

#ifdef __cplusplus
extern "C" {
#endif
/** Euler angles (ZYX, rad) of a body->world quaternion (w,x,y,z). */
void ss_quat_to_euler(const double q[4], double rpy[3]);
/** The unit body->world quaternion (w, x, y, z) of ZYX Euler angles rpy = (roll, pitch, yaw),
 *  rad: R = Rz(yaw) Ry(pitch) Rx(roll). */
void ss_quat_from_euler(const double rpy[3], double q[4]);
/** Row-major rotation matrix (body->world) of a unit quaternion. */
void ss_quat_to_matrix(const double q[4], double R[3][3]);
/** The unit body->world quaternion (w, x, y, z) of a proper rotation matrix R (row-major,
 *  body->world, as ss_quat_to_matrix gives: any frame pair, e.g. FRD->NED or engine body ->
 *  engine world). Shepperd's method: the largest of the four pivots (trace, R[0][0], R[1][1],
 *  R[2][2]; ties go to the earlier one) is computed from a square root, the rest from it, and
 *  the result is normalised. Sign: the pivot's component is positive, so w >= 0 whenever the
 *  trace is the largest pivot; q and -q are the same rotation (negate for w >= 0 always).
 *  NULL R or q: a no-op. */
void ss_quat_from_matrix(const double R[3][3], double q[4]);


#ifdef __cplusplus
}
#endif

#endif /* SUBSIM_QUAT_H */

// Contact-time kernels: when does a free-flying disk next touch another disk, a wall segment, a
// corner, or a line? Pure functions of the present state, no events and no engine state.
//
// Motion. Every disk feels the same uniform gravity g, so a centre moves on p + v t + g t^2/2 and
// the relative motion of two disks is a straight line (g cancels). Hence:
//   disk-disk     |dr + dv t|^2 = sigma^2                      quadratic in t
//   disk-segment  n.(p(t) - a) = +-radius (the segment's line)  quadratic in t
//   disk-corner   |p(t) - c|^2 = radius^2                       quartic in t
//   line crossing x0 + v t + a t^2/2 = x_line                   quadratic in t
//
// The 'approaching' convention. Each kernel works with a gap function G(t) (negative = overlap):
// |dr|^2 - sigma^2, the signed distance to the line minus the radius, |p - c|^2 - radius^2. The
// event is the earliest t >= 0 at which G(t) <= 0 AND G'(t) < 0: touching (or overlapping) and
// closing. This one definition covers every case the event loop meets:
//   * a pair overlapping by round-off and approaching collides now (t = 0), never in the past;
//   * a pair that has just collided sits at G ~ +-1e-16 with G' > 0: the root near t = 0 is a
//     *separating* root and is rejected, so re-prediction never returns ~0 for it (Bannerman,
//     Strobl, Formella, Poeschel, Comput. Part. Mech. 1, 191, 2014);
//   * at rest on a wall (G <= 0, G' = 0) with the acceleration pushing in (G'' < 0): t = 0;
//   * overlapping, moving out, but pulled back by gravity before the overlap is gone (G <= 0 all
//     along): the instant at which G' turns negative (the parabola's vertex).
// 'Approaching' is decided by the sign of G' AT the candidate root, never by comparing a root
// against 0: a root at t = 1e-17 may be the separating root of the last collision.
// What this leaves to the event loop: a disk resting on a wall or a corner (G ~ 0, G' ~ 0, pushed
// in by gravity) gets t = 0 or t ~ 1e-9 again and again, with a normal speed ~ 0 for which the
// collision rule gives (almost) no impulse. That is inelastic collapse; the engine's remedy for it
// (TC model, elastic threshold, sleeping) must catch it, these kernels only report it honestly.
//
// Stable quadratic roots. a t^2 + b t + c: q = -(b + sign(b) sqrt(b^2 - 4ac))/2 and the roots are
// q/a and c/q, so neither is computed as the small difference of two large numbers. For a gap
// G = a t^2 + b t + c the root at which G' < 0 is the one with G' = -sqrt(disc), i.e.
// (-b - sqrt(disc))/(2a); written stably it is -(b + sqrt(disc))/(2a) when b >= 0 and
// 2c/(-b + sqrt(disc)) when b < 0 (the latter stays valid for a = 0). That is descending_root().
// A double root (disc = 0) is a tangency, G' = 0: not approaching, so not an event.
//
// The quartic (disk-corner). f(t) = |q(t)|^2 - radius^2 with q(t) = p - c + v t + g t^2/2 is
// evaluated from q(t) itself, not from expanded monomial coefficients (no cancellation between
// large coefficients); f' = 2 q.q' and f'' = 2 (|q'|^2 + q.g) likewise. The real roots are
// bracketed by derivative splitting: f'' is a quadratic (exact stable roots); between them f' is
// monotone, so each of its roots is bracketed by a sign change; after the last root of f'' f' grows
// without bound (f' = |g|^2 t^3 + ..., leading coefficient > 0), so an upper bracket is found by
// doubling. The roots of f' split [0, inf) into intervals where f is monotone; the first decreasing
// interval on which f reaches <= 0 holds the event: its left end if f <= 0 there already, else its
// single root. The last interval is increasing (f -> +inf), so the search is finite. Every
// bracketed root is polished by safeguarded Newton (a Newton step is taken only if it stays inside
// the bracket and halves the step, otherwise bisection), to a bracket of a few ulps. With g = 0 the
// quartic degenerates to the disk-disk quadratic, which is used instead.
#pragma once

#include <cmath>
#include <limits>

#include "geometry/segment.hpp"
#include "geometry/vec.hpp"

namespace clogsim::geometry {

/// "No event": the time of a contact that never happens.
inline constexpr double kNever = std::numeric_limits<double>::infinity();

/// Two disks under the same uniform gravity: relative motion is a straight line. dr = r1 - r2,
/// dv = v1 - v2, sigma = R1 + R2. The earliest t >= 0 at which the pair is at contact distance and
/// approaching (d|dr|/dt < 0). An overlapping pair (|dr| < sigma) that is approaching returns 0; a
/// receding pair (dr.dv >= 0) returns kNever; a grazing pair (tangent, discriminant <= 0) returns
/// kNever. Never negative, never NaN.
inline double disk_disk_time(const Vec2& dr, const Vec2& dv, double sigma) {
  // G(t) = |dr + dv t|^2 - sigma^2 = a t^2 + 2 b t + c, G'(0) = 2 b.
  const double b = dr.dot(dv);
  if (!(b < 0.0)) return kNever;  // receding or sliding past: G' >= 0 now, and G is convex
  const double c = dr.squaredNorm() - sigma * sigma;
  if (c <= 0.0) return 0.0;           // touching or overlapping, and approaching: collide now
  const double a = dv.squaredNorm();  // > 0 since b < 0
  const double disc = b * b - a * c;  // reduced discriminant (half-b form)
  if (!(disc > 0.0)) return kNever;   // misses (< 0) or grazes (= 0: G' = 0 at the touch)
  // The smaller root (-b - sqrt(disc)) / a, written without cancellation; G' = -2 sqrt(disc) < 0
  // there, so it is the approaching root. Both terms of the denominator are > 0, and c > 0.
  return c / (-b + std::sqrt(disc));
}

/// A disk (centre p + v t + g t^2/2, radius) against the interior of segment s: contact when the
/// centre is at distance `radius` from the segment's line, on the side where the centre is at t = 0
/// (if the centre is exactly on the line: the side it comes from, i.e. opposite to its normal
/// velocity, else to its normal acceleration), moving towards the line, with the foot of the
/// perpendicular inside [a, b] (inclusive) at that time. Earliest approaching contact time >= 0;
/// overlapping and approaching (or at rest with the normal acceleration pushing into the wall)
/// returns 0; a receding disk that gravity brings back returns that later approach; kNever if none
/// (or if the segment has zero length: its single point is a corner).
double disk_segment_time(const Vec2& p, const Vec2& v, const Vec2& g, double radius,
                         const Segment& s);

/// A disk (centre p + v t + g t^2/2, radius) against a point c (a wall's end, a corner):
/// |p(t) - c| = radius and approaching. Same conventions as disk_segment_time.
///
/// `horizon` (>= 0): the caller needs only events at times <= horizon. When the disk provably
/// cannot reach the point by then (its gap exceeds the distance |v| h + |g| h^2/2 it can travel in
/// h = horizon, by a margin of 1e-9 of the lengths involved) the quartic is skipped and kNever
/// returned. Any event that is returned is the one the full search returns, bit for bit, so a
/// caller that keeps the earliest candidate gets the same result with or without the horizon.
double disk_point_time(const Vec2& p, const Vec2& v, const Vec2& g, double radius, const Vec2& c,
                       double horizon = kNever);

/// 1D: x(t) = x0 + v t + a t^2/2. The earliest t > 0 (strictly) at which x(t) == x_line while
/// moving across it (a tangency is not a crossing). If x0 == x_line exactly and the motion moves
/// away, this is the next crossing if the parabola comes back, not 0. kNever if none.
double crossing_time(double x0, double v, double a, double x_line);

/// Leaving through a line in one direction (direction > 0: x increasing through x_line, < 0:
/// decreasing), for cell boundaries and the exit line, with the 'approaching' convention of the
/// contact kernels applied to the gap G(t) = s (x_line - x(t)), s the direction's sign: the
/// earliest t >= 0 at which the centre is on the line or beyond it and moving further (or at rest
/// there and accelerated further). So a centre on the line, or beyond it by round-off, that moves
/// or falls away leaves now (t = 0); one that moves back from beyond it crosses again when it
/// comes back out (or at the vertex of its parabola, if that turns it while still beyond). After a
/// disk is moved into a new cell at a crossing, round-off may leave its centre 1 ulp on the old
/// side, moving into the new cell: asked for leaving the new cell (the direction away from it),
/// this gives its return, not the crossing just made; and if a collision then sends it back
/// before it has moved that ulp, it leaves the new cell at once instead of staying linked to a
/// cell it is no longer in (where it would miss the walls and disks of the cells it then crosses).
inline double crossing_time_directed(double x0, double v, double a, double x_line, int direction);

/// Smallest root >= 0 of a t^2 + b t + c, by the stable formula (q = -(b + sign(b) sqrt(disc))/2,
/// roots q/a and c/q); kNever if none. a == 0 is the linear case; a == b == 0 has no isolated root
/// and returns 0 if c == 0 (every t is a root), kNever otherwise.
double smallest_nonnegative_root(double a, double b, double c);

/// For a gap G(t) = a t^2 + b t + c: the root at which G is decreasing (G'(root) = -sqrt(disc) <
/// 0), computed stably; it may be negative (in the past). kNever if there is no such root (disc <=
/// 0, or a == b == 0). a == 0 is fine.
inline double descending_root(double a, double b, double c) {
  // G(t) = a t^2 + b t + c, G'(t) = 2 a t + b. At the root (-b - sqrt(disc)) / (2a), G' =
  // -sqrt(disc).
  if (a == 0.0) {
    // The linear case (every cell crossing without gravity along that axis): the same results
    // as the general formula below, without its square root. Non-decreasing (or NaN) b: no
    // descending root. Otherwise disc = b^2 exactly (4 a c = +-0 for a finite c), and
    // sqrt(fl(b^2)) == |b| exactly in binary floating point when b^2 neither underflows nor
    // overflows, so 2c / (-b + sqrt(disc)) is 2c / (-b - b), bit for bit.
    if (!(b < 0.0)) return kNever;
    if (std::isfinite(c) && b < -0x1p-500 && b > -0x1p500) return 2.0 * c / (-b - b);
  }
  const double disc = b * b - 4.0 * a * c;
  if (!(disc > 0.0)) return kNever;  // tangency or no real root (also catches a == b == 0)
  const double sq = std::sqrt(disc);
  if (b < 0.0) return 2.0 * c / (-b + sq);  // -b + sq > 0; also the linear case a == 0
  if (a == 0.0) return kNever;              // linear, non-decreasing
  return -(b + sq) / (2.0 * a);
}

inline double crossing_time_directed(double x0, double v, double a, double x_line, int direction) {
  if (direction == 0) return kNever;
  // Gap G(t) = A t^2 + b t + c = s (x_line - x(t)): > 0 before the line, decreasing through it.
  const double s = direction > 0 ? 1.0 : -1.0;
  const double A = -0.5 * s * a, b = -s * v, c = s * (x_line - x0);
  if (c <= 0.0) {                                             // on the line or beyond it
    if (b < 0.0 || (b == 0.0 && A < 0.0)) return 0.0;         // moving, or accelerated, further out
    if (!(A < 0.0)) return kNever;                            // moving back, and never turned
    const double vertex = -b / (2.0 * A);                     // G' = 0 there, G'' < 0
    if (c + (b + A * vertex) * vertex <= 0.0) return vertex;  // turned while still beyond
  }
  // Before the line (or back in before turning): the crossing of the descending root.
  const double t = descending_root(A, b, c);
  return t > 0.0 ? t : kNever;  // kNever is +inf, so it passes through
}

}  // namespace clogsim::geometry

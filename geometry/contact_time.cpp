// Contact-time kernels; the numerics are described at the top of contact_time.hpp.
#include "geometry/contact_time.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace clogsim::geometry {

namespace {

/// Both real roots of a t^2 + b t + c with a != 0, ascending, by the stable formula. Returns the
/// number of real roots found (0 or 2; a double root is reported twice).
int quadratic_roots(double a, double b, double c, double& r1, double& r2) {
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return 0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {  // b == 0 and c == 0: double root at 0
    r1 = r2 = 0.0;
    return 2;
  }
  r1 = q / a;
  r2 = c / q;
  if (r1 > r2) std::swap(r1, r2);
  return 2;
}

/// A root of F in the bracket [lo, hi] with F(lo), F(hi) of opposite signs (both nonzero), by
/// safeguarded Newton: the Newton step from the current iterate is taken if it lands strictly
/// inside the bracket and is at most half the step before last, otherwise the bracket is bisected.
/// The bracket always shrinks, so this converges; it stops at a bracket of a few ulps.
template <class F, class DF>
double polish_root(F f, DF df, double lo, double hi, double flo) {
  // Orient the bracket so that f(neg) < 0 < f(pos).
  double neg = flo < 0.0 ? lo : hi;
  double pos = flo < 0.0 ? hi : lo;
  double x = 0.5 * (lo + hi);
  double step_old = std::abs(hi - lo);
  double step = step_old;
  for (int iter = 0; iter < 200; ++iter) {
    const double fx = f(x);
    if (fx == 0.0) return x;
    if (fx < 0.0) {
      neg = x;
    } else {
      pos = x;
    }
    const double a = std::min(neg, pos);
    const double b = std::max(neg, pos);
    if (b - a <=
            4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b)) ||
        b - a <= std::numeric_limits<double>::min()) {
      return x;
    }
    const double dfx = df(x);
    const double newton = dfx != 0.0 ? x - fx / dfx : a - 1.0;  // a - 1: outside, forces bisection
    if (newton > a && newton < b && std::abs(newton - x) <= 0.5 * step_old) {
      step_old = step;
      step = std::abs(newton - x);
      x = newton;
    } else {
      step_old = step;
      step = 0.5 * (b - a);
      x = a + step;
    }
  }
  return x;
}

}  // namespace

double smallest_nonnegative_root(double a, double b, double c) {
  if (a == 0.0) {
    if (b == 0.0) return c == 0.0 ? 0.0 : kNever;
    const double t = -c / b;
    return t >= 0.0 ? t + 0.0 : kNever;  // + 0.0 turns -0.0 into +0.0
  }
  double r1 = 0.0;
  double r2 = 0.0;
  if (quadratic_roots(a, b, c, r1, r2) == 0) return kNever;
  if (r1 >= 0.0) return r1 + 0.0;
  if (r2 >= 0.0) return r2 + 0.0;
  return kNever;
}

double disk_segment_time(const Vec2& p, const Vec2& v, const Vec2& g, double radius,
                         const Segment& s) {
  const Vec2 d = s.b - s.a;
  const double length = d.norm();
  if (length == 0.0) return kNever;
  const Vec2 e = d / length;  // along the segment
  const Vec2 n = perp(e);     // normal of its line
  const Vec2 rel = p - s.a;

  // Which side the disk is on. On the line itself: the side it comes from.
  const double d0 = rel.dot(n);
  const double vn = v.dot(n);
  const double an = g.dot(n);
  double side = 0.0;
  if (d0 != 0.0) {
    side = d0 > 0.0 ? 1.0 : -1.0;
  } else if (vn != 0.0) {
    side = vn > 0.0 ? -1.0 : 1.0;
  } else if (an != 0.0) {
    side = an > 0.0 ? -1.0 : 1.0;
  } else {
    return kNever;  // on the line, no normal motion at all: nothing to predict
  }

  // Gap G(t) = side * n.(p(t) - a) - radius = A t^2 + B t + C.
  const double A = 0.5 * side * an;
  const double B = side * vn;
  const double C = side * d0 - radius;

  // The foot of the perpendicular at time t, as a distance along the segment from a.
  const double w0 = rel.dot(e);
  const double we = v.dot(e);
  const double ae = g.dot(e);
  const auto foot_inside = [&](double t) {
    const double w = w0 + we * t + 0.5 * ae * t * t;
    return w >= 0.0 && w <= length;
  };

  double t = kNever;
  if (C <= 0.0 && (B < 0.0 || (B == 0.0 && A < 0.0))) {
    t = 0.0;  // touching or overlapping, and closing now (or at rest and pushed in)
  } else {
    t = descending_root(A, B, C);
    if (t == kNever) {
      // No crossing with G' < 0. If A < 0 the parabola G never rises above 0 (disc <= 0) while the
      // disk is overlapping and moving out: the event is the vertex, where G' turns negative.
      // (B > 0 here, else the branch above was taken; C <= 0 since G <= 0 everywhere.)
      if (A < 0.0 && C <= 0.0 && B > 0.0) t = -B / (2.0 * A);
    } else if (t < 0.0) {
      // The approaching root is in the past and the disk is not overlapping-and-closing now: for a
      // quadratic there is no later approach (see the header), so no event.
      t = kNever;
    }
  }
  if (t == kNever || !foot_inside(t)) return kNever;
  return t + 0.0;
}

double disk_point_time(const Vec2& p, const Vec2& v, const Vec2& g, double radius, const Vec2& c,
                       double horizon) {
  const Vec2 D = p - c;
  if (horizon < kNever) {
    // |q(t)| >= |D| - (|v| t + |g| t^2/2): no contact on [0, horizon] if the gap exceeds that
    // reach. The margin keeps round-off in the search below from finding a root <= horizon
    // where the exact gap stays positive.
    const double dist = D.norm();
    const double reach = horizon * (v.norm() + 0.5 * horizon * g.norm());
    if (dist - radius > reach + 1e-9 * (dist + radius + reach)) return kNever;
  }
  if (g.squaredNorm() == 0.0) {
    // Straight-line motion (or |g| so small that |g|^2 underflows): the disk-disk quadratic.
    return disk_disk_time(D, v, radius);
  }
  const double r2 = radius * radius;
  // q(t) = D + v t + g t^2/2, f = |q|^2 - r^2, f' = 2 q.q', f'' = 2 (|q'|^2 + q.g), q' = v + g t.
  const auto q = [&](double t) -> Vec2 { return D + v * t + (0.5 * t * t) * g; };
  const auto qd = [&](double t) -> Vec2 { return v + g * t; };
  const auto f = [&](double t) { return q(t).squaredNorm() - r2; };
  const auto f1 = [&](double t) { return 2.0 * q(t).dot(qd(t)); };
  const auto f2 = [&](double t) { return 2.0 * (qd(t).squaredNorm() + q(t).dot(g)); };

  // t = 0: touching or overlapping, and closing (or at rest and pushed in).
  const double f0 = f(0.0);
  const double f1_0 = f1(0.0);
  if (f0 <= 0.0 && (f1_0 < 0.0 || (f1_0 == 0.0 && f2(0.0) < 0.0))) return 0.0;

  // Roots of f''/2 = (3/2)|g|^2 t^2 + 3 (v.g) t + |v|^2 + D.g: where f' changes monotonicity.
  // Fixed-size storage (no allocation): at most 2 splits after 0, at most 3 roots of f' after 0.
  std::array<double, 3> splits{0.0, 0.0, 0.0};
  std::size_t n_splits = 1;
  {
    double ra = 0.0;
    double rb = 0.0;
    if (quadratic_roots(1.5 * g.squaredNorm(), 3.0 * v.dot(g), v.squaredNorm() + D.dot(g), ra,
                        rb) == 2) {
      if (ra > 0.0) splits[n_splits++] = ra;
      if (rb > ra && rb > 0.0) splits[n_splits++] = rb;
    }
  }

  // Roots of f' in (0, inf): the critical points of f. f' is monotone between splits; after the
  // last split it increases without bound.
  std::array<double, 5> crit{0.0, 0.0, 0.0, 0.0, 0.0};
  std::size_t n_crit = 1;
  const auto add_f1_root = [&](double lo, double hi, double flo, double fhi) {
    if (flo == 0.0) {
      if (lo > 0.0) crit[n_crit++] = lo;
    } else if ((flo < 0.0) != (fhi < 0.0) && fhi != 0.0) {
      crit[n_crit++] = polish_root(f1, f2, lo, hi, flo);
    }
  };
  for (std::size_t i = 0; i + 1 < n_splits; ++i) {
    add_f1_root(splits[i], splits[i + 1], f1(splits[i]), f1(splits[i + 1]));
  }
  {
    const double lo = splits[n_splits - 1];
    const double flo = f1(lo);
    if (flo == 0.0 && lo > 0.0) {
      crit[n_crit++] = lo;
    } else if (flo < 0.0) {
      // Upper bracket by doubling, starting from the natural time scales of the motion.
      const double gn = g.norm();
      double step = std::max({v.norm() / gn, std::sqrt(D.norm() / gn), 1e-12});
      double hi = lo + step;
      double fhi = f1(hi);
      for (int k = 0; k < 2100 && fhi <= 0.0; ++k) {
        step *= 2.0;
        hi = lo + step;
        fhi = f1(hi);
      }
      if (fhi > 0.0) crit[n_crit++] = polish_root(f1, f2, lo, hi, flo);
    }
  }
  // crit is ascending by construction: the intervals were visited in order.

  // f is monotone between consecutive critical points, and increasing after the last one. The event
  // is on the first decreasing interval on which f reaches <= 0.
  for (std::size_t i = 0; i + 1 < n_crit; ++i) {
    const double lo = crit[i];
    const double hi = crit[i + 1];
    if (!(hi > lo)) continue;
    if (!(f1(0.5 * (lo + hi)) < 0.0)) continue;  // increasing (or flat) interval
    const double flo = f(lo);
    if (flo <= 0.0) return lo;  // overlapping and starting to close (lo > 0: a vertex)
    const double fhi = f(hi);
    if (fhi < 0.0) return polish_root(f, f1, lo, hi, flo);
    // fhi == 0 exactly: the next interval starts at a touch; it is taken there if it decreases.
  }
  return kNever;
}

double crossing_time(double x0, double v, double a, double x_line) {
  // Through the line either way, strictly after t = 0 (not crossing_time_directed's convention,
  // which counts a centre on the line moving away from it as leaving now).
  auto through = [&](double s) {
    const double t = descending_root(-0.5 * s * a, -s * v, s * (x_line - x0));
    return t > 0.0 ? t : kNever;
  };
  return std::min(through(1.0), through(-1.0));
}

}  // namespace clogsim::geometry

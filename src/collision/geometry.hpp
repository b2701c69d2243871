#pragma once
// Closest-point primitives in double precision (Eigen only): point-triangle, segment-segment,
// segment-triangle, and the segment-box overlap test used to prune the AABB traversals.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace helicam::collision::detail {

using Vec = Eigen::Vector3d;

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
inline Vec closest_on_triangle(const Vec& p, const Vec& a, const Vec& b, const Vec& c) {
  const Vec ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Closest points of segments [p1, q1] and [p2, q2] (Ericson 5.1.9); returns the squared distance.
inline double closest_segment_segment(const Vec& p1, const Vec& q1, const Vec& p2, const Vec& q2, Vec& c1, Vec& c2) {
  const Vec d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-300;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) {
    c1 = p1;
    c2 = p2;
    return (c1 - c2).squaredNorm();
  }
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + d1 * s;
  c2 = p2 + d2 * t;
  return (c1 - c2).squaredNorm();
}

/// Closest points of segment [p, q] and triangle (a, b, c); returns the squared distance.
inline double closest_segment_triangle(const Vec& p, const Vec& q, const Vec& a, const Vec& b, const Vec& c,
                                       Vec& on_segment, Vec& on_triangle) {
  // Crossing: the segment pierces the triangle (Moller-Trumbore on the segment's parameter range).
  const Vec dir = q - p;
  const Vec e1 = b - a, e2 = c - a;
  const Vec h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) > 1e-300) {
    const double inv = 1.0 / det;
    const Vec s = p - a;
    const double u = inv * s.dot(h);
    const Vec qv = s.cross(e1);
    const double v = inv * dir.dot(qv);
    const double t = inv * e2.dot(qv);
    if (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t >= 0.0 && t <= 1.0) {
      on_segment = p + t * dir;
      on_triangle = on_segment;
      return 0.0;
    }
  }
  // Otherwise the minimum is at an end point against the face, or between the segment and an edge.
  double best = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Vec& s1, const Vec& t1) {
    const double d = (s1 - t1).squaredNorm();
    if (d < best) {
      best = d;
      on_segment = s1;
      on_triangle = t1;
    }
  };
  consider(p, closest_on_triangle(p, a, b, c));
  consider(q, closest_on_triangle(q, a, b, c));
  const std::array<std::array<const Vec*, 2>, 3> edges{{{&a, &b}, {&b, &c}, {&c, &a}}};
  for (const auto& edge : edges) {
    Vec c1, c2;
    closest_segment_segment(p, q, *edge[0], *edge[1], c1, c2);
    consider(c1, c2);
  }
  return best;
}

/// Closest points of segment [p, q] and the part of triangle (a, b, c) whose station (x - p) . u lies in
/// [s0, s1] (u the unit direction of the segment). Returns the squared distance, or +inf when the clipped
/// part is empty. With s0 = -inf and s1 = +inf it is closest_segment_triangle.
inline double closest_segment_clipped_triangle(const Vec& p, const Vec& q, const Vec& u, double s0, double s1,
                                               const Vec& a, const Vec& b, const Vec& c, Vec& on_segment,
                                               Vec& on_triangle) {
  const double sa = (a - p).dot(u), sb = (b - p).dot(u), sc = (c - p).dot(u);
  const double lo = std::min({sa, sb, sc}), hi = std::max({sa, sb, sc});
  if (hi < s0 || lo > s1) return std::numeric_limits<double>::infinity();
  if (lo >= s0 && hi <= s1) return closest_segment_triangle(p, q, a, b, c, on_segment, on_triangle);
  // Sutherland-Hodgman against the two planes; at most 5 vertices.
  std::array<Vec, 8> poly{a, b, c};
  std::array<double, 8> st{sa, sb, sc};
  int n = 3;
  const auto clip = [&](double limit, double sign) {
    std::array<Vec, 8> out_p;
    std::array<double, 8> out_s;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      const bool in_i = sign * (st[i] - limit) >= 0.0, in_j = sign * (st[j] - limit) >= 0.0;
      if (in_i) {
        out_p[m] = poly[i];
        out_s[m++] = st[i];
      }
      if (in_i != in_j) {
        const double t = (limit - st[i]) / (st[j] - st[i]);
        out_p[m] = poly[i] + t * (poly[j] - poly[i]);
        out_s[m++] = limit;
      }
    }
    poly = out_p;
    st = out_s;
    n = m;
  };
  if (lo < s0) clip(s0, +1.0);
  if (n > 0 && hi > s1) clip(s1, -1.0);
  if (n < 3) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  for (int i = 1; i + 1 < n; ++i) {
    Vec s, t;
    const double d = closest_segment_triangle(p, q, poly[0], poly[i], poly[i + 1], s, t);
    if (d < best) {
      best = d;
      on_segment = s;
      on_triangle = t;
    }
  }
  return best;
}

/// Does segment [p, q] meet the box [lo - pad, hi + pad]? (Slab test; the padded box contains every point
/// within pad of the box, so pruning with it never drops a triangle nearer than pad.)
inline bool segment_meets_box(const Vec& p, const Vec& q, const Vec& lo, const Vec& hi, double pad) {
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    const double a = lo[i] - pad, b = hi[i] + pad;
    const double d = q[i] - p[i];
    if (std::abs(d) < 1e-300) {
      if (p[i] < a || p[i] > b) return false;
      continue;
    }
    double ta = (a - p[i]) / d, tb = (b - p[i]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Squared distance from p to the box [lo, hi].
inline double squared_distance_to_box(const Vec& p, const Vec& lo, const Vec& hi) {
  double d = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double e = std::max({lo[i] - p[i], 0.0, p[i] - hi[i]});
    d += e * e;
  }
  return d;
}

}  // namespace helicam::collision::detail

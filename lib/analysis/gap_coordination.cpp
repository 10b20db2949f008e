#include "analysis/gap_coordination.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Cholesky>

#include "contact/neighbor_list.hpp"
#include "model/errors.hpp"

namespace granpack {

void GapCoordinationOptions::validate() const {
  check_fields(*this, "GapCoordinationOptions");
  require_range("GapCoordinationOptions::zh_step", h_step, 0.0, h_max * (1.0 + 1e-12), false);
  if (h_max / h_step > 1e7)
    throw InputError("gap_coordination: h_max / h_step = " + std::to_string(h_max / h_step) +
                     ": must be <= 1e7 grid points");
}

void RattlerPushOptions::validate() const {
  check_fields(*this, "RattlerPushOptions");
}

GapCoordination gap_coordination(const Packing& p, const GapCoordinationOptions& options) {
  options.validate();
  const int n = p.size();
  if (n < 1) throw InputError("gap_coordination: empty packing");
  const double a = p.mean_diameter();
  const int last = static_cast<int>(std::floor(options.h_max / options.h_step + 1e-9));
  GapCoordination out;
  out.h.resize(last + 1);
  out.h_star.resize(last + 1);
  out.z.assign(last + 1, 0.0);
  const double scale = options.phi0 > 0.0 ? std::cbrt(p.solid_fraction() / options.phi0) : 1.0;
  for (int k = 0; k <= last; ++k) {
    out.h[k] = k * options.h_step;
    out.h_star[k] = scale * (1.0 + out.h[k]) - 1.0;
  }

  // Pairs with gap < skin are listed (cut = R_i + R_j + skin).
  NeighborList list;
  list.build(p.position, p.radius, p.cell, (options.h_max + options.contact_tolerance) * a * 1.000001);
  std::vector<long> first_level(last + 2, 0);  // pairs whose smallest admitted grid level is k
  for (std::size_t c = 0; c < list.size(); ++c) {
    const int i = list.first()[c], j = list.second()[c];
    const double gap =
        (p.cell.minimum_image(p.position[j] - p.position[i]).norm() - p.radius[i] - p.radius[j]) / a -
        options.contact_tolerance;
    // Counted at h_k when gap <= h_k: first level ceil(gap / h_step).
    const double level = gap <= 0.0 ? 0.0 : std::ceil(gap / options.h_step);
    if (level > last) continue;
    int k = static_cast<int>(level);
    if (k > 0 && gap <= out.h[k - 1]) --k;  // ceil round-off at grid points
    ++first_level[k];
  }
  long cumulative = 0;
  for (int k = 0; k <= last; ++k) {
    cumulative += first_level[k];
    out.z[k] = 2.0 * cumulative / n;
  }
  return out;
}

namespace {

// Uniform unit vector from two 53-bit uniforms (portable, unlike std::normal_distribution).
Vec3 random_direction(std::mt19937_64& rng) {
  const double u1 = (rng() >> 11) * 0x1.0p-53, u2 = (rng() >> 11) * 0x1.0p-53;
  const double cz = 2.0 * u1 - 1.0, sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
  const double phi = 2.0 * M_PI * u2;
  return Vec3(sz * std::cos(phi), sz * std::sin(phi), cz);
}

// First entry of the point x0 + t g (|g| = 1), 0 <= t <= t_max, into the sphere |y - c| = rho.
// Returns t or a negative value. A point already touching (within tol_f on |x-c|^2 - rho^2)
// is entered at t = 0 when it moves inwards, else ignored.
double line_entry(const Vec3& x0, const Vec3& g, const Vec3& c, double rho, double t_max,
                  double tol_f, double tol_b) {
  const Vec3 d = x0 - c;
  const double b = d.dot(g), c0 = d.squaredNorm() - rho * rho;
  if (c0 <= tol_f) return b < -tol_b ? 0.0 : -1.0;
  const double disc = b * b - c0;
  if (disc < 0.0) return -1.0;
  const double t = -b - std::sqrt(disc);
  return (t >= 0.0 && t <= t_max) ? t : -1.0;
}

// First entry of x(theta) = o + r (cos theta e1 + sin theta e2), 0 <= theta <= theta_max,
// into the sphere |y - c| = rho: f(theta) = |x - c|^2 - rho^2 = A cos + B sin + D.
double circle_entry(const Vec3& o, double r, const Vec3& e1, const Vec3& e2, const Vec3& c,
                    double rho, double theta_max, double tol_f, double tol_b) {
  const Vec3 d = o - c;
  const double A = 2.0 * r * d.dot(e1), B = 2.0 * r * d.dot(e2);
  const double D = d.squaredNorm() + r * r - rho * rho;
  if (A + D <= tol_f) return B < -tol_b ? 0.0 : -1.0;  // touching now: entering iff f' < 0
  const double R = std::hypot(A, B);
  if (R <= 0.0) return -1.0;
  const double q = -D / R;
  if (q < -1.0 || q > 1.0) return -1.0;
  // Roots phi +- acos(q); f' = -R sin(theta - phi) < 0 at phi + acos(q): the entry.
  double theta = std::atan2(B, A) + std::acos(q);
  theta = std::fmod(theta, 2.0 * M_PI);
  if (theta < 0.0) theta += 2.0 * M_PI;
  return theta <= theta_max ? theta : -1.0;
}

// Reactions lambda solving g = sum_c lambda_c n_c in the least-squares sense.
void reactions(const std::array<Vec3, 3>& n, int m, const Vec3& g, std::array<double, 3>& lambda) {
  if (m == 1) {
    lambda[0] = g.dot(n[0]);
  } else if (m == 2) {
    const double c = n[0].dot(n[1]), det = 1.0 - c * c;
    const double b0 = g.dot(n[0]), b1 = g.dot(n[1]);
    lambda[0] = det > 0.0 ? (b0 - c * b1) / det : 0.5 * b0;
    lambda[1] = det > 0.0 ? (b1 - c * b0) / det : 0.5 * b1;
  } else if (m == 3) {
    Mat3 M;
    for (int k = 0; k < 3; ++k) M.col(k) = n[k];
    const Vec3 l = (M.transpose() * M).ldlt().solve(M.transpose() * g);
    for (int k = 0; k < 3; ++k) lambda[k] = l[k];
  }
}

struct Obstacles {
  const Packing& p;
  int self;
  double r_self;
  // Contact radius with grain k: R_self + R_k, or the initial distance when smaller (an
  // overlap the rattler started with is kept, never increased).
  std::vector<std::pair<int, double>> kept;
  double rho(int k) const {
    for (const auto& e : kept)
      if (e.first == k) return e.second;
    return r_self + p.radius[k];
  }
  Vec3 image(int k, const Vec3& ref) const { return ref + p.cell.minimum_image(p.position[k] - ref); }
};

}  // namespace

RattlerPushResult push_rattlers(const Packing& input, const std::vector<char>& is_rattler,
                                const RattlerPushOptions& options) {
  options.validate();
  if (static_cast<int>(is_rattler.size()) != input.size())
    throw InputError("push_rattlers: " + std::to_string(is_rattler.size()) + " rattler flags for " +
                     std::to_string(input.size()) + " grains");
  RattlerPushResult out;
  out.packing = input;
  Packing& p = out.packing;
  const int n = p.size();
  out.contacts.assign(n, -1);
  if (n == 0) return out;
  const double a = p.mean_diameter();
  const double rho_max = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
  if (!(p.cell.length.minCoeff() > 4.0 * rho_max))
    throw InputError("push_rattlers: shortest cell length " + std::to_string(p.cell.length.minCoeff() / a) +
                     " a: must exceed 4 (R_i + R_j)_max = " + std::to_string(4.0 * rho_max / a) + " a");

  std::mt19937_64 rng(options.seed);
  const double t_cap = 0.5 * a;         // free-flight step: keeps the minimum image unambiguous
  const double tol_f = 2e-12 * a * a;   // on |x - c|^2 - rho^2: gap ~ 1e-12 a
  const double tol_b = 1e-12 * a;       // on approach rates, a (or a^2 for circles)
  const double lambda_eps = 1e-12;

  Obstacles obs{p, 0, 0.0, {}};
  obs.kept.reserve(16);
  // One rattler falls along g; true when it ends in a stable position.
  auto push_one = [&](int i, const Vec3& g) {
    obs.self = i;
    obs.r_self = p.radius[i];
    obs.kept.clear();
    Vec3 x = p.position[i];
    std::array<int, 3> active{};
    int m = 0;
    for (int k = 0; k < n; ++k) {
      if (k == i) continue;
      const double d = p.cell.minimum_image(p.position[k] - x).norm();
      const double rho = p.radius[i] + p.radius[k];
      if (d <= rho * (1.0 + 1e-12)) {
        obs.kept.emplace_back(k, std::min(rho, d));
        if (m < 3) active[m++] = k;
      }
    }

    bool settled = false;
    double travel = 0.0;
    std::array<Vec3, 3> normal, centre;
    std::array<double, 3> lambda{};
    for (int move = 0; move < options.max_moves && !settled; ++move) {
      // Release contacts with a negative reaction, most negative first.
      for (;;) {
        for (int c = 0; c < m; ++c) {
          centre[c] = obs.image(active[c], x);
          normal[c] = (centre[c] - x).normalized();
        }
        reactions(normal, m, g, lambda);
        int worst = -1;
        for (int c = 0; c < m; ++c)
          if (lambda[c] < -lambda_eps && (worst < 0 || lambda[c] < lambda[worst])) worst = c;
        if (worst < 0) break;
        active[worst] = active[m - 1];
        --m;
      }
      if (m == 3) {
        settled = true;
        break;
      }

      auto is_active = [&](int k) {
        for (int c = 0; c < m; ++c)
          if (active[c] == k) return true;
        return false;
      };
      int hit = -1;
      if (m == 0) {
        double t_hit = t_cap;
        for (int k = 0; k < n; ++k) {
          if (k == i) continue;
          const double t = line_entry(x, g, obs.image(k, x), obs.rho(k), t_hit, tol_f, tol_b);
          if (t >= 0.0 && (hit < 0 || t < t_hit)) {
            t_hit = t;
            hit = k;
          }
        }
        x += t_hit * g;
        travel += t_hit;
        if (hit >= 0) active[m++] = hit;
        if (hit < 0 && travel > options.max_travel * a) break;
        continue;
      }

      // On a circle x(theta) = o + r (cos theta e1 + sin theta e2).
      Vec3 o, e1, e2;
      double r, theta_end;
      if (m == 1) {
        o = centre[0];
        r = obs.rho(active[0]);
        e1 = (x - o).normalized();
        const Vec3 gt = g - g.dot(e1) * e1;
        const double s = gt.norm();
        e2 = s > 1e-14 ? Vec3(gt / s) : Vec3(e1.unitOrthogonal());
        // Reaction g . n(theta) = -(g.e1) cos theta - s sin theta vanishes at the "equator".
        theta_end = std::atan2(-g.dot(e1), s);
      } else {
        const double r1 = obs.rho(active[0]), r2 = obs.rho(active[1]);
        const Vec3 axis_vec = centre[1] - centre[0];
        const double dist = axis_vec.norm();
        const Vec3 axis = axis_vec / dist;
        const double s = (dist * dist + r1 * r1 - r2 * r2) / (2.0 * dist);
        o = centre[0] + s * axis;
        r = std::sqrt(std::max(0.0, r1 * r1 - s * s));
        Vec3 radial = x - o;
        radial -= radial.dot(axis) * axis;
        e1 = radial.normalized();
        e2 = axis.cross(e1);
        if (g.dot(e2) < 0.0) e2 = -e2;
        // Downhill until the lowest point of the circle, theta = atan2(g.e2, g.e1).
        theta_end = std::atan2(g.dot(e2), g.dot(e1));
        if (g.dot(e2) <= 1e-14) {
          break;  // resting at the bottom of the circle: degenerate, unsettled
        }
      }
      auto point = [&](double th) -> Vec3 { return o + r * (std::cos(th) * e1 + std::sin(th) * e2); };

      // A released reaction along the circle (two contacts: bisection on min lambda).
      double theta_release = theta_end;
      int release = m == 1 ? 0 : -1;
      if (m == 2) {
        auto min_reaction = [&](double th, int* which) {
          const Vec3 y = point(th);
          std::array<Vec3, 3> nn;
          for (int c = 0; c < 2; ++c) nn[c] = (centre[c] - y).normalized();
          std::array<double, 3> l{};
          reactions(nn, 2, g, l);
          *which = l[0] < l[1] ? 0 : 1;
          return std::min(l[0], l[1]);
        };
        const int steps = 32;
        double lo = 0.0;
        int which = -1;
        for (int s = 1; s <= steps; ++s) {
          const double th = theta_end * s / steps;
          if (min_reaction(th, &which) < 0.0) {
            double hi = th;
            for (int it = 0; it < 60; ++it) {
              const double mid = 0.5 * (lo + hi);
              int w;
              (min_reaction(mid, &w) < 0.0 ? hi : lo) = mid;
            }
            theta_release = lo;
            min_reaction(hi, &release);
            break;
          }
          lo = th;
        }
      }

      double theta_hit = theta_release;
      for (int k = 0; k < n; ++k) {
        if (k == i || is_active(k)) continue;
        const double th = circle_entry(o, r, e1, e2, obs.image(k, o), obs.rho(k), theta_hit, tol_f,
                                       tol_b * a);
        if (th >= 0.0 && (hit < 0 || th < theta_hit)) {
          theta_hit = th;
          hit = k;
        }
      }
      x = point(theta_hit);
      if (hit >= 0) {
        active[m++] = hit;
      } else if (release >= 0) {
        active[release] = active[m - 1];
        --m;
      } else {
        break;  // lowest point reached with two contacts: degenerate, unsettled
      }
    }

    p.position[i] = p.cell.wrap(x);
    if (p.has_fine_positions()) p.position_fine[i].setZero();  // a new, rounded position
    p.velocity[i].setZero();
    p.angular_velocity[i].setZero();
    return settled;
  };
  auto touching = [&](int i) {
    int count = 0;
    for (int k = 0; k < n; ++k) {
      if (k == i) continue;
      const double gap =
          (p.cell.minimum_image(p.position[k] - p.position[i]).norm() - p.radius[i] - p.radius[k]) / a;
      if (gap <= 1e-9) ++count;
    }
    return count;
  };

  // Sweep 0 pushes every rattler in index order; later sweeps push again, in a new random
  // direction, those left with fewer than 3 contacts (a rattler that rested on one pushed
  // later may have lost that support).
  std::vector<char> stable(n, 0);
  for (int i = 0; i < n; ++i) out.n_rattlers += is_rattler[i] ? 1 : 0;
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    bool again = false;
    for (int i = 0; i < n; ++i) {
      if (!is_rattler[i]) continue;
      if (sweep > 0 && stable[i] && touching(i) >= 3) continue;
      stable[i] = push_one(i, random_direction(rng)) ? 1 : 0;
      again = true;
    }
    if (!again) break;
  }
  for (int i = 0; i < n; ++i) {
    if (!is_rattler[i]) continue;
    if (stable[i] && touching(i) >= 3)
      ++out.n_stable;
    else
      ++out.n_unsettled;
  }

  // Contact history of moved grains is stale: drop their rows.
  ContactStore kept;
  for (std::size_t c = 0; c < p.contacts.size(); ++c) {
    if (is_rattler[p.contacts.i[c]] || is_rattler[p.contacts.j[c]]) continue;
    kept.push_back(p.contacts.i[c], p.contacts.j[c], p.contacts.tangential_force[c],
                   p.contacts.normal[c], p.contacts.overlap[c]);
  }
  p.contacts = kept;

  // Final contacts of the rattlers, and the largest overlap created.
  for (int i = 0; i < n; ++i) {
    if (!is_rattler[i]) continue;
    int count = 0;
    for (int k = 0; k < n; ++k) {
      if (k == i) continue;
      const double gap =
          (p.cell.minimum_image(p.position[k] - p.position[i]).norm() - p.radius[i] - p.radius[k]) / a;
      if (gap <= 1e-9) {
        ++count;
        if (is_rattler[k] && k > i) ++out.n_rattler_contacts;
      }
      const double before =
          (input.cell.minimum_image(input.position[k] - input.position[i]).norm() - input.radius[i] -
           input.radius[k]) / a;
      const double increase = std::min(0.0, before) - gap;  // overlap now minus overlap before
      if (gap < 0.0 && increase > out.max_overlap_increase) out.max_overlap_increase = increase;
    }
    out.contacts[i] = count;
  }
  return out;
}

}  // namespace granpack

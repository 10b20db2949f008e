#include "analysis/rattler_push.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Cholesky>

#include "model/errors.hpp"

namespace granpack {

void RattlerPushOptions::validate() const { check_fields(*this, "RattlerPushOptions"); }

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

// A circle x(theta) = o + r (cos theta e1 + sin theta e2) the rattler slides on, from
// theta = 0 (where it is) to theta_end.
struct Circle {
  Vec3 o, e1, e2;
  double r = 0.0, theta_end = 0.0;
  Vec3 point(double th) const { return o + r * (std::cos(th) * e1 + std::sin(th) * e2); }
};

// First entry of the circle, 0 <= theta <= theta_max, into the sphere |y - c| = rho:
// f(theta) = |x - c|^2 - rho^2 = A cos + B sin + D.
double circle_entry(const Circle& k, const Vec3& c, double rho, double theta_max, double tol_f,
                    double tol_b) {
  const Vec3 d = k.o - c;
  const double A = 2.0 * k.r * d.dot(k.e1), B = 2.0 * k.r * d.dot(k.e2);
  const double D = d.squaredNorm() + k.r * k.r - rho * rho;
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

// The fall of one rattler at a time among fixed obstacles (the rule in rattler_push.hpp).
// The obstacles are the inflated spheres |y - x_k| = rho_k, rho_k = R_self + R_k, or the
// initial distance when smaller (an overlap the rattler started with is kept, never
// increased); up to three of them are the active contacts.
class RattlerFall {
 public:
  RattlerFall(Packing& p, const RattlerPushOptions& options)
      : p_(p), opt_(options), n_(p.size()), a_(p.mean_diameter()), t_cap_(0.5 * a_),
        tol_f_(2e-12 * a_ * a_), tol_b_(1e-12 * a_) {
    kept_.reserve(16);
  }

  // Grain i falls along g; true when it ends in a stable position (3 contacts).
  bool fall(int i, const Vec3& g) {
    start(i);
    Vec3 x = p_.position[i];
    bool settled = false;
    double travel = 0.0;
    for (int move = 0; move < opt_.max_moves && !settled; ++move) {
      release_negative_reactions(x, g);
      if (m_ == 3) {
        settled = true;
      } else if (m_ == 0) {
        if (!fly(x, g, travel)) break;
      } else if (!slide(x, g)) {
        break;
      }
    }
    p_.position[i] = p_.cell.wrap(x);
    if (p_.has_fine_positions()) p_.position_fine[i].setZero();  // a new, rounded position
    p_.velocity[i].setZero();
    p_.angular_velocity[i].setZero();
    return settled;
  }

 private:
  double rho(int k) const {
    for (const auto& e : kept_)
      if (e.first == k) return e.second;
    return p_.radius[self_] + p_.radius[k];
  }
  Vec3 image(int k, const Vec3& ref) const {
    return ref + p_.cell.minimum_image(p_.position[k] - ref);
  }
  bool is_active(int k) const {
    for (int c = 0; c < m_; ++c)
      if (active_[c] == k) return true;
    return false;
  }
  void deactivate(int c) { active_[c] = active_[--m_]; }

  // The grains i touches where it is: kept radii, and the first three as active contacts.
  void start(int i) {
    self_ = i;
    kept_.clear();
    m_ = 0;
    const Vec3 x = p_.position[i];
    for (int k = 0; k < n_; ++k) {
      if (k == i) continue;
      const double d = p_.cell.minimum_image(p_.position[k] - x).norm();
      const double r = p_.radius[i] + p_.radius[k];
      if (d <= r * (1.0 + 1e-12)) {
        kept_.emplace_back(k, std::min(r, d));
        if (m_ < 3) active_[m_++] = k;
      }
    }
  }

  // Releases the contacts with a negative reaction, most negative first; leaves the
  // centres of the active obstacles in centre_.
  void release_negative_reactions(const Vec3& x, const Vec3& g) {
    constexpr double kLambdaEps = 1e-12;
    for (;;) {
      std::array<Vec3, 3> normal;
      for (int c = 0; c < m_; ++c) {
        centre_[c] = image(active_[c], x);
        normal[c] = (centre_[c] - x).normalized();
      }
      std::array<double, 3> lambda{};
      reactions(normal, m_, g, lambda);
      int worst = -1;
      for (int c = 0; c < m_; ++c)
        if (lambda[c] < -kLambdaEps && (worst < 0 || lambda[c] < lambda[worst])) worst = c;
      if (worst < 0) return;
      deactivate(worst);
    }
  }

  // No contact: a straight line along g up to the first obstacle (or t_cap_, which keeps
  // the minimum image unambiguous). False when the free flight exceeds max_travel.
  bool fly(Vec3& x, const Vec3& g, double& travel) {
    int hit = -1;
    double t_hit = t_cap_;
    for (int k = 0; k < n_; ++k) {
      if (k == self_) continue;
      const double t = line_entry(x, g, image(k, x), rho(k), t_hit, tol_f_, tol_b_);
      if (t >= 0.0 && (hit < 0 || t < t_hit)) {
        t_hit = t;
        hit = k;
      }
    }
    x += t_hit * g;
    travel += t_hit;
    if (hit >= 0) active_[m_++] = hit;
    return hit >= 0 || travel <= opt_.max_travel * a_;
  }

  // One contact: the great circle of its sphere towards g, ending where the reaction
  // g . n(theta) = -(g.e1) cos theta - s sin theta vanishes (the "equator").
  Circle circle_on_one(const Vec3& x, const Vec3& g) const {
    Circle k;
    k.o = centre_[0];
    k.r = rho(active_[0]);
    k.e1 = (x - k.o).normalized();
    const Vec3 gt = g - g.dot(k.e1) * k.e1;
    const double s = gt.norm();
    k.e2 = s > 1e-14 ? Vec3(gt / s) : Vec3(k.e1.unitOrthogonal());
    k.theta_end = std::atan2(-g.dot(k.e1), s);
    return k;
  }

  // Two contacts: the circle where both spheres meet, downhill along g to its lowest
  // point theta = atan2(g.e2, g.e1). False when the rattler rests at that point already.
  bool circle_on_two(const Vec3& x, const Vec3& g, Circle& k) const {
    const double r1 = rho(active_[0]), r2 = rho(active_[1]);
    const Vec3 axis_vec = centre_[1] - centre_[0];
    const double dist = axis_vec.norm();
    const Vec3 axis = axis_vec / dist;
    const double s = (dist * dist + r1 * r1 - r2 * r2) / (2.0 * dist);
    k.o = centre_[0] + s * axis;
    k.r = std::sqrt(std::max(0.0, r1 * r1 - s * s));
    Vec3 radial = x - k.o;
    radial -= radial.dot(axis) * axis;
    k.e1 = radial.normalized();
    k.e2 = axis.cross(k.e1);
    if (g.dot(k.e2) < 0.0) k.e2 = -k.e2;
    k.theta_end = std::atan2(g.dot(k.e2), g.dot(k.e1));
    return g.dot(k.e2) > 1e-14;
  }

  // Two contacts: the smaller reaction at theta on the circle, and which one it is.
  double min_reaction(const Circle& k, const Vec3& g, double th, int* which) const {
    const Vec3 y = k.point(th);
    std::array<Vec3, 3> nn;
    for (int c = 0; c < 2; ++c) nn[c] = (centre_[c] - y).normalized();
    std::array<double, 3> l{};
    reactions(nn, 2, g, l);
    *which = l[0] < l[1] ? 0 : 1;
    return std::min(l[0], l[1]);
  }

  // Two contacts: where along the circle a reaction first vanishes (32 samples, then 60
  // bisections), and which contact is then released (-1: none before theta_end).
  double release_angle(const Circle& k, const Vec3& g, int* release) const {
    constexpr int kSamples = 32;
    double lo = 0.0;
    int which = -1;
    for (int s = 1; s <= kSamples; ++s) {
      const double th = k.theta_end * s / kSamples;
      if (min_reaction(k, g, th, &which) < 0.0) {
        double hi = th;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          int w;
          (min_reaction(k, g, mid, &w) < 0.0 ? hi : lo) = mid;
        }
        min_reaction(k, g, hi, release);
        return lo;
      }
      lo = th;
    }
    *release = -1;
    return k.theta_end;
  }

  // One or two contacts: slide along the circle to the first new obstacle, or to where a
  // reaction vanishes (that contact is released). False when the slide is degenerate (at
  // rest on two contacts at the circle's lowest point: unsettled).
  bool slide(Vec3& x, const Vec3& g) {
    Circle k;
    int release = 0;
    double theta_release = 0.0;
    if (m_ == 1) {
      k = circle_on_one(x, g);
      theta_release = k.theta_end;
    } else {
      if (!circle_on_two(x, g, k)) return false;
      theta_release = release_angle(k, g, &release);
    }
    int hit = -1;
    double theta_hit = theta_release;
    for (int j = 0; j < n_; ++j) {
      if (j == self_ || is_active(j)) continue;
      const double th = circle_entry(k, image(j, k.o), rho(j), theta_hit, tol_f_, tol_b_ * a_);
      if (th >= 0.0 && (hit < 0 || th < theta_hit)) {
        theta_hit = th;
        hit = j;
      }
    }
    x = k.point(theta_hit);
    if (hit >= 0) {
      active_[m_++] = hit;
    } else if (release >= 0) {
      deactivate(release);
    } else {
      return false;
    }
    return true;
  }

  Packing& p_;
  const RattlerPushOptions& opt_;
  const int n_;
  const double a_;
  const double t_cap_;  // free-flight step, m
  const double tol_f_;  // on |x - c|^2 - rho^2: gap ~ 1e-12 a
  const double tol_b_;  // on approach rates, a (or a^2 for circles)
  int self_ = 0;
  std::vector<std::pair<int, double>> kept_;
  std::array<int, 3> active_{};
  int m_ = 0;
  std::array<Vec3, 3> centre_;
};

// Neighbours of grain i within 1e-9 a of contact.
int touching(const Packing& p, int i) {
  const double a = p.mean_diameter();
  int count = 0;
  for (int k = 0; k < p.size(); ++k) {
    if (k == i) continue;
    const double gap =
        (p.cell.minimum_image(p.position[k] - p.position[i]).norm() - p.radius[i] - p.radius[k]) / a;
    if (gap <= 1e-9) ++count;
  }
  return count;
}

// Sweep 0 pushes every rattler in index order; later sweeps push again, in a new random
// direction, those left with fewer than 3 contacts (a rattler that rested on one pushed
// later may have lost that support). Counts the stable and unsettled ones into out.
void push_in_sweeps(const std::vector<char>& is_rattler, const RattlerPushOptions& options,
                    RattlerPushResult& out) {
  Packing& p = out.packing;
  const int n = p.size();
  std::mt19937_64 rng(options.seed);
  RattlerFall fall(p, options);
  std::vector<char> stable(n, 0);
  for (int i = 0; i < n; ++i) out.n_rattlers += is_rattler[i] ? 1 : 0;
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    bool again = false;
    for (int i = 0; i < n; ++i) {
      if (!is_rattler[i]) continue;
      if (sweep > 0 && stable[i] && touching(p, i) >= 3) continue;
      stable[i] = fall.fall(i, random_direction(rng)) ? 1 : 0;
      again = true;
    }
    if (!again) break;
  }
  for (int i = 0; i < n; ++i) {
    if (!is_rattler[i]) continue;
    if (stable[i] && touching(p, i) >= 3)
      ++out.n_stable;
    else
      ++out.n_unsettled;
  }
}

// The contact history of moved grains is stale: drop their rows.
void drop_moved_history(Packing& p, const std::vector<char>& is_rattler) {
  ContactStore kept;
  for (std::size_t c = 0; c < p.contacts.size(); ++c) {
    if (is_rattler[p.contacts.i[c]] || is_rattler[p.contacts.j[c]]) continue;
    kept.push_back(p.contacts.i[c], p.contacts.j[c], p.contacts.tangential_force[c],
                   p.contacts.normal[c], p.contacts.overlap[c]);
  }
  p.contacts = kept;
}

// Final contacts of the rattlers, the contacts between two rattlers, and the largest
// overlap created (a).
void count_final_contacts(const Packing& input, const std::vector<char>& is_rattler,
                          RattlerPushResult& out) {
  const Packing& p = out.packing;
  const int n = p.size();
  const double a = p.mean_diameter();
  auto gap = [a](const Packing& q, int i, int k) {
    return (q.cell.minimum_image(q.position[k] - q.position[i]).norm() - q.radius[i] -
            q.radius[k]) / a;
  };
  for (int i = 0; i < n; ++i) {
    if (!is_rattler[i]) continue;
    int count = 0;
    for (int k = 0; k < n; ++k) {
      if (k == i) continue;
      const double now = gap(p, i, k);
      if (now <= 1e-9) {
        ++count;
        if (is_rattler[k] && k > i) ++out.n_rattler_contacts;
      }
      const double increase = std::min(0.0, gap(input, i, k)) - now;  // overlap now - before
      if (now < 0.0 && increase > out.max_overlap_increase) out.max_overlap_increase = increase;
    }
    out.contacts[i] = count;
  }
}

}  // namespace

RattlerPushResult push_rattlers(const Packing& input, const std::vector<char>& is_rattler,
                                const RattlerPushOptions& options) {
  options.validate();
  if (static_cast<int>(is_rattler.size()) != input.size())
    throw InputError("push_rattlers: " + std::to_string(is_rattler.size()) + " rattler flags for " +
                     std::to_string(input.size()) + " grains");
  RattlerPushResult out;
  out.packing = input;
  const int n = input.size();
  out.contacts.assign(n, -1);
  if (n == 0) return out;
  const double a = input.mean_diameter();
  const double rho_max = 2.0 * *std::max_element(input.radius.begin(), input.radius.end());
  if (!(input.cell.length.minCoeff() > 4.0 * rho_max))
    throw InputError("push_rattlers: shortest cell length " +
                     std::to_string(input.cell.length.minCoeff() / a) +
                     " a: must exceed 4 (R_i + R_j)_max = " + std::to_string(4.0 * rho_max / a) + " a");
  push_in_sweeps(is_rattler, options, out);
  drop_moved_history(out.packing, is_rattler);
  count_final_contacts(input, is_rattler, out);
  return out;
}

}  // namespace granpack
